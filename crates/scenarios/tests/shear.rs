//! The direct shear test: cohesionless spheres give a friction angle in the
//! range the literature reports for such spheres; the area correction is
//! the circle-overlap formula; bad set-ups are refused by name.

use scenarios::*;

fn stiff(surface_energy: f64) -> SoilModel {
    // G = 50 MPa keeps overlaps near 1 % at these stresses.
    let mut m = SoilModel::default();
    m.soil.shear_modulus = 5.0e7;
    m.soil_soil.static_friction = 0.5;
    m.soil_soil.rolling_friction = 0.1;
    m.soil_soil.surface_energy = surface_energy;
    m
}

/// The dry `test` sample (seed 1), run once for the tests that need it.
fn dry() -> &'static Observables {
    static DRY: std::sync::OnceLock<Observables> = std::sync::OnceLock::new();
    DRY.get_or_init(|| run_shear(&stiff(0.0), &ShearConfig::preset(Fidelity::Test), 1).unwrap())
}

#[test]
fn cohesionless_spheres_shear_like_spheres() {
    let dry = dry();
    let phi = dry.get("friction_angle").unwrap();
    // Monodisperse spheres with μ = 0.5 and a little rolling resistance:
    // simulations report critical-state friction angles of about 20-25° and
    // peaks up to about 35° for dense packings (Thornton 2000; Härtl and Ooi
    // 2008); a poured, lightly consolidated sample sits at the low end.
    assert!((15.0..36.0).contains(&phi), "friction angle {phi}");
    assert!(dry.get("max_mean_overlap_ratio").unwrap() < 0.05, "stiff enough for Hertz");
    assert!(dry.get("inertial_number").unwrap() < 1e-3, "quasi-static");
    assert!(dry.get("mohr_coulomb_r_squared").unwrap() > 0.9, "a straight strength line");
    let peaks = &dry.profiles["peak_shear_stress"];
    assert!(
        peaks.y.windows(2).all(|w| w[1] > w[0]),
        "more normal stress, more shear strength: {:?}",
        peaks.y
    );
    // The servo held the normal stress during shear.
    let e = dry.get("normal_stress_error").unwrap();
    assert!(e < 0.05, "mean normal-stress error {e}");
}

/// Cohesion switched on once the sample is consolidated (the presets'
/// `cohesion_from`) strengthens it at every normal stress, and raises the
/// Mohr-Coulomb intercept by at least Rumpf's estimate from the JKR
/// pull-off force: σ_t = (1 − ε)/ε · F/d² with F = 3πγR* and ε = 0.4,
/// Δc = σ_t tan φ. A bonded contact under load holds more than its
/// pull-off (the JKR attraction grows as a^{3/2} with the contact radius),
/// so the estimate bounds the gain from below. Poured cohesive (the fill),
/// the same soil sheared within 1 kPa of the dry one at 40 kPa and its
/// intercept fell (`docs/reference/scenarios/shear.md`).
#[test]
fn cohesion_switched_on_after_consolidation_strengthens_the_sample() {
    let cfg = ShearConfig::preset(Fidelity::Test);
    assert_eq!(cfg.cohesion_from, CohesionFrom::Consolidated);
    let gamma = 10.0;
    // The cohesive sample first: the other test runs the dry one meanwhile.
    let wet = run_shear(&stiff(gamma), &cfg, 1).unwrap();
    let dry = dry();
    assert_eq!(wet.get("consolidated_all"), Some(1.0), "consolidated before the shear");
    let (pd, pw) = (&dry.profiles["peak_shear_stress"].y, &wet.profiles["peak_shear_stress"].y);
    assert!(pd.iter().zip(pw).all(|(d, w)| w > d), "stronger at every stress: dry {pd:?}, cohesive {pw:?}");
    let r = cfg.particle_radius;
    let pull_off = 3.0 * std::f64::consts::PI * gamma * 0.5 * r;
    let porosity = 0.4;
    let sigma_t = (1.0 - porosity) / porosity * pull_off / (2.0 * r).powi(2);
    let phi = dry.get("friction_angle").unwrap().to_radians();
    let rumpf = sigma_t * phi.tan();
    let gain = wet.get("cohesion").unwrap() - dry.get("cohesion").unwrap();
    assert!(gain > rumpf, "cohesion gain {gain:.0} Pa, Rumpf's estimate {rumpf:.0} Pa");
}

#[test]
fn contact_area_of_offset_circles() {
    let r = 0.0309;
    assert!((overlap_area(r, 0.0) - std::f64::consts::PI * r * r).abs() < 1e-15);
    assert!(overlap_area(r, 2.0 * r).abs() < 1e-15);
    // Half overlap by the lens formula 2r²acos(d/2r) − (d/2)√(4r² − d²).
    let d = 0.006;
    let lens = 2.0 * r * r * (d / (2.0 * r)).acos() - 0.5 * d * (4.0 * r * r - d * d).sqrt();
    assert!((overlap_area(r, d) - lens).abs() < 1e-15);
}

