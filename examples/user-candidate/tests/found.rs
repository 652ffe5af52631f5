//! The tutorial's proof, on the engine at `test` fidelity: wall adhesion,
//! written in this crate, hidden in synthetic collapse data, is detected
//! once registered as a candidate (and cannot be without registration).

use std::path::Path;
use std::sync::Arc;

use calibration::{Cache, Runner, Silent};
use discovery::diagnose::diagnose;
use discovery::synth::{synth, Plan};
use discovery::*;

#[test]
fn hidden_wall_adhesion_is_detected_when_registered() {
    let mut reg = Registry::new();
    reg.register(Arc::new(user_candidate::WallAdhesionEffect));
    let cache = tempfile::tempdir().unwrap();
    let runner = Runner::new(Cache::open(cache.path()).unwrap(), 2, &Silent, None).unwrap();
    let engine = Engine { runner: &runner, fidelity: scenarios::Fidelity::Test, registry: &reg };
    let plan: Plan =
        calibration::read_json(Path::new("../../data/discovery/plan_collapse_test.json")).unwrap();
    let base = ModelSpec::load(Path::new("../../data/discovery/base_model_soft.json"), &reg).unwrap();
    // 20 N/m: sticky wet clay on PMMA (see WallAdhesionEffect::info).
    let truth = base.with_effect(&reg.effect("wall_adhesion").unwrap(), 20.0).unwrap();
    let data = synth(&engine, &truth, &plan, 1, &Noise::default(), &reg).unwrap();
    assert!(
        !serde_json::to_string(&data).unwrap().contains("adhesion"),
        "the data carry no trace of the truth"
    );

    // The base model (at the truth's base values: nothing to fit) misfits.
    let b = discovery::fit::evaluate(&engine, &data, &base, &reg, &[1, 2, 3]).unwrap();
    assert!(b.comparison.p_value < 1e-3, "base misfit p = {}", b.comparison.p_value);
    let opts = DiagnoseOptions { confirm_top: 0, ..Default::default() };
    let d = diagnose(&engine, &data, &b, &reg, &opts).unwrap();
    println!("{}", discovery::report::diagnosis_markdown(&d));
    let user = d.ranked.iter().find(|t| t.effect.name == "wall_adhesion").expect("registered, so tested");
    assert!(user.significant, "{}", d.summary);
    assert!(user.statistic > 0.0, "switching it on lowers the misfit");
    assert!(d.detected.is_some());

    // Without registration it is not a candidate.
    let plain = Registry::new();
    assert!(plain.effect("wall_adhesion").is_none());
    assert!(base
        .with_effect(&reg.effect("wall_adhesion").unwrap(), 1.0)
        .unwrap()
        .validate("(m)", &plain)
        .is_err());
}
