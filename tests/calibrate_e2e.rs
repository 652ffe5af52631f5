//! The whole `calibrate` and `verify-furrow` pipeline at `test` fidelity on
//! the real engine (a smaller factor set than the paper's eleven, so that
//! CI stays fast): every stage runs, the report is consistent, a rerun
//! reads everything from the cache and gives the same report bitwise.

use calibration::{
    calibrate, verify_furrow, write_furrow_report, write_report, Cache, CalibrationConfig, FactorSpec,
    FurrowMeasurement, MeasuredStation, Parameter, Runner, Silent,
};
use scenarios::Fidelity;

fn config() -> CalibrationConfig {
    let f = |name: &str, parameter, low, high| FactorSpec {
        name: name.into(),
        parameter,
        low,
        high,
        log_scale: false,
    };
    let mut factors = vec![
        f("C rolling friction", Parameter::RollingFriction, 0.1, 0.4),
        f("D surface energy", Parameter::SurfaceEnergy, 0.0, 0.4),
        f("F static friction", Parameter::StaticFriction, 0.2, 0.6),
    ];
    for l in ["G", "H", "I", "J"] {
        factors.push(f(&format!("{l} dummy"), Parameter::Dummy, -1.0, 1.0));
    }
    let mut c = CalibrationConfig { target_angle_deg: 30.0, factors, ..CalibrationConfig::default() };
    c.screening.runs = 8;
    c.screening.min_factors = 3;
    c.screening.max_contractions = 1;
    c.ascent.refinements = 1;
    c.ascent.max_extensions = 2;
    c.surface.center_points = 3;
    c.surface.max_shrinks = 1;
    c.verify.seeds = 2;
    c
}