#[test]
fn bad_shear_setups_name_the_field() {
    let field = |edit: &dyn Fn(&mut ShearConfig)| {
        let mut c = ShearConfig::preset(Fidelity::Quick);
        edit(&mut c);
        match c.validate() {
            Err(ScenarioError::Config { field, .. }) => field,
            other => panic!("{other:?}"),
        }
    };
    ShearConfig::preset(Fidelity::Paper).validate().unwrap();
    assert_eq!(field(&|c| c.normal_stresses = vec![1e5]), "normal_stresses");
    assert_eq!(field(&|c| c.normal_stresses[2] = -5.0), "normal_stresses[2]");
    assert_eq!(field(&|c| c.diameter = 0.005), "diameter");
    assert_eq!(field(&|c| c.particles = 100_000), "particles");
    assert_eq!(field(&|c| c.shear_displacement = 0.04), "shear_displacement");
    assert_eq!(field(&|c| c.facets = 4), "facets");
    let steel = |c: &mut ShearConfig| {
        c.box_material = Some(dem_contact::Material { shear_modulus: -1.0, ..dem_contact::Material::steel() })
    };
    assert_eq!(field(&steel), "box_material");
    assert_eq!(field(&|c| c.servo_integral_time = Some(0.0)), "servo_integral_time");
    assert_eq!(field(&|c| c.servo_integral_time = Some(f64::NAN)), "servo_integral_time");
}

/// The presets' box is the model's walls; a steel one is written and read
/// back; a file without `box_material` reads as the model's walls and
/// writes none.
#[test]
fn box_material_is_written_only_when_set() {
    let mut c = ShearConfig::preset(Fidelity::Test);
    assert_eq!(c.box_material, None);
    assert!(serde_json::to_value(&c).unwrap().get("box_material").is_none());
    c.box_material = Some(dem_contact::Material::steel());
    let mut v = serde_json::to_value(&c).unwrap();
    let back: ShearConfig = serde_json::from_value(v.clone()).unwrap();
    assert_eq!(back, c);
    v.as_object_mut().unwrap().remove("box_material");
    let old: ShearConfig = serde_json::from_value(v).unwrap();
    assert_eq!(old.box_material, None);
    assert!(serde_json::to_value(&old).unwrap().get("box_material").is_none());
}

/// The presets' servo is proportional (no integral time, none written); a
/// PI servo's integral time is written and read back.
#[test]
fn servo_integral_time_is_written_only_when_set() {
    let mut c = ShearConfig::preset(Fidelity::Test);
    assert_eq!(c.servo_integral_time, None);
    assert!(serde_json::to_value(&c).unwrap().get("servo_integral_time").is_none());
    c.servo_integral_time = Some(0.01);
    let v = serde_json::to_value(&c).unwrap();
    assert_eq!(v["servo_integral_time"], 0.01);
    assert_eq!(serde_json::from_value::<ShearConfig>(v).unwrap(), c);
}

/// A file without `cohesion_from` reads as the fill (as it was made) and
/// the fill is then not written; the presets switch cohesion on once the
/// sample is consolidated.
#[test]
fn cohesion_from_reads_as_the_fill_when_omitted_and_is_written_only_when_set() {
    let c = ShearConfig::preset(Fidelity::Test);
    assert_eq!(c.cohesion_from, CohesionFrom::Consolidated);
    let v = serde_json::to_value(&c).unwrap();
    assert_eq!(v["cohesion_from"], "consolidated");
    let back: ShearConfig = serde_json::from_value(v.clone()).unwrap();
    assert_eq!(back, c);
    let mut v = v;
    v.as_object_mut().unwrap().remove("cohesion_from");
    let old: ShearConfig = serde_json::from_value(v.clone()).unwrap();
    assert_eq!(old.cohesion_from, CohesionFrom::Fill);
    assert!(serde_json::to_value(&old).unwrap().get("cohesion_from").is_none());
    v["cohesion_from"] = "later".into();
    let e = serde_json::from_value::<ShearConfig>(v).unwrap_err().to_string();
    assert!(e.contains("later") && e.contains("consolidated"), "{e}");
}

/// The steel-box set-up and the soils shipped in `data/shear/` parse and
/// validate: the `test` preset with a steel box and the PI servo, and the
/// stiff soil of these tests (dry and γ = 10 J/m²).
#[test]
fn shipped_shear_files_are_valid() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/shear");
    // The files name their schema ("$schema", for editors); the types refuse
    // unknown fields, so it is taken off as the project's loader does.
    let read = |name: &str| {
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join(name)).unwrap()).unwrap();
        v.as_object_mut().unwrap().remove("$schema");
        v.to_string()
    };
    let c: ShearConfig = serde_json::from_str(&read("steel_box_pi_test.json")).unwrap();
    c.validate().unwrap();
    assert_eq!(c.box_material, Some(dem_contact::Material::steel()));
    assert_eq!(c.servo_integral_time, Some(0.01));
    let rest = ShearConfig { box_material: None, servo_integral_time: None, ..c };
    assert_eq!(rest, ShearConfig::preset(Fidelity::Test), "otherwise the test preset");
    for (name, gamma) in [("stiff_soil_dry.json", 0.0), ("stiff_soil_cohesive.json", 10.0)] {
        let m: SoilModel = serde_json::from_str(&read(name)).unwrap();
        m.table().unwrap();
        assert_eq!(m, stiff(gamma), "{name}");
    }
}
