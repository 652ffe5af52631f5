//! Profile-likelihood intervals against a closed form. A simulator whose
//! angle of repose is 20° + 40°·μ² (deterministic: no scatter between
//! seeds) and one measured angle y ± u: with μ the only free parameter,
//! χ²(μ) = ((20 + 40 μ² − y)/u)², minimal (0) at μ̂ = √((y − 20)/40), and
//! the 95 % profile interval is where χ² = 3.84: μ = √((y − 20 ∓ 1.96 u)/40),
//! asymmetric about μ̂. The linearised interval μ̂ ± 1.96 u/(80 μ̂) is not.

use std::path::Path;

use discovery::{fit, FitOptions, FnSimulator, MeasurementSet, ModelSpec, ParamSet, Registry};

/// 20° + 40°·μ², the same for every seed.
fn quadratic() -> FnSimulator<impl Fn(&ParamSet) -> Vec<f64>> {
    FnSimulator {
        name: "20 + 40 μ²".into(),
        f: |p: &ParamSet| vec![20.0 + 40.0 * p["static_friction"].powi(2)],
    }
}

#[test]
fn the_profile_interval_follows_a_non_quadratic_chi2() {
    let (y, u) = (30.0, 4.0);
    let set: MeasurementSet = serde_json::from_value(serde_json::json!({
        "description": "SYNTHETIC: one angle for a closed-form profile",
        "experiments": [{ "name": "repose", "scenario": "collapse",
            "observables": [{ "name": "angle_of_repose", "unit": "deg", "value": y, "uncertainty": u }] }]
    }))
    .unwrap();
    let reg = Registry::new();
    let model = ModelSpec::load(Path::new("../../data/discovery/base_model.json"), &reg).unwrap();
    let opts = FitOptions { profile: true, ..FitOptions::default() };
    let f = fit(&quadratic(), &set, &model, &reg, &opts).unwrap();
    let p = &f.free[0];
    assert_eq!(p.parameter, "static_friction");
    let best = ((y - 20.0) / 40.0_f64).sqrt();
    assert!((p.value - best).abs() < 1e-3, "{} against {best}", p.value);
    let exact = (((y - 20.0 - 1.96 * u) / 40.0).sqrt(), ((y - 20.0 + 1.96 * u) / 40.0).sqrt());
    let (lo, hi) = p.profile_ci95.expect("profile asked for");
    // Within 15 % of the linearised se (linear interpolation of χ² between
    // samples one se apart); the asymmetry is a whole se (0.268 below,
    // 0.168 above, se 0.100), so the symmetric linearised interval misses
    // both ends by more than that.
    let tol = 0.15 * p.se;
    assert!(
        (lo - exact.0).abs() < tol && (hi - exact.1).abs() < tol,
        "profile [{lo}, {hi}], exact {exact:?}"
    );
    assert!((p.ci95.0 - exact.0).abs() > tol && (p.ci95.1 - exact.1).abs() > tol, "{:?}", p.ci95);
}
