//! Bad measurement and model files get errors that name the file, the
//! experiment and the field; refusals are reported, not crashed on.

use std::path::{Path, PathBuf};

use discovery::*;

fn write(dir: &Path, name: &str, v: serde_json::Value) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    p
}

fn set_with(observable: serde_json::Value) -> serde_json::Value {
    serde_json::json!({
        "description": "test",
        "experiments": [{ "name": "heap", "scenario": "collapse", "observables": [observable] }]
    })
}

fn load_err(v: serde_json::Value) -> String {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "meas.json", v);
    let e = MeasurementSet::load(&p).unwrap_err().to_string();
    assert!(e.contains("meas.json"), "the file is named: {e}");
    e
}

#[test]
fn the_paper_measurements_load() {
    let set = MeasurementSet::load(Path::new("../../data/measurements/paper.json")).unwrap();
    assert_eq!(set.observations().len(), 7);
    assert!(set.description.contains("MEASURED") && set.description.contains("ASSUMED"));
    let plan: discovery::synth::Plan =
        calibration::read_json(Path::new("../../data/discovery/plan_example.json")).unwrap();
    plan.validate("plan_example.json").unwrap();
}

#[test]
fn unknown_observable_wrong_unit_and_bad_uncertainty_name_the_place() {
    let e = load_err(set_with(
        serde_json::json!({ "name": "angle", "unit": "deg", "value": 50, "uncertainty": 1 }),
    ));
    assert!(
        e.contains("experiment \"heap\"")
            && e.contains("observable \"angle\"")
            && e.contains("angle_of_repose"),
        "{e}"
    );
    let e = load_err(set_with(
        serde_json::json!({ "name": "angle_of_repose", "unit": "rad", "value": 0.9, "uncertainty": 0.01 }),
    ));
    assert!(e.contains("unit") && e.contains("\"deg\""), "{e}");
    for u in [0.0, -1.0] {
        let e = load_err(set_with(
            serde_json::json!({ "name": "angle_of_repose", "unit": "deg", "value": 50, "uncertainty": u }),
        ));
        assert!(e.contains("uncertainty") && e.contains("must be > 0"), "{e}");
    }
    let e = load_err(set_with(serde_json::json!({ "name": "angle_of_repose", "unit": "deg", "value": 50 })));
    assert!(e.contains("uncertainty") && e.contains("missing"), "{e}");
    // Replicates stand in for value and uncertainty.
    let dir = tempfile::tempdir().unwrap();
    let p = write(
        dir.path(),
        "ok.json",
        set_with(
            serde_json::json!({ "name": "angle_of_repose", "unit": "deg", "replicates": [50.0, 52.0, 51.0] }),
        ),
    );
    let o = MeasurementSet::load(&p).unwrap().observations();
    assert_eq!(o[0].value, 51.0);
    assert!((o[0].uncertainty - 1.0 / 3f64.sqrt()).abs() < 1e-12);
}

#[test]
fn profile_and_condition_errors_name_the_field() {
    let e = load_err(set_with(serde_json::json!({
        "name": "surface", "unit": "m", "x_unit": "m", "x": [0.01, 0.02], "values": [0.05], "uncertainties": [0.001, 0.001]
    })));
    assert!(e.contains("values") && e.contains("1 entries for 2 stations"), "{e}");
    let e = load_err(set_with(serde_json::json!({
        "name": "surface", "unit": "m", "x_unit": "mm", "x": [10, 20], "values": [0.05, 0.04], "uncertainties": [0.001, 0.001]
    })));
    assert!(e.contains("x_unit"), "{e}");
    let e = load_err(serde_json::json!({
        "description": "t",
        "experiments": [{ "name": "heap", "scenario": "collapse", "conditions": { "normal_stresses_kpa": [100] },
            "observables": [{ "name": "angle_of_repose", "unit": "deg", "value": 50, "uncertainty": 1 }] }]
    }));
    assert!(e.contains("conditions / normal_stresses_kpa") && e.contains("shear experiments only"), "{e}");
    let e = load_err(serde_json::json!({
        "description": "t",
        "experiments": [{ "name": "heap", "scenario": "collapse", "colour": "red", "observables": [] }]
    }));
    assert!(e.contains("colour"), "unknown fields are named: {e}");
    let e = load_err(serde_json::json!({
        "description": "t",
        "experiments": [{ "name": "heap", "scenario": "collapse", "conditions": { "side_walls": true },
            "observables": [{ "name": "angle_of_repose", "unit": "deg", "value": 50, "uncertainty": 1 }] }]
    }));
    assert!(e.contains("\"heap\" / conditions / side_walls") && e.contains("needs box_width_mm"), "{e}");
}

