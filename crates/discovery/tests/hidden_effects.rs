//! Every candidate hidden in synthetic data is found, added, and recovered;
//! data without a hidden effect raise no alarm. On the closed-form
//! surrogate (`discovery::closed_form`), where the truth is exact and a
//! data set costs milliseconds; the engine path is exercised in
//! `engine_path.rs`.

use std::path::Path;

use discovery::diagnose::diagnose;
use discovery::synth::{synth, Plan};
use discovery::*;

fn plan() -> Plan {
    let p: Plan = calibration::read_json(Path::new("../../data/discovery/plan_example.json")).unwrap();
    p.validate("plan_example.json").unwrap();
    p
}

fn base(reg: &Registry) -> ModelSpec {
    ModelSpec::load(Path::new("../../data/discovery/base_model.json"), reg).unwrap()
}

/// Each effect at a physically meaningful size.
const HIDDEN: &[(&str, f64)] = &[
    ("rolling_resistance", 0.15),
    ("jkr", 2.0),
    ("wall_friction", 0.25),
    ("polydispersity", 0.3),
    ("capillary_bridge", 0.03),
    ("plasticity", 0.4),
];

#[test]
fn each_hidden_effect_is_ranked_first_added_and_recovered() {
    let reg = Registry::new();
    let (plan, base) = (plan(), base(&reg));
    let sim = ClosedForm::default();
    for &(name, value) in HIDDEN {
        let effect = reg.effect(name).unwrap();
        let truth = base.with_effect(&effect, value).unwrap();
        let data = synth(&sim, &truth, &plan, 11, &Noise::default(), &reg).unwrap();
        let mut opts = DiscoverOptions::default();
        opts.fit.profile = true;
        let r = discover(&sim, &data, &base, &reg, &opts).unwrap();
        let first = &r.steps[0];
        // The base model, fitted, misfits far beyond noise.
        assert!(
            first.fit.comparison.p_value < 1e-3,
            "{name}: base misfit p = {}",
            first.fit.comparison.p_value
        );
        // diagnose ranks the hidden effect first and detects it.
        assert_eq!(
            first.diagnosis.as_ref().unwrap().ranked[0].effect.name,
            name,
            "{name}: {}",
            first.diagnosis.as_ref().unwrap().summary
        );
        assert_eq!(first.diagnosis.as_ref().unwrap().detected.as_deref(), Some(name));
        assert!(first.diagnosis.as_ref().unwrap().summary.contains(name));
        // discover adds exactly it, then stops.
        assert_eq!(r.model.effects, vec![name.to_string()], "{name}: {}", r.stopped);
        let last = r.steps.last().unwrap();
        assert!(
            last.diagnosis.as_ref().unwrap().detected.is_none(),
            "{name}: then {}",
            last.diagnosis.as_ref().unwrap().summary
        );
        // The misfit falls to the noise level: χ² is plausible for its dof.
        let c = &last.fit.comparison;
        assert!(c.p_value > 1e-3, "{name}: final χ²/dof = {:.2}, p = {:.2e}", c.chi2_per_dof, c.p_value);
        assert!(c.chi2 < 0.5 * first.fit.comparison.chi2);
        // The hidden parameter is recovered within its 95 % interval.
        let p = last.fit.free.iter().find(|p| p.parameter == effect.parameter).unwrap();
        assert!(
            p.ci95.0 <= value && value <= p.ci95.1,
            "{name}: {} = {} ± {}, truth {value}",
            p.parameter,
            p.value,
            p.se
        );
        assert!(
            p.ci95.1 - p.ci95.0 < 0.5 * (effect.range.1 - effect.range.0),
            "{name}: interval too wide to mean anything"
        );
        // On the smooth surrogate χ² is close to quadratic: the profile
        // interval holds the truth too and matches the linearised one
        // (each end within a third of the half-width).
        let (lo, hi) = p.profile_ci95.expect("profile asked for");
        assert!(lo <= value && value <= hi, "{name}: profile [{lo}, {hi}], truth {value}");
        let half = 0.5 * (p.ci95.1 - p.ci95.0);
        assert!(
            (lo - p.ci95.0).abs() < half / 3.0 && (hi - p.ci95.1).abs() < half / 3.0,
            "{name}: profile [{lo}, {hi}] against {:?}",
            p.ci95
        );
        // On the smooth surrogate the simulated ends of each interval rise
        // as the Jacobian predicts (others held: 4 / (1 − R²) ≥ 4).
        for c in &last.fit.identifiability.interval_check {
            assert!(c.expected >= 4.0 - 1e-9, "{name}: {c:?}");
            for rise in [c.below, c.above] {
                assert!(rise > 0.5 * c.expected && rise < 2.0 * c.expected, "{name}: {c:?}");
            }
        }
    }
}

