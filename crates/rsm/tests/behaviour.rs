//! Aliasing, bad input, screening, reduction, equations, optimisation.

use approx::assert_relative_eq;
use rsm::*;

fn bbd() -> Vec<Vec<f64>> {
    doe::box_behnken(3, 3).unwrap().runs
}

fn response(x: &[f64]) -> f64 {
    // A known quadratic with a maximum inside the box.
    10.0 + 2.0 * x[0] - 1.0 * x[1] + 0.5 * x[2] + 1.5 * x[0] * x[1]
        - 3.0 * x[0] * x[0]
        - 2.0 * x[1] * x[1]
        - 1.0 * x[2] * x[2]
}

#[test]
fn exact_quadratic_is_recovered_with_its_canonical_maximum() {
    let x = bbd();
    let y: Vec<f64> = x.iter().map(|r| response(r)).collect();
    let f = fit(&Model::quadratic(3), &x, &y).unwrap();
    let expect = [10.0, 2.0, -1.0, 0.5, 1.5, 0.0, 0.0, -3.0, -2.0, -1.0];
    for (b, e) in f.coefficients.iter().zip(expect) {
        assert!((b - e).abs() < 1e-10, "{b} vs {e}");
    }
    let c = canonical(&f);
    assert_eq!(c.kind, "maximum");
    // Stationary point: gradient zero, checked directly.
    let xs = c.stationary_point.unwrap();
    let g0 = 2.0 + 1.5 * xs[1] - 6.0 * xs[0];
    let g1 = -1.0 + 1.5 * xs[0] - 4.0 * xs[1];
    assert!(g0.abs() < 1e-10 && g1.abs() < 1e-10);
    assert_relative_eq!(xs[2], 0.25, max_relative = 1e-10);
}

#[test]
fn aliased_terms_are_named_and_too_few_runs_rejected() {
    let x = bbd();
    let y: Vec<f64> = x.iter().map(|r| response(r)).collect();
    // On a Box-Behnken design A^3 is indistinguishable from A.
    let f = fit(&Model::parse("A + B + A^3", 3).unwrap(), &x, &y).unwrap();
    assert_eq!(f.rank, 3);
    assert_eq!(f.aliased, vec!["A^3".to_string()]);
    assert!(f.coefficients[3].is_nan());
    let e = fit(&Model::cubic(3), &x[..10], &y[..10]).unwrap_err();
    assert!(matches!(e, RsmError::TooFewRuns { runs: 10, terms: 20 }));
    let mut bad = y.clone();
    bad[4] = f64::NAN;
    assert!(matches!(fit(&Model::linear(3), &x, &bad), Err(RsmError::BadResponse { index: 4, .. })));
    assert!(matches!(Model::parse("A + + B", 3), Err(RsmError::Formula { .. })));
    assert!(matches!(Model::parse("A + E", 3), Err(RsmError::Formula { .. })));
    assert!(matches!(Model::parse("A + A", 3), Err(RsmError::Formula { .. })));
    assert!(matches!(Coding::from_range("A", 2.0, 1.0), Err(RsmError::BadRange { .. })));
}

#[test]
fn screening_effects_and_dummy_error() {
    // y = 5 + 3·A − 2·C on a 12-run Plackett-Burman design: effects 6 and −4.
    let d = doe::plackett_burman(12, 11).unwrap().with_center_points(1);
    let y: Vec<f64> = d
        .runs
        .iter()
        .enumerate()
        .map(|(i, r)| 5.0 + 3.0 * r[0] - 2.0 * r[2] + 0.01 * ((i * 7 % 5) as f64 - 2.0))
        .collect();
    let names: Vec<String> = (0..11).map(|i| factor_letter(i).to_string()).collect();
    let dummy: Vec<bool> = (0..11).map(|i| i >= 6).collect();
    let s = screen(&names, &dummy, &d.runs, &y).unwrap();
    assert_eq!(s.runs, 12, "the centre point is left out");
    assert!((s.effects[0].effect - 6.0).abs() < 0.05);
    assert!((s.effects[2].effect + 4.0).abs() < 0.05);
    assert_eq!(s.effects[0].rank, 1);
    assert_eq!(s.effects[2].rank, 2);
    assert_relative_eq!(s.effects[0].sum_of_squares, 12.0 * s.effects[0].effect.powi(2) / 4.0);
    assert_eq!(s.error_df, 5);
    assert!(s.effects[0].p_value < 1e-6 && s.effects[4].p_value > 0.01);
    let total: f64 = s.effects.iter().map(|e| e.contribution_percent).sum();
    assert!((total - 100.0).abs() < 1e-9, "orthogonal: contributions add up to 100 %");
}

