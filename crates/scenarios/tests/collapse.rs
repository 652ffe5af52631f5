//! The collapse scenario: measurement on synthetic heaps, physics trends,
//! bad configs.

use dem_engine::observe::SettleDetector;
use scenarios::*;

/// Particles filling the region under a heap with a known slope.
fn synthetic_heap(angle_deg: f64) -> (Vec<[f64; 3]>, Vec<f64>) {
    let r = 2.5e-3;
    let d = 2.0 * r;
    let (crest_x, crest_h) = (0.05, 0.06);
    let tan = angle_deg.to_radians().tan();
    let mut c = Vec::new();
    let mut x = r;
    while x < 0.2 {
        let top = if x < crest_x { crest_h } else { crest_h - tan * (x - crest_x) };
        let mut y = r;
        while y < 0.03 {
            let mut z = r;
            while z + r <= top {
                c.push([x, y, z]);
                z += d;
            }
            // One particle whose top sits exactly on the surface line.
            if top - r > 0.0 {
                c.push([x, y, top - r]);
            }
            y += d;
        }
        x += r / 2.0;
    }
    let radii = vec![r; c.len()];
    (c, radii)
}

#[test]
fn synthetic_heap_slope_is_recovered_within_half_a_degree() {
    for angle in [25.0, 40.0, 53.0, 65.0] {
        let (c, r) = synthetic_heap(angle);
        let p = surface_profile(&c, &r, (0.0, 0.2), 2.5e-3, (0.0, 0.03), 3);
        let got = slope_angle(&p, 0.2, 0.8, f64::INFINITY).unwrap();
        assert!((got - angle).abs() < 0.5, "heap at {angle}°: measured {got}°");
    }
}

#[test]
fn a_toppled_chunk_beyond_the_box_is_not_taken_for_the_heap() {
    // A 40° heap against the back wall, and a taller detached chunk (a flat
    // slab of cohesive soil that broke off) lying on the floor further out.
    let (mut c, _) = synthetic_heap(40.0);
    let r = 2.5e-3;
    let peak = c.iter().map(|p| p[2] + r).fold(0.0, f64::max);
    let mut x = 0.17;
    while x < 0.2 {
        for k in 0..6 {
            c.push([x, 0.005 + 0.005 * k as f64, 1.2 * peak - r]);
        }
        x += r;
    }
    let radii = vec![r; c.len()];
    let p = surface_profile(&c, &radii, (0.0, 0.2), 2.5e-3, (0.0, 0.03), 3);
    // Searching the whole profile finds the chunk's flat top: no slope.
    assert!(slope_angle(&p, 0.2, 0.8, f64::INFINITY).is_none_or(|a| (a - 40.0).abs() > 5.0));
    // Searching the box (the heap's peak is at the back wall) finds 40°.
    let got = slope_angle(&p, 0.2, 0.8, 0.13).unwrap();
    assert!((got - 40.0).abs() < 0.5, "{got}");
}

fn test_run(model: &SoilModel) -> Observables {
    run_collapse(model, &CollapseConfig::preset(Fidelity::Test), 1).unwrap()
}

