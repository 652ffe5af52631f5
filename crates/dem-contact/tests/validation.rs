//! Bad input gives a typed error naming the field, never a panic.

use dem_contact::*;

fn field_of(e: ContactError) -> &'static str {
    let ContactError::InvalidParameter { field, .. } = e;
    field
}

#[test]
fn bad_material_fields_are_named() {
    let ok = Material::default();
    let cases: Vec<(Material, &str)> = vec![
        (Material { shear_modulus: 0.0, ..ok }, "shear_modulus"),
        (Material { shear_modulus: -1.0, ..ok }, "shear_modulus"),
        (Material { shear_modulus: f64::NAN, ..ok }, "shear_modulus"),
        (Material { density: 0.0, ..ok }, "density"),
        (Material { density: f64::INFINITY, ..ok }, "density"),
        (Material { poisson_ratio: 0.5, ..ok }, "poisson_ratio"),
        (Material { poisson_ratio: -1.0, ..ok }, "poisson_ratio"),
        (Material { poisson_ratio: f64::NAN, ..ok }, "poisson_ratio"),
    ];
    for (m, field) in cases {
        assert_eq!(field_of(m.validate().unwrap_err()), field, "{m:?}");
        assert!(PairConstants::new(&m, &ok, &PairCoefficients::default()).is_err());
    }
    assert!(ok.validate().is_ok());
    assert!(Material { poisson_ratio: -0.99, ..ok }.validate().is_ok());
}

#[test]
fn bad_pair_coefficients_are_named() {
    let ok = PairCoefficients::default();
    let cases = vec![
        (PairCoefficients { restitution: 0.0, ..ok }, "restitution"),
        (PairCoefficients { restitution: 1.01, ..ok }, "restitution"),
        (PairCoefficients { restitution: f64::NAN, ..ok }, "restitution"),
        (PairCoefficients { static_friction: -0.1, ..ok }, "static_friction"),
        (PairCoefficients { rolling_friction: -0.1, ..ok }, "rolling_friction"),
        (PairCoefficients { rolling_friction: f64::NAN, ..ok }, "rolling_friction"),
        (PairCoefficients { surface_energy: -1.0, ..ok }, "surface_energy"),
    ];
    for (c, field) in cases {
        assert_eq!(field_of(c.validate().unwrap_err()), field, "{c:?}");
    }
    assert!(PairCoefficients { restitution: 1.0, ..ok }.validate().is_ok());
}

#[test]
fn bad_epsd_parameters_are_named() {
    let bad = RollingResistance::Epsd(EpsdParams { damping_ratio: -1.0, ..Default::default() });
    assert_eq!(field_of(bad.validate().unwrap_err()), "damping_ratio");
    let bad = HertzMindlinJkr {
        rolling: RollingResistance::Epsd(EpsdParams { plastic_damping_factor: 2.0, ..Default::default() }),
        ..Default::default()
    };
    assert_eq!(field_of(bad.validate().unwrap_err()), "plastic_damping_factor");
}

#[test]
fn files_round_trip_and_reject_unknown_fields() {
    let m: Material =
        serde_json::from_str(r#"{"shear_modulus": 1.2e6, "poisson_ratio": 0.2, "density": 1661}"#).unwrap();
    assert_eq!(m, Material::default());
    let e = serde_json::from_str::<Material>(
        r#"{"shear_modulus_mpa": 1.2, "poisson_ratio": 0.2, "density": 1661}"#,
    )
    .unwrap_err();
    assert!(e.to_string().contains("shear_modulus_mpa"), "{e}");
    let model: HertzMindlinJkr =
        serde_json::from_str(r#"{"rolling": {"model": "epsd", "damping_ratio": 0.2}}"#).unwrap();
    assert!(matches!(model.rolling, RollingResistance::Epsd(p) if p.damping_ratio == 0.2));
    let text = serde_json::to_string(&model).unwrap();
    assert_eq!(serde_json::from_str::<HertzMindlinJkr>(&text).unwrap(), model);
}
