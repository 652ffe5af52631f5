//! The censored-normal fit against an independent maximisation by scipy
//! (`fixtures/make_censored.py`), on the paper's own saturated tables.

use rsm::{censored_backward_eliminate, censored_fit, fit, lr_tests, Model};
use serde_json::Value;

fn fixture() -> Value {
    let text = include_str!("fixtures/censored_reference.json");
    serde_json::from_str(text).unwrap()
}

fn data(v: &Value) -> (Vec<Vec<f64>>, Vec<f64>, f64) {
    let x = v["x"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r.as_array().unwrap().iter().map(|c| c.as_f64().unwrap()).collect())
        .collect();
    let y = v["y"].as_array().unwrap().iter().map(|c| c.as_f64().unwrap()).collect();
    (x, y, v["limit"].as_f64().unwrap())
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|c| c.as_f64().unwrap()).collect()
}

fn check(case: &str, k: usize) {
    let fx = fixture();
    let v = &fx[case];
    let (x, y, limit) = data(v);
    let f = censored_fit(&Model::linear(k), &x, &y, limit).unwrap();
    let b = floats(&v["coefficients"]);
    let se = floats(&v["std_errors"]);
    for j in 0..b.len() {
        assert!((f.coefficients[j] - b[j]).abs() < 1e-4 * b[j].abs().max(1.0), "{case} b{j}");
        assert!(
            (f.std_errors[j] - se[j]).abs() < 2e-3 * se[j],
            "{case} se{j}: {} vs {}",
            f.std_errors[j],
            se[j]
        );
    }
    let sigma = v["sigma"].as_f64().unwrap();
    assert!((f.sigma - sigma).abs() < 1e-5 * sigma);
    let ll = v["log_likelihood"].as_f64().unwrap();
    assert!((f.log_likelihood - ll).abs() < 1e-7 * ll.abs());
}

#[test]
fn paper_table6_linear_matches_scipy() {
    check("table6_linear", 4);
}

#[test]
fn synthetic_matches_scipy_and_recovers_the_truth() {
    check("synthetic", 2);
    let fx = fixture();
    let (x, y, limit) = data(&fx["synthetic"]);
    let f = censored_fit(&Model::linear(2), &x, &y, limit).unwrap();
    // Truth 60 + 25 A − 10 B, σ = 4; within three standard errors.
    for (j, truth) in [60.0, 25.0, -10.0].iter().enumerate() {
        assert!((f.coefficients[j] - truth).abs() < 3.0 * f.std_errors[j]);
    }
    // Least squares through the capped values underestimates the slope of A.
    let ols = fit(&Model::linear(2), &x, &y).unwrap();
    assert!(ols.coefficients[1] < f.coefficients[1] - 2.0);
}

#[test]
fn paper_table3_is_separable_and_is_reported_so() {
    // scipy's optimiser drifts to coefficients in the hundreds with standard
    // errors near 1e5: no maximum. We must say so, not return numbers.
    let fx = fixture();
    let v = &fx["table3"];
    assert!(floats(&v["std_errors"])[0] > 1e4);
    let (x, y, limit) = data(v);
    let err = censored_fit(&Model::linear(6), &x, &y, limit).unwrap_err();
    // Here the eight uncensored runs already alias F: either way, an error.
    assert!(err.to_string().contains("separa"), "{err}");
}

#[test]
fn no_censoring_equals_least_squares() {
    let fx = fixture();
    let (x, y, _) = data(&fx["table6_linear"]);
    let f = censored_fit(&Model::linear(4), &x, &y, 1e9).unwrap();
    let ols = fit(&Model::linear(4), &x, &y).unwrap();
    for j in 0..5 {
        assert!((f.coefficients[j] - ols.coefficients[j]).abs() < 1e-8 * ols.coefficients[j].abs().max(1.0));
    }
    // The ML σ is the RSS/n one.
    assert!((f.sigma - (ols.sse / y.len() as f64).sqrt()).abs() < 1e-8);
}

#[test]
fn likelihood_ratio_tests_and_reduction() {
    let fx = fixture();
    let (x, y, limit) = data(&fx["synthetic"]);
    // A useless quadratic term on B is removed, A and B stay.
    let m = Model::parse("A + B + B^2", 2).unwrap();
    let full = censored_fit(&m, &x, &y, limit).unwrap();
    let t = lr_tests(&full).unwrap();
    assert!(t.iter().find(|r| r.term == "A").unwrap().p_value < 1e-6);
    let (reduced, removed) = censored_backward_eliminate(&m, &x, &y, limit, 0.05).unwrap();
    assert!(reduced.model.position("A").is_some() && reduced.model.position("B").is_some());
    assert_eq!(removed.len(), 1);
    assert_eq!(removed[0].0, "B^2");
}