#[test]
fn angle_grows_with_friction_and_the_block_stands_at_high_cohesion() {
    let mut loose = SoilModel::default();
    loose.soil_soil.surface_energy = 0.0;
    loose.soil_soil.static_friction = 0.1;
    loose.soil_soil.rolling_friction = 0.02;
    let mut rough = loose.clone();
    rough.soil_soil.static_friction = 0.6;
    rough.soil_soil.rolling_friction = 0.3;
    let a_loose = test_run(&loose);
    let a_rough = test_run(&rough);
    let (al, ar) = (a_loose.get("angle_of_repose").unwrap(), a_rough.get("angle_of_repose").unwrap());
    assert!(a_loose.get("stands") == Some(0.0), "a cohesionless, slippery block flows");
    eprintln!("test preset: loose {al:.2}°, rough {ar:.2}°");
    assert!(al.is_finite() && ar.is_finite() && ar > al + 5.0, "loose {al}°, rough {ar}°");
    let mut sticky = SoilModel::default();
    sticky.soil_soil.surface_energy = 4.0; // the paper's highest level
    let s = test_run(&sticky);
    assert_eq!(s.get("angle_of_repose"), Some(90.0), "{:?}", s.scalars);
    assert_eq!(s.get("particles_lost"), Some(0.0));
    // The angle history starts at the release, runs forward, and ends with
    // the reported angle (90° while a block stands).
    for (o, name) in [(&a_loose, "loose"), (&a_rough, "rough"), (&s, "sticky")] {
        let h = &o.profiles["angle_history"];
        assert_eq!((h.x_unit.as_str(), h.y_unit.as_str()), ("s", "deg"));
        assert!(h.x.len() >= 3 && h.x[0] == 0.0, "{name}: {:?}", h.x);
        assert!(h.x.windows(2).all(|w| w[1] >= w[0]), "{name}: {:?}", h.x);
        let end = o.get("time_to_rest").unwrap();
        assert!((h.x[h.x.len() - 1] - end).abs() < 1e-12, "{name}: ends at {end}");
        assert_eq!(h.y[h.y.len() - 1].to_bits(), o.get("angle_of_repose").unwrap().to_bits(), "{name}");
    }
    assert_eq!(s.profiles["angle_history"].y.last(), Some(&90.0));
    // Every definition is reported: the default one is `angle_of_repose`,
    // a heap's readings each come with their line, a standing block is 90°
    // by each and has no lines.
    for o in [&a_loose, &a_rough] {
        assert_eq!(o.get("angle_line_fit").unwrap().to_bits(), o.get("angle_of_repose").unwrap().to_bits());
        for d in AngleDefinition::ALL {
            let a = o.get(d.observable()).unwrap();
            assert!(a > 0.0 && a < 90.0, "{}: {a}", d.name());
            let line = &o.profiles[&format!("{}_line", d.observable())];
            let slope = (line.y[0] - line.y[1]) / (line.x[1] - line.x[0]);
            assert!((slope.atan().to_degrees() - a).abs() < 1e-9, "{}: the line is the reading", d.name());
        }
    }
    for d in AngleDefinition::ALL {
        assert_eq!(s.get(d.observable()), Some(90.0));
        assert!(!s.profiles.contains_key(&format!("{}_line", d.observable())));
    }
}

#[test]
fn collapse_is_deterministic_for_a_seed() {
    let m = SoilModel::default();
    let a = test_run(&m);
    let b = test_run(&m);
    // Debug text compares NaN stations (empty bins) as equal, bit for bit
    // elsewhere.
    assert_eq!(format!("{a:?}"), format!("{b:?}"));
}

/// The test slice as the half of one twice as wide (the far side the
/// engine's plane of symmetry) runs to a heap.
#[test]
fn a_slice_with_a_plane_of_symmetry_runs_to_a_heap() {
    let mut m = SoilModel::default();
    m.soil_soil.surface_energy = 0.0;
    let c = CollapseConfig {
        periodic_width: false,
        symmetry_plane: true,
        box_width: 0.0125,
        particles: 188,
        ..CollapseConfig::preset(Fidelity::Test)
    };
    let o = run_collapse(&m, &c, 1).unwrap();
    // Every grain is in the box or counted as lost: the test floor ends
    // 60 mm past the wall, and a cohesionless grain can roll off it (the
    // periodic test slice loses 2 of 375 at this seed).
    let (kept, lost) = (o.get("particles").unwrap(), o.get("particles_lost").unwrap());
    assert_eq!(kept + lost, 188.0);
    assert!(lost <= 2.0 && o.get("stands") == Some(0.0), "{lost} lost");
    let a = o.get("angle_of_repose").unwrap();
    assert!((10.0..40.0).contains(&a), "{a}");
}