/// The issue asks for no false alarm in at least 19 of 20 seeds at the 5 %
/// level. At a true family-wise rate of 5 % that happens with probability
/// 0.74 only, so 20 seeds cannot check the level; 400 can. Measured: 16 of
/// 400 data sets (4.0 %) raise an alarm at α = 5 %, and the score
/// statistics have mean 0.06 and variance 1.02 (standard normal under the
/// null). The first 20 seeds (100-119 in `docs/guides/discover.md`) give 2.
#[test]
fn no_hidden_effect_false_alarm_rate_is_the_stated_level() {
    let reg = Registry::new();
    let (plan, base) = (plan(), base(&reg));
    let sim = ClosedForm::default();
    let n = 400;
    let (mut alarms, mut scores) = (0, Vec::new());
    for seed in 1000..1000 + n {
        let data = synth(&sim, &base, &plan, seed, &Noise::default(), &reg).unwrap();
        let f = fit(&sim, &data, &base, &reg, &FitOptions::default()).unwrap();
        let opts = DiagnoseOptions { confirm_top: 0, ..Default::default() };
        let d = diagnose(&sim, &data, &f, &reg, &opts).unwrap();
        scores.extend(d.ranked.iter().map(|t| t.statistic));
        alarms += d.detected.is_some() as u64;
    }
    // Under a 5 % rate the count is Binomial(400, 0.05): mean 20, sd 4.4;
    // 30 is its 99 % upper bound.
    assert!(alarms <= 30, "{alarms} false alarms in {n} null data sets");
    let m = scores.iter().sum::<f64>() / scores.len() as f64;
    let v = scores.iter().map(|z| (z - m).powi(2)).sum::<f64>() / scores.len() as f64;
    assert!(m.abs() < 0.1 && (0.85..1.15).contains(&v), "score statistics: mean {m}, variance {v}");
}

#[test]
fn a_model_that_already_has_the_truth_finds_nothing_more() {
    let reg = Registry::new();
    let (plan, base) = (plan(), base(&reg));
    let sim = ClosedForm::default();
    let truth = base.with_effect(&reg.effect("capillary_bridge").unwrap(), 0.03).unwrap();
    let data = synth(&sim, &truth, &plan, 5, &Noise::default(), &reg).unwrap();
    let r = discover(&sim, &data, &truth, &reg, &DiscoverOptions::default()).unwrap();
    assert_eq!(r.steps.len(), 1, "{}", r.steps[0].diagnosis.as_ref().unwrap().summary);
    assert!(
        r.steps[0].diagnosis.as_ref().unwrap().ranked.iter().all(|t| t.effect.name != "capillary_bridge"),
        "a candidate already in the model is not tested"
    );
}

#[test]
fn one_angle_cannot_pin_two_parameters_and_the_fit_says_so() {
    let reg = Registry::new();
    let sim = ClosedForm::default();
    let mut base = base(&reg);
    let plan: Plan = serde_json::from_value(serde_json::json!({
        "experiments": [{ "name": "repose", "scenario": "collapse", "observables": [{ "name": "angle_of_repose" }] }]
    }))
    .unwrap();
    base = base.with_effect(&reg.effect("rolling_resistance").unwrap(), 0.1).unwrap();
    let data = synth(&sim, &base, &plan, 3, &Noise::default(), &reg).unwrap();
    let f = fit(&sim, &data, &base, &reg, &FitOptions::default()).unwrap();
    assert_eq!(f.identifiability.rank, 1, "{:?}", f.identifiability.singular_values);
    assert!(
        f.identifiability.warnings.iter().any(|w| w.contains("cannot pin")),
        "{:?}",
        f.identifiability.warnings
    );
}