#[test]
fn calibrate_and_verify_furrow_end_to_end_at_test_fidelity() {
    let cache = tempfile::tempdir().unwrap();
    let out = tempfile::tempdir().unwrap();
    let cfg = config();
    let runner = Runner::new(Cache::open(cache.path()).unwrap(), 2, &Silent, None).unwrap();
    let r = calibrate(&cfg, Fidelity::Test, &runner).unwrap();
    let computed = runner.stats().computed;
    assert!(computed >= 9 + 5 + 15 + 2 - 3, "every stage ran: {computed} runs");
    // Structure and internal consistency.
    assert_eq!(r.screening.rounds.last().unwrap().runs.len(), 9);
    assert_eq!(r.screening.selected.len(), 3);
    assert!(r.ascent.points.len() >= 3);
    assert_eq!(r.surface.runs.len(), 15, "Box-Behnken, 3 factors, 3 centre points");
    let best = &r.surface.solutions[0];
    let hit = r.surface.notes.iter().all(|n| !n.contains("does not reach"));
    if hit {
        assert!(
            (best.predicted_deg - cfg.target_angle_deg).abs() < 1e-6,
            "optimum's prediction is the target"
        );
        assert!(best.coded.iter().all(|c| c.abs() <= 1.0 + 1e-12), "inside the design region");
    }
    assert_eq!(r.optimum.predicted_deg, best.predicted_deg);
    for f in &r.surface.factors {
        assert_eq!(f.parameter.get(&r.optimum.model), r.optimum.settings[&f.name]);
    }
    let v = &r.verification;
    assert_eq!(v.runs.len(), 2);
    assert!(v.std_dev_deg.is_finite());
    assert!((v.deviation_from_target_percent - 100.0 * (v.mean_deg - 30.0).abs() / 30.0).abs() < 1e-9);
    assert!((v.deviation_from_prediction_deg - (v.mean_deg - r.optimum.predicted_deg)).abs() < 1e-9);
    let files = write_report(&r, out.path()).unwrap();
    assert!(files.plots.len() >= 7, "pareto, ascent, fit quality (2), three contours");
    // Each contour plot reads at a glance: a title saying what is shown,
    // units on both axes, a colour scale, and isolines with their labels
    // (or, for a surface without a term in its factors, a note that it is
    // flat), the optimum marked.
    let contours: Vec<_> = files.plots.iter().filter(|p| p.to_string_lossy().contains("contour_")).collect();
    assert!(!contours.is_empty());
    for p in contours {
        let svg = std::fs::read_to_string(p).unwrap();
        assert!(svg.contains("Predicted angle of repose"), "{}: title", p.display());
        assert!(svg.contains("angle (°)"), "{}: colour scale", p.display());
        assert!(svg.contains("optimum"), "{}: optimum", p.display());
        let units = ["(Pa)", "(J/m^2)", "(-)"];
        assert!(
            svg.matches(" (").count() >= 2 && units.iter().any(|u| svg.contains(u)),
            "{}: units",
            p.display()
        );
        assert!(
            svg.contains("°</text>") || svg.contains("° target") || svg.contains("flat:"),
            "{}: isolines",
            p.display()
        );
    }
    // Every other plot: a title and both axes named with their units.
    let expect: [(&str, &[&str]); 4] = [
        ("pareto.svg", &["Screening effects", "(degrees, high − low)"]),
        ("ascent.svg", &["path coordinate t (coded)", "angle of repose (deg)"]),
        ("predicted_vs_simulated.svg", &["simulated (deg)", "predicted (deg)"]),
        ("residuals.svg", &["Residuals (simulated − predicted) by run", "residual (deg)"]),
    ];
    for (name, texts) in expect {
        let p = files.plots.iter().find(|p| p.ends_with(name)).unwrap_or_else(|| panic!("{name} written"));
        let svg = std::fs::read_to_string(p).unwrap();
        for t in texts {
            assert!(svg.contains(&t.replace('&', "&amp;")), "{name}: {t}");
        }
    }
    // A rerun reads every run from the cache: same report, bitwise.
    let again = Runner::new(Cache::open(cache.path()).unwrap(), 2, &Silent, None).unwrap();
    let r2 = calibrate(&cfg, Fidelity::Test, &again).unwrap();
    assert_eq!(again.stats().computed, 0);
    assert_eq!(serde_json::to_string(&r2).unwrap(), serde_json::to_string(&r).unwrap());

    // Verify on the test furrow with a measurement of the test opener's
    // depth (45 mm) and top width (50 mm).
    let measured = FurrowMeasurement {
        description: "test: the test opener's depth and top width".into(),
        example: true,
        stations: [0.18, 0.22, 0.26]
            .iter()
            .map(|&x| MeasuredStation { x_m: x, width_mm: 50.0, depth_mm: 45.0 })
            .collect(),
        draught_force_n: None,
    };
    let fr = verify_furrow(&r.optimum.model, &measured, Fidelity::Test, 1, &runner).unwrap();
    assert_eq!(fr.stations.len(), 3);
    for s in &fr.stations {
        assert!(s.simulated_depth_mm > 10.0 && s.simulated_depth_mm < 60.0, "{s:?}");
        let eq8 =
            50.0 * ((50.0 - s.simulated_width_mm).abs() / 50.0 + (45.0 - s.simulated_depth_mm).abs() / 45.0);
        // A width that cannot be measured (a bank below the surface level at
        // the last station of the tiny test bin) propagates as NaN.
        if s.simulated_width_mm.is_finite() {
            assert!((s.comprehensive_error_percent - eq8).abs() < 1e-9, "{s:?}");
        } else {
            assert!(s.comprehensive_error_percent.is_nan(), "{s:?}");
        }
    }
    let measured_widths = fr.stations.iter().filter(|s| s.simulated_width_mm.is_finite()).count();
    assert!(measured_widths >= 2, "{:?}", fr.stations);
    assert!(fr.draught_force_n > 0.0);
    let ff = write_furrow_report(&fr, out.path()).unwrap();
    assert_eq!(ff.plots.len(), 3);
    assert!(std::fs::read_to_string(&ff.markdown).unwrap().contains("EXAMPLE"));
}