#[test]
fn bad_configs_name_the_field() {
    let m = SoilModel::default();
    let mut c = CollapseConfig::preset(Fidelity::Test);
    c.box_width = 0.001;
    let e = run_collapse(&m, &c, 1).unwrap_err().to_string();
    assert!(e.starts_with("box_width"), "{e}");
    let mut c = CollapseConfig::preset(Fidelity::Test);
    c.particles = 1_000_000;
    let e = run_collapse(&m, &c, 1).unwrap_err().to_string();
    assert!(e.starts_with("particles"), "{e}");
    let mut c = CollapseConfig::preset(Fidelity::Test);
    c.release = Release::Lift { speed: -1.0 };
    assert!(run_collapse(&m, &c, 1).unwrap_err().to_string().starts_with("release.speed"));
    let mut c = CollapseConfig::preset(Fidelity::Test);
    c.mirror_far_side = true;
    assert!(run_collapse(&m, &c, 1).unwrap_err().to_string().starts_with("mirror_far_side"));
    // A slice standing for a wider box needs its own two real side walls,
    // and can only stand for a box at least as wide.
    let walled = CollapseConfig {
        periodic_width: false,
        represented_width: Some(0.1),
        ..CollapseConfig::preset(Fidelity::Test)
    };
    assert!(walled.validate().is_ok());
    for c in [
        CollapseConfig { periodic_width: true, ..walled.clone() },
        CollapseConfig { mirror_far_side: true, ..walled.clone() },
        CollapseConfig { represented_width: Some(0.02), ..walled.clone() },
        CollapseConfig { represented_width: Some(f64::INFINITY), ..walled.clone() },
    ] {
        let e = run_collapse(&m, &c, 1).unwrap_err().to_string();
        assert!(e.starts_with("represented_width"), "{e}");
    }
    for bad in [0.0, 0.5, f64::NAN] {
        let mut c = CollapseConfig::preset(Fidelity::Test);
        c.rayleigh_fraction = bad;
        let e = run_collapse(&m, &c, 1).unwrap_err().to_string();
        assert!(e.starts_with("rayleigh_fraction"), "{bad}: {e}");
    }
    // A file written before the field existed reads as the paper's 20 %.
    let mut v = serde_json::to_value(CollapseConfig::preset(Fidelity::Test)).unwrap();
    v.as_object_mut().unwrap().remove("rayleigh_fraction");
    let c: CollapseConfig = serde_json::from_value(v).unwrap();
    assert_eq!(c.rayleigh_fraction, 0.2);
}

/// The symmetry plane carries no shear: soil against it has no friction,
/// rolling resistance or cohesion, and its restitution is the soil-wall one.
#[test]
fn the_mirror_material_is_smooth_and_the_walls_are_not() {
    let m = SoilModel {
        soil_wall: dem_contact::PairCoefficients { surface_energy: 0.4, ..SoilModel::default().soil_wall },
        ..SoilModel::default()
    };
    let t = m.table().unwrap();
    let smooth = t.pair(SOIL, MIRROR);
    assert_eq!((smooth.static_friction, smooth.rolling_friction, smooth.surface_energy), (0.0, 0.0, 0.0));
    assert_eq!(smooth.restitution, m.soil_wall.restitution);
    assert_eq!(t.pair(SOIL, WALL).static_friction, m.soil_wall.static_friction);
    assert_eq!(t.pair(SOIL, WALL).surface_energy, 0.4);
}

/// A slice's side walls carry the soil-wall friction and rolling friction
/// times the scale, everything else as the real walls; the soil's own pairs
/// and the real walls are untouched.
#[test]
fn scaled_side_walls_scale_only_the_wall_friction() {
    let m = SoilModel {
        soil_wall: dem_contact::PairCoefficients { surface_energy: 0.4, ..SoilModel::default().soil_wall },
        ..SoilModel::default()
    };
    let t = m.table_with_side_walls(0.25).unwrap();
    let side = t.pair(SOIL, SCALED_SIDE);
    assert_eq!(side.static_friction, 0.25 * m.soil_wall.static_friction);
    assert_eq!(side.rolling_friction, 0.25 * m.soil_wall.rolling_friction);
    assert_eq!((side.restitution, side.surface_energy), (m.soil_wall.restitution, 0.4));
    let plain = m.table().unwrap();
    for (a, b) in [(SOIL, SOIL), (SOIL, WALL), (SOIL, MIRROR)] {
        assert_eq!(t.pair(a, b), plain.pair(a, b));
    }
    for bad in [0.0, 1.5, f64::NAN] {
        assert!(m.table_with_side_walls(bad).is_err(), "{bad}");
    }
}

