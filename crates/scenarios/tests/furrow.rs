//! The soil-bin furrow: a test-fidelity run opens a furrow of about the
//! opener's depth and pulls on the opener; bad geometry is refused by name.

use scenarios::*;

#[test]
fn test_preset_opens_a_furrow_and_loads_the_opener() {
    let cfg = FurrowConfig::preset(Fidelity::Test);
    let mut model = SoilModel::default();
    model.soil_soil.surface_energy = 0.3;
    let o = run_furrow(&model, &cfg, 1).unwrap();
    let depth = o.get("furrow_depth_mean").unwrap();
    let width = o.get("furrow_width_mean").unwrap();
    // The opener's bottom runs 45 mm below the surface: the furrow left
    // behind is a real cut, not deeper than the opener (plus a grain), and
    // at least as wide as the opener's bottom.
    assert!(
        depth > 0.4 * cfg.opener.depth && depth < cfg.opener.depth + 2.0 * cfg.particle_radius,
        "depth {depth}"
    );
    assert!(width > cfg.opener.bottom_width && width < 3.0 * cfg.bin_width, "width {width}");
    assert!(o.get("draught_force_mean").unwrap() > 0.0, "the soil resists the opener");
    assert_eq!(o.get("particles_lost").unwrap(), 0.0);
    let bottom = o.get("opener_bottom").unwrap();
    let level = o.get("surface_level").unwrap();
    assert!((level - bottom - cfg.opener.depth).abs() < 1e-12);
    assert_eq!(o.profiles["furrow_width"].y.len(), cfg.stations.len());
    assert!(o.profiles["draught_force"].x.len() > 10);
}

#[test]
fn opener_mesh_is_the_papers_trapezoid() {
    let cfg = FurrowConfig::preset(Fidelity::Paper);
    let m = opener_mesh(&cfg.opener, 0.2, 0.3, 0.1).unwrap();
    let (lo, hi) = m.vertices.iter().fold(([f64::MAX; 3], [f64::MIN; 3]), |(mut lo, mut hi), v| {
        for k in 0..3 {
            lo[k] = lo[k].min(v[k]);
            hi[k] = hi[k].max(v[k]);
        }
        (lo, hi)
    });
    assert!((hi[1] - lo[1] - 0.100).abs() < 1e-12, "upper base 100 mm");
    assert!((hi[2] - lo[2] - 0.120).abs() < 1e-12, "height 120 mm");
    assert!((hi[0] - 0.2).abs() < 1e-12 && (lo[2] - 0.1).abs() < 1e-12);
    let bottom: Vec<_> =
        m.vertices.iter().filter(|v| (v[2] - 0.1).abs() < 1e-12 && v[0] < 0.2 - 0.04 + 1e-12).collect();
    let w = bottom.iter().map(|v| v[1]).fold(f64::MIN, f64::max)
        - bottom.iter().map(|v| v[1]).fold(f64::MAX, f64::min);
    assert!((w - 0.020).abs() < 1e-12, "lower base 20 mm");
    // A closed surface: every edge is shared by exactly two triangles.
    let mut uses = vec![0; m.edge_count as usize];
    for t in &m.edges {
        for e in t {
            uses[*e as usize] += 1;
        }
    }
    assert!(uses.iter().all(|&u| u == 2));
}

fn field_of(edit: impl Fn(&mut FurrowConfig)) -> String {
    let mut c = FurrowConfig::preset(Fidelity::Quick);
    edit(&mut c);
    match c.validate() {
        Err(ScenarioError::Config { field, .. }) => field,
        other => panic!("expected a config error, got {other:?}"),
    }
}

#[test]
fn bad_geometry_names_the_field() {
    FurrowConfig::preset(Fidelity::Quick).validate().unwrap();
    FurrowConfig::preset(Fidelity::Test).validate().unwrap();
    FurrowConfig::preset(Fidelity::Paper).validate().unwrap();
    assert_eq!(field_of(|c| c.opener.depth = 0.2), "opener.depth");
    assert_eq!(field_of(|c| c.particles = 3000), "opener.depth");
    assert_eq!(field_of(|c| c.particles = 2_000_000), "particles");
    assert_eq!(field_of(|c| c.stations[1] = 0.69), "stations[1]");
    assert_eq!(field_of(|c| c.stations[0] = 0.1), "stations[0]");
    assert_eq!(field_of(|c| c.opener.top_width = 0.5), "opener.top_width");
    assert_eq!(field_of(|c| c.bin_width = 0.005), "bin_width");
    assert_eq!(field_of(|c| c.particle_radius = -1.0), "particle_radius");
    assert_eq!(field_of(|c| c.opener.bottom_width = 0.2), "opener.bottom_width");
    assert_eq!(field_of(|c| c.soil_start = 0.05), "soil_start");
}

#[test]
fn the_papers_particle_count_cannot_fill_its_bin_to_the_furrow_depth() {
    // 4.5e5 particles of r = 2.5 mm at a packing of 0.6 over 2000 x 600 mm
    // are about 41 mm of soil: less than the 90 mm furrow.
    let mut c = FurrowConfig::preset(Fidelity::Paper);
    c.soil_start = 0.15;
    c.particles = 450_000;
    let v = 4.0 / 3.0 * std::f64::consts::PI * c.particle_radius.powi(3);
    let depth = 450_000.0 * v / (0.6 * 2.0 * 0.6);
    assert!((depth - 0.0409).abs() < 0.001, "{depth}");
    match c.validate() {
        Err(ScenarioError::Config { field, .. }) => assert_eq!(field, "opener.depth"),
        other => panic!("{other:?}"),
    }
}
