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
