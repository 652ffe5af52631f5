//! The wall friction test: a frictionless plate carries no shear; the
//! Coulomb limit of every plate contact bounds the plate's shear by μ_w
//! times its normal load; below about 0.15 the sample slides on the plate
//! and the test reads the contact's own coefficient, above it spheres
//! partly roll and the test reads less; bad set-ups are refused by name.

use scenarios::*;

/// The soft soil of the discovery checks (G = 5 MPa, μ = 0.5, μ_r = 0.1, no
/// cohesion) with particle-wall friction `wall`.
fn soft(wall: f64) -> SoilModel {
    let mut m = SoilModel::default();
    m.soil.shear_modulus = 5e6;
    m.soil_soil.static_friction = 0.5;
    m.soil_soil.rolling_friction = 0.1;
    m.soil_soil.surface_energy = 0.0;
    m.soil_wall.static_friction = wall;
    m.soil_wall.rolling_friction = 0.1;
    m
}

/// The `test` ring at 2, 4, 8 kPa, the stresses of the discovery plans for
/// this soil (overlaps about 2.5 % of the radius).
fn ring() -> WallFrictionConfig {
    WallFrictionConfig { normal_stresses: vec![2e3, 4e3, 8e3], ..WallFrictionConfig::preset(Fidelity::Test) }
}

/// Steady shear over normal stress on the plate, at each stress.
fn ratios(obs: &Observables) -> Vec<f64> {
    let (t, s) = (&obs.profiles["wall_shear_stress"].y, &obs.profiles["plate_normal_stress"].y);
    t.iter().zip(s).map(|(t, s)| t / s).collect()
}

fn run(wall: f64) -> Observables {
    let obs = run_wall_friction(&soft(wall), &ring(), 1).unwrap();
    assert_eq!(obs.get("consolidated_all"), Some(1.0), "every stress reached");
    assert!(obs.get("max_mean_overlap_ratio").unwrap() < 0.05, "stiff enough for Hertz");
    // The plate carries the lid's stress and the sample's weight, less what
    // the ring holds by friction.
    let r = obs.get("plate_stress_ratio").unwrap();
    assert!((0.9..1.2).contains(&r), "plate stress ratio {r}");
    obs
}

#[test]
fn a_frictionless_plate_carries_no_shear() {
    let obs = run(0.0);
    let tau = &obs.profiles["wall_shear_stress"].y;
    let sigma = &obs.profiles["plate_normal_stress"].y;
    // A plane's normal force lies along its normal; with μ_w = 0 nothing
    // else acts on it (rolling resistance is a torque on the particle).
    assert!(tau.iter().zip(sigma).all(|(t, s)| *t <= 1e-12 * s), "shear {tau:?} on normal {sigma:?}");
    assert_eq!(obs.get("wall_friction_angle"), Some(0.0));
}

/// Every plate contact's tangential force is at most μ_w times its elastic
/// normal load, so the plate's x load is at most μ_w times its z load (up
/// to the normal damping, small in a quasi-static slide). A slick plate,
/// μ_w = 0.1 against the soil's 0.5, lets the whole bottom layer slide:
/// the ratio then approaches μ_w itself (measured 0.94-0.96 μ_w over seeds
/// 1-2 with the 95 mm ring, `docs/reference/scenarios/wall-friction.md`). At μ_w = 0.4 the
/// spheres partly roll on the plate, and the test reads well below μ_w
/// (0.21-0.29 over seeds 1-4 with that ring): the test measures the bulk's
/// mobilised wall friction, which for spheres is not the contact's.
#[test]
fn coulomb_bounds_the_plate_shear_and_a_slick_plate_is_read_in_full() {
    let slick = ratios(&run(0.1));
    let rough = ratios(&run(0.4));
    eprintln!("ratio τ/σ_w at μ_w 0.1: {slick:?}; at μ_w 0.4: {rough:?}");
    for r in &slick {
        assert!(*r <= 0.1 * 1.01, "Coulomb: {r} above μ_w = 0.1");
        assert!(*r >= 0.085, "a slick plate slides under the whole sample: {r} against μ_w = 0.1");
    }
    for (r, s) in rough.iter().zip(&slick) {
        assert!(*r <= 0.4 * 1.01, "Coulomb: {r} above μ_w = 0.4");
        assert!(r > s, "more wall friction, more shear: {r} against {s}");
        assert!(*r < 0.9 * 0.4, "spheres partly roll on a rough plate: {r} against μ_w = 0.4");
    }
}

#[test]
fn bad_setups_are_refused_by_name() {
    for f in [Fidelity::Paper, Fidelity::Quick, Fidelity::Test] {
        WallFrictionConfig::preset(f).validate().unwrap();
    }
    let ok = WallFrictionConfig::preset(Fidelity::Test);
    let field = |c: WallFrictionConfig| match c.validate() {
        Err(ScenarioError::Config { field, .. }) => field,
        other => panic!("expected a config error, got {other:?}"),
    };
    assert_eq!(field(WallFrictionConfig { ring_gap: ok.particle_radius, ..ok.clone() }), "ring_gap");
    assert_eq!(field(WallFrictionConfig { ring_gap: -1e-4, ..ok.clone() }), "ring_gap");
    assert_eq!(field(WallFrictionConfig { normal_stresses: vec![1e4], ..ok.clone() }), "normal_stresses");
    assert_eq!(
        field(WallFrictionConfig { normal_stresses: vec![1e4, -1.0], ..ok.clone() }),
        "normal_stresses[1]"
    );
    assert_eq!(field(WallFrictionConfig { plate_speed: 0.0, ..ok.clone() }), "plate_speed");
    assert_eq!(field(WallFrictionConfig { diameter: 0.004, ..ok.clone() }), "diameter");
    assert_eq!(field(WallFrictionConfig { particles: 100_000, ..ok.clone() }), "particles");
    let mut bad_plate = dem_contact::Material::steel();
    bad_plate.density = -1.0;
    assert_eq!(field(WallFrictionConfig { plate_material: Some(bad_plate), ..ok.clone() }), "plate_material");
    // Written and read back; an omitted plate reads as the model's walls.
    let json = serde_json::to_value(&ok).unwrap();
    assert!(json.get("plate_material").is_none());
    let back: WallFrictionConfig = serde_json::from_value(json).unwrap();
    assert_eq!(back, ok);
}