#[test]
fn side_walls_make_the_engine_simulate_the_walled_box() {
    // Without `side_walls` the engine runs the `test` preset's periodic
    // slice whatever box width is recorded; with it, a box of that width with
    // real side walls and the preset's particle count scaled by the width.
    let set_w = |width_mm: f64, walls: bool| -> MeasurementSet {
        let v = serde_json::json!({
            "description": "t",
            "experiments": [{ "name": "heap", "scenario": "collapse",
                "conditions": { "box_width_mm": width_mm, "side_walls": walls },
                "observables": [{ "name": "angle_of_repose", "unit": "deg", "value": 40, "uncertainty": 1 }] }]
        });
        let dir = tempfile::tempdir().unwrap();
        MeasurementSet::load(&write(dir.path(), "meas.json", v)).unwrap()
    };
    let set = |walls: bool| set_w(50.0, walls);
    let reg = Registry::new();
    let dir = tempfile::tempdir().unwrap();
    let cache = calibration::Cache::open(&dir.path().join("cache")).unwrap();
    let runner = calibration::Runner::new(cache, 1, &calibration::Silent, None).unwrap();
    let engine = Engine { runner: &runner, fidelity: scenarios::Fidelity::Test, registry: &reg };
    let preset = scenarios::CollapseConfig::preset(scenarios::Fidelity::Test);
    let collapse = |s: &MeasurementSet| match engine.scenario(&s.experiments[0]) {
        calibration::Scenario::Collapse(c) => c,
        other => panic!("expected a collapse, got {other:?}"),
    };
    let slice = collapse(&set(false));
    assert!(slice.periodic_width);
    assert_eq!((slice.box_width, slice.particles), (preset.box_width, preset.particles));
    let walled = collapse(&set(true));
    assert!(!walled.periodic_width && !walled.mirror_far_side);
    assert_eq!(walled.box_width, 0.05);
    let scaled = (preset.particles as f64 * 0.05 / preset.box_width).round() as usize;
    assert_eq!(walled.particles, scaled);
    assert!(walled.validate().is_ok());
    // At `quick` the preset is a walled slice: a recorded box width is the
    // width it stands for; a box no wider than the slice, or `side_walls`,
    // is simulated as itself.
    let quick = Engine { fidelity: scenarios::Fidelity::Quick, ..engine };
    let preset = scenarios::CollapseConfig::preset(scenarios::Fidelity::Quick);
    assert_eq!(preset.represented_width, Some(0.1));
    let collapse = |s: &MeasurementSet| match quick.scenario(&s.experiments[0]) {
        calibration::Scenario::Collapse(c) => c,
        other => panic!("expected a collapse, got {other:?}"),
    };
    let slice = collapse(&set_w(100.0, false));
    assert_eq!(slice.represented_width, Some(0.1));
    assert_eq!((slice.box_width, slice.particles), (preset.box_width, preset.particles));
    assert!(slice.validate().is_ok());
    // A box no wider than the slice is the box itself.
    let narrow = collapse(&set_w(40.0, false));
    assert_eq!((narrow.box_width, narrow.represented_width), (0.04, None));
    assert_eq!(narrow.particles, (preset.particles as f64 * 0.04 / preset.box_width).round() as usize);
    let walled = collapse(&set_w(100.0, true));
    assert_eq!((walled.box_width, walled.represented_width), (0.1, None));
    assert_eq!(walled.particles, 2 * preset.particles);
    assert!(walled.validate().is_ok());
}

#[test]
fn model_files_are_validated_against_the_registry() {
    let reg = Registry::new();
    let dir = tempfile::tempdir().unwrap();
    let err = |v: serde_json::Value| {
        let p = write(dir.path(), "model.json", v);
        let e = ModelSpec::load(&p, &reg).unwrap_err().to_string();
        assert!(e.contains("model.json"), "{e}");
        e
    };
    let e = err(serde_json::json!({ "effects": ["glue"] }));
    assert!(e.contains("effects[0]") && e.contains("capillary_bridge"), "{e}");
    let e = err(serde_json::json!({ "parameters": { "surface_energy": 1.0 } }));
    assert!(e.contains("parameters / surface_energy") && e.contains("\"jkr\""), "{e}");
    let e = err(serde_json::json!({ "free": [{ "parameter": "static_friction", "low": 0.9, "high": 0.1 }] }));
    assert!(e.contains("free[0]") && e.contains("low < high"), "{e}");
    let e = err(serde_json::json!({ "effects": ["jkr"] }));
    assert!(e.contains("surface_energy") && e.contains("needs a value or a free range"), "{e}");
}

