//! Clump grains in the scenarios: the clump has the sphere's volume, a
//! sphere model reads and hashes as before, bad shapes are refused by
//! field, and elongated grains stand steeper than spheres.

use scenarios::*;

#[test]
fn a_clump_grain_has_the_volume_of_the_sphere_it_replaces() {
    let r: f64 = 2.5e-3;
    let sphere = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    for g in [
        GrainShape::Dimer { spacing: 0.5 },
        GrainShape::Trimer { spacing: 0.4 },
        GrainShape::Tetrahedron { spacing: 0.6 },
    ] {
        let (shape, bound) = g.clump(r).unwrap().unwrap();
        let p = shape.mass_properties("grain").unwrap();
        assert!((p.volume - sphere).abs() < 1e-3 * sphere, "{}: {} vs {sphere}", g.label(), p.volume);
        assert!(bound > r && bound < 3.0 * r, "{}: bounding radius {bound}", g.label());
    }
    // A dimer of spacing s is 1 + s long over its width.
    let (shape, _) = GrainShape::Dimer { spacing: 0.5 }.clump(r).unwrap().unwrap();
    let (a, b) = (&shape.spheres[0], &shape.spheres[1]);
    let aspect = ((a.centre - b.centre).norm() + 2.0 * a.radius) / (2.0 * a.radius);
    assert!((aspect - 1.5).abs() < 1e-12, "{aspect}");
    assert!(GrainShape::Sphere.clump(r).unwrap().is_none());
}

#[test]
fn a_sphere_model_is_written_without_a_grain_field() {
    // Run caches key on the written model: a sphere model's key is the one
    // it had before grains had a shape.
    let text = serde_json::to_string(&SoilModel::default()).unwrap();
    assert!(!text.contains("grain"), "{text}");
    let dimer = SoilModel { grain: GrainShape::Dimer { spacing: 0.5 }, ..SoilModel::default() };
    let text = serde_json::to_string(&dimer).unwrap();
    assert!(text.contains(r#""grain":{"kind":"dimer","spacing":0.5}"#), "{text}");
    let back: SoilModel = serde_json::from_str(&text).unwrap();
    assert_eq!(back, dimer);
}

#[test]
fn bad_grains_are_refused_by_field() {
    let m = SoilModel { grain: GrainShape::Dimer { spacing: 0.95 }, ..SoilModel::default() };
    let e = m.table().unwrap_err().to_string();
    assert!(e.contains("grain.spacing") && e.contains("0.95"), "{e}");
    let m =
        SoilModel { grain: GrainShape::Trimer { spacing: 0.5 }, radius_spread: 0.1, ..SoilModel::default() };
    let e = m.table().unwrap_err().to_string();
    assert!(e.starts_with("grain") && e.contains("mono-sized"), "{e}");
    let e = serde_json::from_str::<SoilModel>(r#"{"grain":{"kind":"cube","spacing":0.5}}"#)
        .unwrap_err()
        .to_string();
    assert!(e.contains("cube"), "{e}");
}

#[test]
fn dimers_heap_steeper_than_spheres_without_rolling_resistance() {
    // Cohesionless, moderate friction, no rolling resistance: spheres roll
    // out flat, while elongated grains cannot roll (the effect that
    // rolling resistance stands in for).
    let mut spheres = SoilModel::default();
    spheres.soil_soil.surface_energy = 0.0;
    spheres.soil_soil.static_friction = 0.5;
    spheres.soil_soil.rolling_friction = 0.0;
    let dimers = SoilModel { grain: GrainShape::Dimer { spacing: 0.6 }, ..spheres.clone() };
    let cfg = CollapseConfig::preset(Fidelity::Test);
    let angle = |m: &SoilModel| {
        let o = run_collapse(m, &cfg, 1).unwrap();
        (o.get("angle_line_fit").unwrap(), o.get("particles").unwrap())
    };
    let (a_s, _) = angle(&spheres);
    let (a_d, n_d) = angle(&dimers);
    assert_eq!(n_d, 2.0 * cfg.particles as f64, "two spheres a grain, as many grains, none ran out");
    assert!(a_d > a_s + 5.0, "dimers {a_d:.1}° vs spheres {a_s:.1}°");
}