/// Plasticity hidden in a heap alone is absorbed by friction (as on the
/// engine, `docs/guides/discover.md`); with a confined compression test beside
/// the heap its rebound gives it away: found first, added, recovered.
#[test]
fn plasticity_is_found_once_a_compression_test_joins_the_heap() {
    let reg = Registry::new();
    let sim = ClosedForm::default();
    let read = |f: &str| {
        let p: Plan = calibration::read_json(Path::new(&format!("../../data/discovery/{f}"))).unwrap();
        p.validate(f).unwrap();
        p
    };
    let base = ModelSpec::load(Path::new("../../data/discovery/base_model_soft_fit.json"), &reg).unwrap();
    let effect = reg.effect("plasticity").unwrap();
    let truth = base.with_effect(&effect, 0.4).unwrap();
    let heap_only = read("plan_collapse_test.json");
    let both = read("plan_collapse_compression_test.json");
    let opts = DiscoverOptions::default();
    let data = synth(&sim, &truth, &heap_only, 3, &Noise::default(), &reg).unwrap();
    let r = discover(&sim, &data, &base, &reg, &opts).unwrap();
    assert!(
        r.steps[0].diagnosis.as_ref().unwrap().detected.is_none(),
        "heap alone: {}",
        r.steps[0].diagnosis.as_ref().unwrap().summary
    );
    let data = synth(&sim, &truth, &both, 3, &Noise::default(), &reg).unwrap();
    let r = discover(&sim, &data, &base, &reg, &opts).unwrap();
    let first = &r.steps[0];
    assert_eq!(
        first.diagnosis.as_ref().unwrap().ranked[0].effect.name,
        "plasticity",
        "{}",
        first.diagnosis.as_ref().unwrap().summary
    );
    assert!(
        first.diagnosis.as_ref().unwrap().summary.contains("oedometer / rebound_strain"),
        "{}",
        first.diagnosis.as_ref().unwrap().summary
    );
    assert!(r.model.effects.contains(&"plasticity".to_string()), "{}", r.stopped);
    let last = r.steps.last().unwrap();
    assert!(last.fit.comparison.p_value > 1e-3, "final χ²/dof {:.2}", last.fit.comparison.chi2_per_dof);
    let p = last.fit.free.iter().find(|p| p.parameter == effect.parameter).unwrap();
    assert!(p.ci95.0 <= 0.4 && 0.4 <= p.ci95.1, "λ_p = {} ± {}", p.value, p.se);
}

/// Slick walls (particle-wall friction 0.25 below the soil's 0.5) with the
/// wall friction test beside the heaps and the shear box: found first,
/// added, both frictions recovered. On the surrogate the walls are found
/// without the plate too (its walled heap's 1/width term gives them away;
/// measured: friction se 0.052 without the plate, 0.032 with it); the
/// engine's runs are in `docs/guides/discover.md`. This checks the surrogate's
/// wall friction test and the plan file.
#[test]
fn slick_walls_are_found_with_a_wall_friction_test_in_the_plan() {
    let reg = Registry::new();
    let sim = ClosedForm::default();
    let f = "plan_collapse_walls_shear_wallfriction_test.json";
    let plan: Plan = calibration::read_json(Path::new(&format!("../../data/discovery/{f}"))).unwrap();
    plan.validate(f).unwrap();
    assert!(plan.experiments.iter().any(|e| e.scenario == discovery::ScenarioKind::WallFriction));
    let base = ModelSpec::load(Path::new("../../data/discovery/base_model_soft_fit.json"), &reg).unwrap();
    let truth = ModelSpec::load(Path::new("../../data/discovery/truth_wall_slick_soft.json"), &reg).unwrap();
    let data = synth(&sim, &truth, &plan, 1, &Noise::default(), &reg).unwrap();
    let r = discover(&sim, &data, &base, &reg, &DiscoverOptions::default()).unwrap();
    let first = &r.steps[0];
    assert_eq!(
        first.diagnosis.as_ref().unwrap().ranked[0].effect.name,
        "wall_friction",
        "{}",
        first.diagnosis.as_ref().unwrap().summary
    );
    assert!(r.model.effects.contains(&"wall_friction".to_string()), "{}", r.stopped);
    let last = r.steps.last().unwrap();
    assert!(last.fit.comparison.p_value > 1e-3, "final χ²/dof {:.2}", last.fit.comparison.chi2_per_dof);
    for (name, want) in [("wall_friction_offset", -0.25), ("static_friction", 0.5)] {
        let p = last.fit.free.iter().find(|p| p.parameter == name).unwrap();
        assert!(p.ci95.0 <= want && want <= p.ci95.1, "{name} = {} ± {} (truth {want})", p.value, p.se);
    }
}

