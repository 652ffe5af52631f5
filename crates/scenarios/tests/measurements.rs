//! Furrow and shear measurements on synthetic data with known answers.

use scenarios::*;

#[test]
fn v_furrow_width_and_depth_are_recovered() {
    // Surface at 0.30 m, a V furrow 90 mm deep and 100 mm wide at the top,
    // centred at y = 0.3, with 20 mm ridges of thrown soil beside it.
    let (h0, depth, width, yc) = (0.30, 0.09, 0.10, 0.3);
    let y: Vec<f64> = (0..=600).map(|i| i as f64 * 1e-3).collect();
    let h: Vec<f64> = y
        .iter()
        .map(|&y| {
            let d = (y - yc).abs();
            if d < width / 2.0 {
                h0 - depth * (1.0 - d / (width / 2.0))
            } else if d < width / 2.0 + 0.04 {
                h0 + 0.02 * (1.0 - (d - width / 2.0 - 0.02).abs() / 0.02)
            } else {
                h0
            }
        })
        .collect();
    let s = measure_section(&y, &h, 0.1).unwrap();
    assert!((s.surface - h0).abs() < 1e-12);
    assert!((s.depth - depth).abs() < 1e-9, "depth {}", s.depth);
    assert!((s.width - width).abs() < 2e-3, "width {}", s.width);
    assert!((s.centre - yc).abs() < 1e-3);
    // Eq. 8 with the paper's errors: 14.02 % and 9.18 % give 11.60 %.
    let e = comprehensive_error((100.0, 90.0), (100.0 * (1.0 + 0.1402), 90.0 * (1.0 - 0.0918)));
    assert!((e - 11.60).abs() < 1e-9, "{e}");
}

#[test]
fn mohr_coulomb_returns_the_known_angle_and_cohesion() {
    let phi: f64 = 33.22;
    let c = 4254.0; // Pa: 12.76 N on the 61.8 mm ZJ box (area 3.0e-3 m²)
    let pts: Vec<(f64, f64)> =
        [100e3, 200e3, 300e3, 400e3].iter().map(|s| (*s, c + s * phi.to_radians().tan())).collect();
    let m = fit_mohr_coulomb(&pts).unwrap();
    assert!((m.friction_angle_deg - phi).abs() < 1e-9);
    assert!((m.cohesion - c).abs() < 1e-6);
    let area = std::f64::consts::PI * 0.0618f64.powi(2) / 4.0;
    assert!((m.cohesion_force(area) - 12.76).abs() < 0.01, "{}", m.cohesion_force(area));
    assert!(fit_mohr_coulomb(&pts[..1]).is_none());
}

#[test]
fn observables_with_unmeasured_values_survive_a_json_round_trip() {
    use scenarios::{Observables, Profile, Provenance};
    let mut o = Observables::new(Provenance {
        scenario: "x".into(),
        fidelity: "test".into(),
        seed: 3,
        code_version: "0".into(),
        inputs: serde_json::json!({}),
    });
    o.scalar("angle_of_repose", f64::NAN, "deg");
    o.scalar("runout_length", 0.1 + 0.2, "m");
    o.profiles.insert(
        "surface".into(),
        Profile { x: vec![0.0, 0.005], y: vec![f64::NAN, 1.0 / 3.0], x_unit: "m".into(), y_unit: "m".into() },
    );
    let text = serde_json::to_string(&o).unwrap();
    let back: Observables = serde_json::from_str(&text).unwrap();
    assert!(back.get("angle_of_repose").unwrap().is_nan());
    assert_eq!(back.get("runout_length").unwrap().to_bits(), (0.1f64 + 0.2).to_bits());
    let p = &back.profiles["surface"];
    assert!(p.y[0].is_nan() && p.y[1].to_bits() == (1.0f64 / 3.0).to_bits());
    assert_eq!(serde_json::to_string(&back).unwrap(), text);
}
