//! A fit that stopped short of its minimum is refitted from the better
//! point a candidate's refit found, instead of that candidate being added.
//!
//! The simulator is a closed form made for it: two observations,
//! y₁ = μ and y₂ = μ² + p + 2q, with p the plasticity ratio and q the
//! radius spread (both off at 0). The data are made at μ = 0.5 with both
//! off. The round fits take no iteration (`max_iterations` 0), so the base
//! "fit" stays at its start, μ = 1: a fit stopped short. There the
//! residual left after projecting out μ's own direction lines up with both
//! candidates, so both score as significant; their refits (full fits) go
//! back to μ = 0.5 with the candidate at 0, not needed, with χ² near zero.

use discovery::diagnose::DiagnoseOptions;
use discovery::*;

/// y₁ = μ, y₂ = μ² + p + 2q, the same for every seed.
fn bent(p: &ParamSet) -> Vec<f64> {
    let get = |k: &str| p.get(k).copied().unwrap_or(0.0);
    let mu = get("static_friction");
    vec![mu, mu * mu + get("plasticity_ratio") + 2.0 * get("radius_spread")]
}

#[test]
fn a_fit_stopped_short_is_refitted_from_the_better_point_not_blamed_on_an_effect() {
    let set: MeasurementSet = serde_json::from_value(serde_json::json!({
        "description": "SYNTHETIC",
        "experiments": [{ "name": "heap", "scenario": "collapse", "observables": [
            { "name": "angle_of_repose", "unit": "deg", "value": 0.5, "uncertainty": 0.01 },
            { "name": "runout_length", "unit": "m", "value": 0.25, "uncertainty": 0.01 }
        ] }]
    }))
    .unwrap();
    let reg = Registry::new();
    let model: ModelSpec = serde_json::from_value(serde_json::json!({
        "description": "friction free, started far from the data",
        "effects": [],
        "parameters": { "static_friction": 1.0 },
        "free": [{ "parameter": "static_friction", "low": 0.05, "high": 1.5 }]
    }))
    .unwrap();
    let opts = DiscoverOptions {
        fit: FitOptions { max_iterations: 0, ..Default::default() },
        diagnose: DiagnoseOptions {
            candidates: vec!["plasticity".into(), "polydispersity".into()],
            ..Default::default()
        },
        ..Default::default()
    };
    let bent = FnSimulator { name: "bent closed form".into(), f: bent };
    let r = discover(&bent, &set, &model, &reg, &opts).unwrap();
    let first = &r.steps[0];
    let d = first.diagnosis.as_ref().expect("round 0 is diagnosed");
    assert!(d.ranked.iter().all(|t| t.significant), "{}", d.summary);
    assert!(d.ranked.iter().all(|t| t.refit_needs_effect == Some(false)), "{:?}", d.ranked);
    assert!(d.detected.is_none(), "{}", d.summary);
    let mu =
        d.restart.as_ref().expect("a better start").iter().find(|(p, _)| p == "static_friction").unwrap().1;
    assert!((mu - 0.5).abs() < 1e-3, "better start μ = {mu}");
    assert!(first.restarted && first.added.is_none());
    // The next round starts there (its fit takes no iteration either): the
    // misfit is gone, nothing is significant, and nothing was added.
    assert_eq!(r.steps.len(), 2, "{}", r.stopped);
    let last = &r.steps[1];
    assert!(last.fit.comparison.chi2 < 1e-3, "χ² = {}", last.fit.comparison.chi2);
    assert!(!last.restarted && last.diagnosis.as_ref().unwrap().detected.is_none());
    assert!(r.model.effects.is_empty());
    // With restarts refused, the refit rule alone still keeps the
    // candidates whose refits did not need them out of the model.
    let none = DiscoverOptions { restarts: 0, ..opts };
    let r0 = discover(&bent, &set, &model, &reg, &none).unwrap();
    assert!(r0.model.effects.is_empty() && !r0.steps[0].restarted, "{}", r0.stopped);
    assert!(r0.stopped.contains("not need"), "{}", r0.stopped);
}