/// EEPA adhesion hidden in the same data (the shear box carries its
/// signature, a cohesion growing as σ^{1/3}, less curved than JKR's √σ):
/// ranked first, added, the misfit to the noise, Δγ recovered inside its
/// interval. Its χ² is steeper than quadratic below the fit (the interval
/// check's simulated rise at −2 se is about twice the Jacobian's), so the
/// profile interval is narrower than the linearised one, and the check
/// that the two agree, made for the others above, does not apply.
#[test]
fn hidden_eepa_adhesion_is_found_and_recovered() {
    let reg = Registry::new();
    let (plan, base) = (plan(), base(&reg));
    let sim = ClosedForm::default();
    let effect = reg.effect("eepa").unwrap();
    let truth = base.with_effect(&effect, 2.0).unwrap();
    let data = synth(&sim, &truth, &plan, 11, &Noise::default(), &reg).unwrap();
    let mut opts = DiscoverOptions::default();
    opts.fit.profile = true;
    let r = discover(&sim, &data, &base, &reg, &opts).unwrap();
    let first = r.steps[0].diagnosis.as_ref().unwrap();
    assert_eq!(first.ranked[0].effect.name, "eepa", "{}", first.summary);
    assert_eq!(r.model.effects, vec!["eepa".to_string()], "{:?}", r.moves());
    let last = r.steps.last().unwrap();
    assert!(last.fit.comparison.p_value > 1e-3, "final χ²/dof {:.2}", last.fit.comparison.chi2_per_dof);
    let p = last.fit.free.iter().find(|p| p.parameter == effect.parameter).unwrap();
    assert!(p.ci95.0 <= 2.0 && 2.0 <= p.ci95.1, "Δγ = {} ± {}", p.value, p.se);
    let (lo, hi) = p.profile_ci95.unwrap();
    assert!(lo <= 2.0 && 2.0 <= hi, "profile [{lo}, {hi}]");
    // JKR, which EEPA replaces, is not offered beside it, and the rival
    // search weighed JKR in its place.
    let rv = r.rivals.as_ref().unwrap();
    assert!(
        rv.rivals.iter().chain(&rv.rejected).any(|x| x.change == "jkr in place of eepa"),
        "{:?}",
        rv.rejected.iter().map(|x| &x.change).collect::<Vec<_>>()
    );
    let with_eepa: Vec<_> = r.steps.iter().filter(|s| s.effects.contains(&"eepa".to_string())).collect();
    assert!(!with_eepa.is_empty());
    for s in with_eepa {
        if let Some(d) = &s.diagnosis {
            assert!(
                d.ranked.iter().all(|t| t.effect.name != "jkr"),
                "JKR offered beside EEPA: {}",
                d.summary
            );
        }
    }
}

/// A model that combines EEPA with JKR (which it replaces) is refused by
/// name.
#[test]
fn eepa_with_jkr_is_refused_by_name() {
    let reg = Registry::new();
    let m: ModelSpec = serde_json::from_value(serde_json::json!({
        "effects": ["jkr", "eepa"],
        "parameters": { "surface_energy": 1.0, "eepa_surface_energy": 1.0 }
    }))
    .unwrap();
    let e = m.validate("m.json", &reg).unwrap_err().to_string();
    assert!(e.contains("m.json") && e.contains("effects[1]") && e.contains("replaces"), "{e}");
    let jkr = reg.effect("jkr").unwrap();
    let with_jkr = ModelSpec {
        effects: vec![],
        parameters: Default::default(),
        free: vec![],
        description: String::new(),
    }
    .with_effect(&jkr, 1.0)
    .unwrap();
    let e = with_jkr.with_effect(&reg.effect("eepa").unwrap(), 1.0).unwrap_err().to_string();
    assert!(e.contains("cannot be combined with \"jkr\""), "{e}");
}