/// The Bond number is the JKR pull-off 3πγR* over a grain's weight,
/// computed here from the closed form by hand.
#[test]
fn the_bond_number_is_the_pull_off_in_grain_weights() {
    let r = 2.5e-3;
    let mut m = SoilModel::default();
    m.soil_soil.surface_energy = 0.5;
    let weight = 1661.0 * 4.0 / 3.0 * std::f64::consts::PI * r * r * r * 9.81;
    let pull = 3.0 * std::f64::consts::PI * 0.5 * (r / 2.0);
    assert!((m.bond_number(r) - pull / weight).abs() < 1e-12);
    // The sets of docs/explanations/collapse-fidelity.md: h (γ 0.35) 3.9, e (γ 0.5) 5.5.
    assert!((m.bond_number(r) - 5.52).abs() < 0.01, "{}", m.bond_number(r));
    m.soil_soil.surface_energy = 0.0;
    assert_eq!(m.bond_number(r), 0.0);
}

/// `quick` is one geometry for every soil (no switch at a cohesion
/// threshold, a step designs and finite differences would straddle): the
/// 50 mm walled slice standing for the paper's 100 mm box, 4 000
/// particles, flow up to 3.0 s, settled and at rest from 1e-9 J a particle.
#[test]
fn quick_is_one_geometry_for_every_soil() {
    let quick = CollapseConfig::preset(Fidelity::Quick);
    assert_eq!((quick.box_width, quick.particles, quick.flow_time), (0.05, 4000, (0.2, 3.0)));
    assert_eq!((quick.represented_width, quick.periodic_width), (Some(0.10), false));
    assert_eq!(quick.settle.kinetic_energy_per_particle, 1e-9);
    assert!(quick.validate().is_ok());
    // The config carries no rule that depends on the soil: a file that
    // still names the former wider slice is refused by its field.
    let mut v = serde_json::to_value(&quick).unwrap();
    v["cohesive_slice"] = serde_json::json!({"above_bond": 4.5, "box_width": 0.05, "flow_time": [0.2, 3.0]});
    let e = serde_json::from_value::<CollapseConfig>(v).unwrap_err().to_string();
    assert!(e.contains("cohesive_slice"), "{e}");
}

#[test]
fn bad_collapse_configs_are_refused_by_name() {
    let m = SoilModel::default();
    let quick = CollapseConfig::preset(Fidelity::Quick);
    let cases = [
        (
            CollapseConfig {
                settle: SettleDetector { kinetic_energy_per_particle: f64::INFINITY, ..Default::default() },
                ..quick.clone()
            },
            "settle.kinetic_energy_per_particle",
        ),
        (CollapseConfig { symmetry_plane: true, mirror_far_side: true, ..quick.clone() }, "symmetry_plane"),
        (
            CollapseConfig { symmetry_plane: true, represented_width: Some(0.04), ..quick.clone() },
            "represented_width",
        ),
    ];
    for (c, field) in cases {
        let e = run_collapse(&m, &c, 1).unwrap_err().to_string();
        assert!(e.starts_with(field), "{field}: {e}");
    }
}