#[test]
fn refusals_are_reported_not_crashed_on() {
    let reg = Registry::new();
    let set = MeasurementSet::load(Path::new("../../data/measurements/paper.json")).unwrap();
    let fixed = ModelSpec {
        description: String::new(),
        effects: vec![],
        parameters: Default::default(),
        free: vec![],
    };
    let e = fit(&ClosedForm::default(), &set, &fixed, &reg, &FitOptions::default()).unwrap_err();
    assert!(matches!(e, DiscoveryError::Refused(_)) && e.to_string().contains("no free parameter"), "{e}");
    let jkr = reg.effect("jkr").unwrap();
    let with = fixed.with_effect(&jkr, 1.0).unwrap();
    let e = with.with_effect(&jkr, 1.0).unwrap_err();
    assert!(e.to_string().contains("already in the model"), "{e}");
    // diagnose with a candidate the model has: skipped and said so.
    let base = discovery::fit::evaluate(&ClosedForm::default(), &set, &with, &reg, &[1, 2]).unwrap();
    let opts = DiagnoseOptions { candidates: vec!["jkr".into(), "plasticity".into()], ..Default::default() };
    let d = discovery::diagnose(&ClosedForm::default(), &set, &base, &reg, &opts).unwrap();
    assert_eq!(d.skipped, vec!["jkr".to_string()]);
    assert_eq!(d.ranked.len(), 1);
}

#[test]
fn a_set_up_without_observables_is_not_simulated() {
    // With job emission the runner writes the missing runs as job files
    // and says how many, without simulating: the paper's set has five
    // experiments; the furrow is a set-up without observables, and the
    // three shear tests under the same conditions are one run.
    let set = MeasurementSet::load(Path::new("../../data/measurements/paper.json")).unwrap();
    assert!(set.experiment("furrow").unwrap().observables.is_empty());
    let reg = Registry::new();
    let model = ModelSpec {
        description: String::new(),
        effects: vec![],
        parameters: Default::default(),
        free: vec![],
    };
    let dir = tempfile::tempdir().unwrap();
    let cache = calibration::Cache::open(&dir.path().join("cache")).unwrap();
    let runner =
        calibration::Runner::new(cache, 1, &calibration::Silent, Some(dir.path().join("jobs"))).unwrap();
    let engine = Engine { runner: &runner, fidelity: scenarios::Fidelity::Test, registry: &reg };
    match compare(&engine, &set, &model, &reg, &[1]) {
        Err(DiscoveryError::Calib(calibration::CalibError::JobsEmitted { count, .. })) => {
            assert_eq!(count, 2)
        }
        other => panic!("expected job files, got {other:?}"),
    }
    assert_eq!(std::fs::read_dir(dir.path().join("jobs")).unwrap().count(), 2);
}

/// The engine's `test` scenario for the first experiment of a measurement
/// set given as JSON.
fn engine_scenario(set: serde_json::Value) -> calibration::Scenario {
    let dir = tempfile::tempdir().unwrap();
    let m = MeasurementSet::load(&write(dir.path(), "meas.json", set)).unwrap();
    let registry = Registry::new();
    let cache = calibration::Cache::open(&dir.path().join("cache")).unwrap();
    let runner = calibration::Runner::new(cache, 1, &calibration::Silent, None).unwrap();
    let engine = Engine { runner: &runner, fidelity: scenarios::Fidelity::Test, registry: &registry };
    engine.scenario(&m.experiments[0])
}

#[test]
fn compression_stages_are_checked_and_set_the_scenario() {
    let set = |conditions: serde_json::Value| {
        serde_json::json!({
            "description": "test",
            "experiments": [{ "name": "oedometer", "scenario": "compression", "conditions": conditions,
                "observables": [{ "name": "rebound_strain", "unit": "", "value": 0.02, "uncertainty": 0.002 }] }]
        })
    };
    let e = load_err(set(serde_json::json!({ "normal_stresses_kpa": [8.0, 4.0] })));
    assert!(e.contains("oedometer") && e.contains("normal_stresses_kpa") && e.contains("increase"), "{e}");
    let e = load_err(set(serde_json::json!({ "opener_speed": 1.0 })));
    assert!(e.contains("opener_speed") && e.contains("furrow"), "{e}");
    // Accepted stages become the engine's loading stages, seated at a quarter of the lowest.
    match engine_scenario(set(serde_json::json!({ "normal_stresses_kpa": [2.0, 4.0, 8.0] }))) {
        calibration::Scenario::Compression(c) => {
            assert_eq!(c.stresses, vec![2e3, 4e3, 8e3]);
            assert_eq!(c.seating_stress, 500.0);
        }
        other => panic!("not a compression: {other:?}"),
    }
}