#[test]
fn backward_elimination_keeps_hierarchy() {
    let x = bbd();
    // A strong AB interaction but no A main effect: A must stay.
    let y: Vec<f64> =
        x.iter().enumerate().map(|(i, r)| 3.0 * r[0] * r[1] + r[1] + 0.05 * (i as f64 % 3.0 - 1.0)).collect();
    let red = backward_eliminate(&Model::quadratic(3), &x, &y, 0.1).unwrap();
    let names = red.fit.model.names();
    assert!(names.contains(&"AB".to_string()));
    assert!(names.contains(&"A".to_string()), "A is kept for AB: {names:?}");
    assert!(!names.contains(&"C^2".to_string()), "{names:?}");
    assert!(!red.removed.is_empty());
}

#[test]
fn actual_equation_predicts_what_the_coded_one_does() {
    let x = bbd();
    let y: Vec<f64> = x.iter().map(|r| response(r) + r[0] * r[0] * r[1]).collect();
    let f = fit(&Model::parse("A + B + C + AB + A^2 + B^2 + C^2 + A^2B", 3).unwrap(), &x, &y).unwrap();
    let coding = [
        Coding::from_range("A", 0.8e6, 1.6e6).unwrap(),
        Coding::from_range("B", 0.2, 0.4).unwrap(),
        Coding::from_range("C", 0.1, 0.3).unwrap(),
    ];
    let eq = actual_equation(&f, &coding).unwrap();
    for p in [[0.3, -0.2, 0.9], [-1.0, 1.0, 0.0], [0.77, 0.11, -0.5]] {
        let a: Vec<f64> = p.iter().zip(&coding).map(|(c, k)| k.center + c * k.half_range).collect();
        assert_relative_eq!(eval_equation(&eq, &a), f.predict(&p), max_relative = 1e-9);
    }
}

#[test]
fn target_is_hit_inside_the_box_nearest_the_centre_first() {
    let x = bbd();
    let y: Vec<f64> = x.iter().map(|r| 20.0 + 10.0 * r[0] + 5.0 * r[1]).collect();
    let f = fit(&Model::linear(3), &x, &y).unwrap();
    let sols = hit_target(&f, 27.0, 0.0, 90.0, 30, 0.2).unwrap();
    assert!(sols.len() > 1, "a plane of solutions");
    for s in &sols {
        assert!((s.predicted - 27.0).abs() < 1e-6);
        assert!(s.x.iter().all(|v| v.abs() <= 1.0));
        assert!(s.desirability > 0.999);
    }
    // Nearest to the centre on the plane 10a + 5b = 7: (0.56, 0.28, 0), |x| = 0.626.
    assert!(
        (sols[0].distance_from_center - (0.56f64.powi(2) + 0.28f64.powi(2)).sqrt()).abs() < 0.02,
        "{:?}",
        sols[0]
    );
    // A target the surface cannot reach in the box gives nothing.
    assert!(hit_target(&f, 80.0, 0.0, 90.0, 20, 0.2).unwrap().is_empty());
}

#[test]
fn box_cox_suggests_log_for_multiplicative_noise() {
    let x = doe::box_behnken(3, 5).unwrap().runs;
    let mut rng = 1u64;
    let y: Vec<f64> = x
        .iter()
        .map(|r| {
            rng = rng.wrapping_mul(6364136223846793005).wrapping_add(1);
            let u = (rng >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            (1.0 + 1.2 * r[0] + 0.8 * r[1] + 0.5 * r[2] + 0.3 * u).exp()
        })
        .collect();
    let f = fit(&Model::linear(3), &x, &y).unwrap();
    let b = box_cox(&f).unwrap();
    assert!(b.low <= 0.0 && 0.0 <= b.high, "{b:?}");
    assert!(!b.none_needed, "{b:?}");
    let d = diagnostics(&f);
    assert_eq!(d.cooks_distance.len(), y.len());
}