#[test]
fn a_block_that_slid_ends_in_a_face_and_a_heap_does_not() {
    let (c, r) = synthetic_heap(40.0);
    let p = surface_profile(&c, &r, (0.0, 0.2), 2.5e-3, (0.0, 0.03), 3);
    assert!(!ends_in_a_face(&p, 0.2, 0.13));
    // A 60 mm block slid 20 mm forward: flat top, vertical front at 0.15 m.
    let mut block = Vec::new();
    let rad = 2.5e-3;
    let mut x = 0.02 + rad;
    while x < 0.15 {
        for k in 0..6 {
            block.push([x, 0.005 * k as f64 + rad, 0.06 - rad]);
        }
        x += 2.0 * rad;
    }
    let radii = vec![rad; block.len()];
    let p = surface_profile(&block, &radii, (0.0, 0.2), 2.5e-3, (0.0, 0.03), 3);
    assert!(ends_in_a_face(&p, 0.2, 0.13));
    assert!(top_intact_to(&p, 0.8, 0.13), "a slid block keeps its top up to the wall");
}

/// A cohesive mass that slumped (its top fell from 80 to 55 mm before the
/// wall at 0.13 m) and slid out ending in a 30 mm face is a heap, not a
/// standing block: its profile ends in a face but its top is not intact.
/// The profile is the shape the quick collapse produced at γ = 0.88 J/m²
/// (the calibration's ascent, results version r6 counted it as standing).
#[test]
fn a_slumped_mass_that_ends_in_a_face_is_a_heap() {
    let mm = [
        83, 83, 81, 83, 84, 84, 83, 81, 79, 81, 81, 79, 78, 76, 77, 76, 75, 70, 58, 56, 60, 63, 61, 58, 53,
        49, 46, 46, 47, 38, 38, 39, 38, 36, 33, 33, 29,
    ];
    let mut x: Vec<f64> = (0..56).map(|i| (i as f64 + 0.5) * 5e-3).collect();
    let mut h: Vec<f64> = vec![f64::NAN; 56];
    for (i, v) in mm.iter().enumerate() {
        h[i] = *v as f64 * 1e-3;
    }
    let p = SurfaceProfile { x: std::mem::take(&mut x), h };
    assert!(ends_in_a_face(&p, 0.2, 0.13));
    assert!(!top_intact_to(&p, 0.8, 0.13));
    let a = slope_angle(&p, 0.2, 0.8, 0.13).expect("the slumped part holds a slope");
    // An independent least-squares line through the band's stations
    // (heights 30.1-67.2 mm after the 84 mm peak at station 4).
    let pts: Vec<(f64, f64)> = (5..37)
        .filter(|&i| mm[i] as f64 <= 0.8 * 84.0)
        .map(|i| ((i as f64 + 0.5) * 5.0, mm[i] as f64))
        .collect();
    let n = pts.len() as f64;
    let (mx, my) = (pts.iter().map(|p| p.0).sum::<f64>() / n, pts.iter().map(|p| p.1).sum::<f64>() / n);
    let b = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>()
        / pts.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
    assert!((a - (-b).atan().to_degrees()).abs() < 1e-9, "{a}");
    assert!(a > 10.0 && a < 30.0, "{a}");
}

#[test]
fn mean_change_counts_filled_and_emptied_stations() {
    let x = vec![0.0, 1.0, 2.0, 3.0];
    let a = SurfaceProfile { x: x.clone(), h: vec![1.0, 2.0, f64::NAN, f64::NAN] };
    let b = SurfaceProfile { x, h: vec![1.5, 2.0, 0.3, f64::NAN] };
    // |0.5| + 0 + 0.3 over the three stations holding soil in either.
    assert!((mean_change(&a, &b) - 0.8 / 3.0).abs() < 1e-15);
    assert_eq!(mean_change(&a, &a), 0.0);
}

/// The collapse set-ups shipped in `data/collapse/` parse and validate.
#[test]
fn shipped_collapse_configs_are_valid() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/collapse");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        // The files name their schema ("$schema", for editors); the type
        // refuses unknown fields, so it is taken off as the loader does.
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        v.as_object_mut().unwrap().remove("$schema");
        let c: CollapseConfig =
            serde_json::from_value(v).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        c.validate().unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        n += 1;
    }
    assert!(n >= 2, "half_box.json and slice_50mm.json at least");
}