#[test]
fn wall_friction_tests_take_stresses_and_check_units() {
    let set = |conditions: serde_json::Value, unit: &str| {
        serde_json::json!({
            "description": "test",
            "experiments": [{ "name": "plate", "scenario": "wall_friction", "conditions": conditions,
                "observables": [{ "name": "wall_friction_angle", "unit": unit, "value": 12.0, "uncertainty": 0.5 }] }]
        })
    };
    let e = load_err(set(serde_json::json!({}), "Pa"));
    assert!(e.contains("plate") && e.contains("wall_friction_angle") && e.contains("deg"), "{e}");
    let e = load_err(set(serde_json::json!({ "normal_stresses_kpa": [2.0, -4.0] }), "deg"));
    assert!(e.contains("plate") && e.contains("normal_stresses_kpa") && e.contains("positive"), "{e}");
    let e = load_err(set(serde_json::json!({ "side_walls": true, "box_width_mm": 25.0 }), "deg"));
    assert!(e.contains("box_width_mm") && e.contains("collapse"), "{e}");
    // Accepted stresses become the engine's (in any order: each is a fresh specimen).
    match engine_scenario(set(serde_json::json!({ "normal_stresses_kpa": [8.0, 2.0, 4.0] }), "deg")) {
        calibration::Scenario::WallFriction(c) => assert_eq!(c.normal_stresses, vec![8e3, 2e3, 4e3]),
        other => panic!("not a wall friction test: {other:?}"),
    }
}

/// A simulator that refuses every batch holding a point with friction above
/// 0.75 (as the engine refuses a slice too narrow for a model's
/// interaction range), else 20° + 40°·μ².
struct RefusesAbove;

impl Simulator for RefusesAbove {
    fn name(&self) -> String {
        "refuses above 0.75".into()
    }

    fn simulate(
        &self,
        _: &MeasurementSet,
        points: &[ParamSet],
        seeds: &[u64],
        _: &str,
    ) -> Result<Batch, DiscoveryError> {
        if points.iter().any(|p| p["static_friction"] > 0.75) {
            return Err(DiscoveryError::Refused("friction above 0.75 cannot be simulated".into()));
        }
        Ok(points
            .iter()
            .map(|p| seeds.iter().map(|_| vec![20.0 + 40.0 * p["static_friction"].powi(2)]).collect())
            .collect())
    }
}

/// The fit's steps and response-surface design reach where the scenario
/// refuses to run: those points are left out and the fit still lands on
/// the minimum, μ̂ = √((38 − 20)/40) = 0.671.
#[test]
fn points_the_scenario_refuses_are_left_out_of_a_fit() {
    let set: MeasurementSet = serde_json::from_value(serde_json::json!({
        "description": "SYNTHETIC",
        "experiments": [{ "name": "repose", "scenario": "collapse",
            "observables": [{ "name": "angle_of_repose", "unit": "deg", "value": 38.0, "uncertainty": 1.0 }] }]
    }))
    .unwrap();
    let reg = Registry::new();
    let model = ModelSpec::load(Path::new("../../data/discovery/base_model.json"), &reg).unwrap();
    let f = fit(&RefusesAbove, &set, &model, &reg, &FitOptions::default()).unwrap();
    let best = (18.0f64 / 40.0).sqrt();
    assert!((f.free[0].value - best).abs() < 1e-3, "{} against {best}", f.free[0].value);
}

#[test]
fn the_labs_angle_definition_is_checked_by_name_and_read_the_same_way() {
    let heap = |conditions: serde_json::Value| {
        serde_json::json!({
            "description": "t",
            "experiments": [{ "name": "heap", "scenario": "collapse", "conditions": conditions,
                "observables": [{ "name": "angle_of_repose", "unit": "deg", "value": 50, "uncertainty": 1 }] }]
        })
    };
    let e = load_err(heap(serde_json::json!({ "angle_definition": "protractor" })));
    assert!(
        e.contains("\"heap\" / conditions / angle_definition") && e.contains("line_fit, face, top_to_toe"),
        "{e}"
    );
    let e = load_err(serde_json::json!({
        "description": "t",
        "experiments": [{ "name": "s", "scenario": "shear", "conditions": { "angle_definition": "face" },
            "observables": [{ "name": "friction_angle", "unit": "deg", "value": 30, "uncertainty": 1 }] }]
    }));
    assert!(e.contains("\"s\" / conditions / angle_definition") && e.contains("collapse"), "{e}");
    for (conditions, want) in [
        (serde_json::json!({ "angle_definition": "face" }), scenarios::AngleDefinition::Face),
        (serde_json::json!({}), scenarios::AngleDefinition::LineFit),
    ] {
        match engine_scenario(heap(conditions)) {
            calibration::Scenario::Collapse(c) => assert_eq!(c.angle_definition, want),
            other => panic!("expected a collapse, got {other:?}"),
        }
    }
}
