//! The confined compression test: the strain grows with every loading
//! stage; plastic contacts give back about (1 − λ_p) of the rebound, the
//! closed form of one contact, while friction barely changes it; bad
//! set-ups are refused by name.

use scenarios::*;

/// The soft soil of the discovery checks (`data/discovery/`): Hertz-Mindlin
/// with rolling resistance, G = `g`, no cohesion, the default walls (PMMA,
/// G = 2 MPa).
fn soft(g: f64, friction: f64, plastic: f64) -> SoilModel {
    let mut m = SoilModel::default();
    m.soil.shear_modulus = g;
    m.soil_soil.static_friction = friction;
    m.soil_soil.rolling_friction = 0.1;
    m.soil_soil.surface_energy = 0.0;
    m.laws.plastic.ratio = plastic;
    m
}

/// The `test` ring loaded to 2, 4, 8 kPa (seated at 0.5 kPa), where the
/// soft soil's contacts overlap about 2.5 % of the radius.
fn ring() -> CompressionConfig {
    CompressionConfig::preset(Fidelity::Test).with_stresses(vec![2e3, 4e3, 8e3])
}

fn rebound(m: &SoilModel, cfg: &CompressionConfig, seed: u64) -> f64 {
    let obs = run_compression(m, cfg, seed).unwrap();
    assert_eq!(obs.get("consolidated_all"), Some(1.0), "every hold reached its stress");
    let e = &obs.profiles["loading_strain"].y;
    assert!(e[0] > 0.0 && e.windows(2).all(|w| w[1] > w[0]), "strain grows with the stress: {e:?}");
    let r = obs.get("rebound_strain").unwrap();
    let max = obs.get("max_loading_strain").unwrap();
    assert!(r > 0.0 && r < max, "rebound {r} within the compression {max}");
    assert!((obs.get("rebound_ratio").unwrap() - r / max).abs() < 1e-12);
    r
}

/// A plastic contact unloads to a residual indentation λ_p·δ_max, so it
/// gives back (1 − λ_p) of its indentation: 0.6 at λ_p = 0.4. Friction
/// (0.3 against 0.5) moves the rebound far less. Seeds 1 and 2 pooled
/// (measured in the presets' steel cell: 0.614 and 0.962;
/// `docs/reference/scenarios/compression.md`).
#[test]
fn plasticity_cuts_the_rebound_and_friction_does_not() {
    let cfg = ring();
    let sum = |m: SoilModel| (1..=2).map(|s| rebound(&m, &cfg, s)).sum::<f64>();
    let elastic = sum(soft(5e6, 0.5, 0.0));
    let plastic = sum(soft(5e6, 0.5, 0.4)) / elastic;
    let slippery = sum(soft(5e6, 0.3, 0.0)) / elastic;
    eprintln!("elastic rebound sum {elastic:.5}; plastic {plastic:.4}, friction 0.3 {slippery:.4} of it");
    assert!((plastic - 0.6).abs() < 0.1, "plastic rebound {plastic:.3} of the elastic one, closed form 0.6");
    assert!((slippery - 1.0).abs() < 0.1, "friction 0.3 gives {slippery:.3} of the rebound at 0.5");
}

#[test]
fn bad_setups_are_refused_by_name() {
    let ok = CompressionConfig::preset(Fidelity::Test);
    ok.validate().unwrap();
    let field = |c: CompressionConfig| match c.validate() {
        Err(ScenarioError::Config { field, .. }) => field,
        other => panic!("expected a config error, got {other:?}"),
    };
    assert_eq!(field(CompressionConfig { seating_stress: 0.0, ..ok.clone() }), "seating_stress");
    assert_eq!(field(CompressionConfig { stresses: vec![], ..ok.clone() }), "stresses");
    assert_eq!(field(CompressionConfig { stresses: vec![5e3], ..ok.clone() }), "stresses[0]");
    assert_eq!(field(CompressionConfig { stresses: vec![50e3, 40e3], ..ok.clone() }), "stresses[1]");
    assert_eq!(field(CompressionConfig { particles: 100_000, ..ok.clone() }), "particles");
    assert_eq!(field(CompressionConfig { diameter: 0.005, ..ok.clone() }), "diameter");
    assert_eq!(field(CompressionConfig { hold_max_time: 0.0, ..ok.clone() }), "hold_max_time");
    assert_eq!(field(CompressionConfig { control_every: 0, ..ok.clone() }), "control_every");
    let soft_steel = dem_contact::Material { shear_modulus: -1.0, ..dem_contact::Material::steel() };
    assert_eq!(field(CompressionConfig { cell_material: Some(soft_steel), ..ok.clone() }), "cell_material");
    // Seated at a quarter of the lowest stage.
    assert_eq!(ok.with_stresses(vec![8e3, 16e3]).seating_stress, 2e3);
}
