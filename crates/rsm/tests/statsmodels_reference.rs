//! rsm against statsmodels on the paper's Table 6 (fixture made by
//! `tests/fixtures/make_fixtures.py`, kept beside it).

use serde_json::Value;

fn table6() -> (Vec<Vec<f64>>, Vec<f64>) {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/paper/table6_box_behnken.csv"
    ))
    .unwrap();
    let mut x = Vec::new();
    let mut y = Vec::new();
    for line in text.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|s| s.trim().parse().unwrap()).collect();
        x.push(vec![(v[1] - 1.2) / 0.4, (v[2] - 0.3) / 0.1, (v[3] - 0.2) / 0.1, (v[4] - 1.5) / 0.5]);
        y.push(v[5]);
    }
    // Coded levels are exactly −1, 0, 1: round away the decimal noise.
    for r in &mut x {
        for c in r.iter_mut() {
            *c = c.round();
        }
    }
    (x, y)
}

fn reference() -> Value {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/table6_reference.json"))
            .unwrap();
    serde_json::from_str(&text).unwrap()
}

fn close(a: f64, b: f64, what: &str) {
    let tol = 1e-8 * b.abs().max(1e-6);
    assert!((a - b).abs() <= tol, "{what}: ours {a}, statsmodels {b}");
}

fn check(key: &str, formula: &str) {
    let (x, y) = table6();
    let r = &reference()[key];
    let model = rsm::Model::parse(formula, 4).unwrap();
    let names: Vec<String> =
        r["terms"].as_array().unwrap().iter().map(|v| v.as_str().unwrap().to_string()).collect();
    assert_eq!(model.names(), names);
    let f = rsm::fit(&model, &x, &y).unwrap();
    assert_eq!(f.rank, model.len());
    assert!(f.aliased.is_empty());
    for (j, b) in r["coefficients"].as_array().unwrap().iter().enumerate() {
        close(f.coefficients[j], b.as_f64().unwrap(), &format!("{key} coefficient {}", names[j]));
        close(f.std_errors[j], r["std_errors"][j].as_f64().unwrap(), &format!("{key} SE {}", names[j]));
    }
    let a = rsm::anova(&f).unwrap();
    for name in &names[1..] {
        let row = a.row(name).unwrap();
        close(row.sum_of_squares, r["type3_ss"][name].as_f64().unwrap(), &format!("{key} SS {name}"));
        close(row.p_value, r["type3_p"][name].as_f64().unwrap(), &format!("{key} p {name}"));
    }
    let get = |k: &str| r[k].as_f64().unwrap();
    let m = a.row("Model").unwrap();
    close(m.sum_of_squares, get("model_ss"), "model SS");
    assert_eq!(m.df as i64, r["model_df"].as_i64().unwrap());
    close(m.p_value, get("model_p"), "model p");
    close(a.row("Residual").unwrap().sum_of_squares, get("residual_ss"), "residual SS");
    let lof = a.row("Lack of Fit").unwrap();
    close(lof.sum_of_squares, get("lack_of_fit_ss"), "lack of fit SS");
    assert_eq!(lof.df as i64, r["lack_of_fit_df"].as_i64().unwrap());
    close(lof.p_value, get("lack_of_fit_p"), "lack of fit p");
    let pe = a.row("Pure Error").unwrap();
    close(pe.sum_of_squares, get("pure_error_ss"), "pure error SS");
    assert_eq!(pe.df as i64, r["pure_error_df"].as_i64().unwrap());
    close(a.row("Cor Total").unwrap().sum_of_squares, get("cor_total_ss"), "cor total");
    let s = &a.stats;
    close(s.r_squared, get("r_squared"), "R²");
    close(s.adj_r_squared, get("adj_r_squared"), "adjusted R²");
    close(s.pred_r_squared, get("pred_r_squared"), "predicted R²");
    close(s.press, get("press"), "PRESS");
    close(s.std_dev, get("std_dev"), "std dev");
    close(s.cv_percent, get("cv_percent"), "CV");
    close(s.adeq_precision, get("adeq_precision"), "Adeq Precision");
}

#[test]
fn full_quadratic_on_box_behnken_matches_statsmodels() {
    check("quadratic", "A + B + C + D + AB + AC + AD + BC + BD + CD + A^2 + B^2 + C^2 + D^2");
}

#[test]
fn paper_reduced_cubic_matches_statsmodels() {
    check(
        "paper_reduced_cubic",
        "A + B + C + D + AB + AC + BC + B^2 + C^2 + D^2 + A^2B + A^2C + AB^2 + B^2C",
    );
}

#[test]
fn standard_quadratic_model_is_the_formula_one() {
    let m = rsm::Model::quadratic(4);
    assert_eq!(m.formula(), "A + B + C + D + AB + AC + AD + BC + BD + CD + A^2 + B^2 + C^2 + D^2");
}

#[test]
fn an_intercept_only_model_round_trips_through_its_formula() {
    let mut m = rsm::Model::linear(2);
    m = m.without(2).without(1);
    assert_eq!(m.formula(), "1");
    assert_eq!(rsm::Model::parse(&m.formula(), 2).unwrap(), m);
}

#[test]
fn fit_summary_sequential_sums_add_up_to_the_statsmodels_quadratic_model() {
    let (x, y) = table6();
    let s = rsm::fit_summary(4, &x, &y).unwrap();
    let names: Vec<&str> = s.iter().map(|r| r.source.as_str()).collect();
    assert_eq!(&names[..3], &["Linear", "2FI", "Quadratic"]);
    let seq: f64 = s[..3].iter().map(|r| r.sequential_ss).sum();
    close(
        seq,
        reference()["quadratic"]["model_ss"].as_f64().unwrap(),
        "linear + 2FI + quadratic sequential SS",
    );
    assert_eq!(s[0].df + s[1].df + s[2].df, 14);
    close(
        s[2].stats.r_squared,
        reference()["quadratic"]["r_squared"].as_f64().unwrap(),
        "quadratic R² in the summary",
    );
    // The full cubic is aliased on a Box-Behnken design, and says so.
    if let Some(c) = s.get(3) {
        assert!(!c.aliased.is_empty(), "cubic terms aliased on a BBD");
    }
}
