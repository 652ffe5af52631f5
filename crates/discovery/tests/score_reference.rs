//! The score test and Holm's correction against statsmodels
//! (`fixtures/make_score.py`): in a linear model with known variance the
//! score statistic equals the Wald z of the added regressor.

use discovery::diagnose::{diagnose, holm};
use discovery::*;
use serde::Deserialize;

#[derive(Deserialize)]
struct Reference {
    x1: Vec<f64>,
    x2: Vec<f64>,
    s_a: Vec<f64>,
    s_b: Vec<f64>,
    y: Vec<f64>,
    intercept: f64,
    z_a: f64,
    z_b: f64,
    chi2_base: f64,
    beta_base: Vec<f64>,
    holm_p: Vec<f64>,
    holm_adjusted: Vec<f64>,
}

fn reference() -> Reference {
    serde_json::from_str(include_str!("fixtures/score_reference.json")).unwrap()
}

/// y = intercept + b1·x1 + b2·x2 + φa·s_a + φb·s_b, with b1, b2 read from
/// `static_friction`, `restitution` and φa, φb from `rolling_friction`,
/// `radius_spread`.
fn linear(r: &Reference) -> FnSimulator<impl Fn(&ParamSet) -> Vec<f64> + '_> {
    let f = move |p: &ParamSet| {
        (0..r.y.len())
            .map(|k| {
                r.intercept
                    + p["static_friction"] * r.x1[k]
                    + p["restitution"] * r.x2[k]
                    + p["rolling_friction"] * r.s_a[k]
                    + p["radius_spread"] * r.s_b[k]
            })
            .collect()
    };
    FnSimulator { name: "linear".into(), f }
}

fn data(r: &Reference) -> MeasurementSet {
    let n = r.y.len();
    let text = serde_json::json!({
        "description": "linear reference",
        "experiments": [{
            "name": "lin", "scenario": "shear",
            "observables": [{
                "name": "peak_shear_stress", "unit": "Pa", "x_unit": "Pa",
                "x": (1..=n).map(|k| k as f64).collect::<Vec<_>>(),
                "values": r.y, "uncertainties": vec![1.0; n]
            }]
        }]
    });
    let set: MeasurementSet = serde_json::from_value(text).unwrap();
    set.validate("(test)").unwrap();
    set
}

#[test]
fn score_statistic_equals_the_statsmodels_wald_z() {
    let r = reference();
    let set = data(&r);
    let reg = Registry::new();
    let model: ModelSpec = serde_json::from_value(serde_json::json!({
        "parameters": { "static_friction": 0.0, "restitution": 0.0 },
        "free": [
            { "parameter": "static_friction", "low": -10.0, "high": 10.0 },
            { "parameter": "restitution", "low": -10.0, "high": 10.0 }
        ]
    }))
    .unwrap();
    model.validate("(test)", &reg).unwrap();
    let (z_a, z_b, chi2, beta) = (r.z_a, r.z_b, r.chi2_base, r.beta_base.clone());
    let sim = linear(&r);
    let opts = FitOptions {
        seeds: vec![1],
        max_iterations: 200,
        tolerance: 1e-14,
        chi2_tolerance: 0.0,
        max_rejections: 50,
        ..FitOptions::default()
    };
    let f = fit(&sim, &set, &model, &reg, &opts).unwrap();
    assert!((f.comparison.chi2 - chi2).abs() < 1e-8 * chi2, "{} vs {chi2}", f.comparison.chi2);
    for (p, b) in f.free.iter().zip(&beta) {
        assert!((p.value - b).abs() < 1e-5, "{} = {} vs {b}", p.parameter, p.value);
    }
    let d = diagnose(
        &sim,
        &set,
        &f,
        &reg,
        &DiagnoseOptions {
            candidates: vec!["rolling_resistance".into(), "polydispersity".into()],
            confirm_top: 0,
            ..Default::default()
        },
    )
    .unwrap();
    let t = |name: &str| d.ranked.iter().find(|t| t.effect.name == name).unwrap().statistic;
    assert!(
        (t("rolling_resistance") - z_a).abs() < 1e-5 * z_a.abs().max(1.0),
        "{} vs {z_a}",
        t("rolling_resistance")
    );
    assert!(
        (t("polydispersity") - z_b).abs() < 1e-5 * z_b.abs().max(1.0),
        "{} vs {z_b}",
        t("polydispersity")
    );
    // The linearised χ² after adding is exact in a linear model.
    let a = d.ranked.iter().find(|t| t.effect.name == "rolling_resistance").unwrap();
    if z_a > 0.0 {
        assert!((a.predicted_chi2 - (chi2 - z_a * z_a)).abs() < 1e-6 * chi2);
    }
}

#[test]
fn holm_matches_statsmodels() {
    let r = reference();
    let got = holm(&r.holm_p);
    for (g, w) in got.iter().zip(&r.holm_adjusted) {
        assert!((g - w).abs() < 1e-12, "{got:?} vs {:?}", r.holm_adjusted);
    }
}
