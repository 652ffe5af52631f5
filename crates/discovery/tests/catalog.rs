//! The engine simulator builds every scenario of the catalogue
//! (`scenarios::ScenarioKind::ALL`) as that scenario: the experiment's
//! kind, the run spec's scenario and the catalogue's name agree, so that a
//! measurement file's `"scenario"` and the cached run it leads to are one
//! list.

use discovery::*;

#[test]
fn every_catalogue_scenario_runs_as_itself() {
    let reg = Registry::new();
    let dir = tempfile::tempdir().unwrap();
    let cache = calibration::Cache::open(&dir.path().join("cache")).unwrap();
    let runner = calibration::Runner::new(cache, 1, &calibration::Silent, None).unwrap();
    for fidelity in [scenarios::Fidelity::Test, scenarios::Fidelity::Quick, scenarios::Fidelity::Paper] {
        let engine = Engine { runner: &runner, fidelity, registry: &reg };
        for kind in ScenarioKind::ALL {
            let e = Experiment {
                name: kind.name().into(),
                scenario: kind,
                conditions: Conditions::default(),
                observables: Vec::new(),
            };
            assert_eq!(engine.scenario(&e).kind(), Some(kind), "{}", kind.name());
        }
    }
}

#[test]
fn elongated_grains_make_dimer_soil_and_are_off_at_zero() {
    let reg = Registry::new();
    let e = reg.effect("elongated_grains").unwrap();
    assert_eq!(e.parameter, "grain_spacing");
    let mut p: ParamSet = BASE_PARAMETERS.iter().map(|(k, v, _)| (k.to_string(), *v)).collect();
    p.insert("grain_spacing".into(), 0.4);
    assert_eq!(soil_model(&p).grain, scenarios::GrainShape::Dimer { spacing: 0.4 });
    p.insert("grain_spacing".into(), 0.0);
    assert_eq!(soil_model(&p).grain, scenarios::GrainShape::Sphere);
}
