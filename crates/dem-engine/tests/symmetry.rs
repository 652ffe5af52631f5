//! A plane of mirror symmetry: the half of a symmetric system with the
//! plane moves as that half of the full system simulated explicitly.

use dem_engine::dem_contact::{
    EpsdParams, HertzMindlinJkr, Material, PairCoefficients, RollingResistance, Vec3,
};
use dem_engine::insertion::{FillTarget, RandomFill, SizeDistribution};
use dem_engine::observe::state_hash;
use dem_engine::*;

const PLANE: SymmetryPlane = SymmetryPlane { axis: 1, position: 0.0 };

fn coefficients() -> PairCoefficients {
    PairCoefficients { restitution: 0.3, static_friction: 0.5, rolling_friction: 0.2, surface_energy: 0.5 }
}

fn law() -> HertzMindlinJkr {
    HertzMindlinJkr { rolling: RollingResistance::Epsd(EpsdParams::default()), ..Default::default() }
}

/// What stands beyond y = 0.
#[derive(Clone, Copy, PartialEq)]
enum Far {
    /// The plane of symmetry.
    Plane,
    /// The grains' mirror images, simulated (the box y ∈ [−0.03, 0.03]).
    Full,
    /// A wall of the grains' material in the plane.
    Wall,
}

/// The half below y = 0: cohesive grains thrown about in a box whose far
/// side is `far`.
fn system(far: Far, sort_every: u32) -> Simulation {
    let full = far == Far::Full;
    let top = if full { 0.03 } else { 0.0 };
    let config = SimConfig {
        domain: Domain { min: [0.0, -0.03, 0.0], max: [0.05, top, 0.06], periodic: [false; 3] },
        symmetry: (far == Far::Plane).then_some(PLANE),
        min_block: 32,
        sort_every,
        ..SimConfig::default()
    };
    let mut s =
        Simulation::new(config, law(), MaterialTable::single(Material::default(), coefficients())).unwrap();
    let fill = RandomFill {
        region: Region { min: [0.002, -0.03, 0.002], max: [0.048, 0.0, 0.04] },
        sizes: SizeDistribution::Uniform { min: 1.5e-3, max: 2.5e-3 },
        material: 0,
        target: FillTarget::Count(300),
        seed: 5,
        max_attempts: 100_000,
    };
    let mut half = fill.generate().unwrap();
    // A stir towards and along the plane, so that grains press on their
    // images, slide and roll on them.
    for (k, p) in half.iter_mut().enumerate() {
        let a = k as f64 * 0.7;
        p.velocity = Vec3::new(0.3 * a.sin(), 0.4 + 0.2 * a.cos(), -0.2 * (1.3 * a).sin());
        p.omega = Vec3::new(20.0 * a.cos(), -15.0 * a.sin(), 10.0 * (0.9 * a).cos());
    }
    s.add_particles(&half).unwrap();
    if full {
        s.add_particles(&images(&half)).unwrap();
        s.add_wall(Wall::plane("far side", Vec3::new(0.0, 0.03, 0.0), -Vec3::y(), 0)).unwrap();
    }
    if far == Far::Wall {
        s.add_wall(Wall::plane("middle", Vec3::zeros(), -Vec3::y(), 0)).unwrap();
    }
    s.add_wall(Wall::plane("floor", Vec3::zeros(), Vec3::z(), 0)).unwrap();
    s.add_wall(Wall::plane("back", Vec3::zeros(), Vec3::x(), 0)).unwrap();
    s.add_wall(Wall::plane("front", Vec3::new(0.05, 0.0, 0.0), -Vec3::x(), 0)).unwrap();
    s.add_wall(Wall::plane("near side", Vec3::new(0.0, -0.03, 0.0), Vec3::y(), 0)).unwrap();
    s
}

/// The mirror images of `grains` (the other half of the full system).
fn images(grains: &[ParticleSpec]) -> Vec<ParticleSpec> {
    grains
        .iter()
        .map(|p| ParticleSpec {
            position: PLANE.point(&p.position),
            velocity: PLANE.vector(&p.velocity),
            omega: PLANE.pseudo(&p.omega),
            ..*p
        })
        .collect()
}

/// Position, velocity and angular velocity of the particle with `id`.
fn state_of(s: &Simulation, id: u64) -> [Vec3; 3] {
    let p = s.particles();
    let k = p.id.iter().position(|&x| x == id).expect("particle kept");
    [p.position[k], p.velocity[k], p.omega[k]]
}

/// Largest position gap (m) between the half's particles and their
/// counterparts in the full system, and between those counterparts and
/// the mirrors of their images (how symmetric the full system stayed).
fn gaps(half: &Simulation, full: &Simulation) -> (f64, f64) {
    let n = half.particles().len() as u64;
    let mut to_half: f64 = 0.0;
    let mut asym: f64 = 0.0;
    for id in 0..n {
        let [x, ..] = state_of(half, id);
        let [xf, ..] = state_of(full, id);
        let [xi, ..] = state_of(full, id + n);
        to_half = to_half.max((x - xf).norm());
        asym = asym.max((xf - PLANE.point(&xi)).norm());
    }
    (to_half, asym)
}

#[test]
fn a_half_with_the_plane_moves_as_the_full_symmetric_system() {
    let steps = 4000;
    let mut full = system(Far::Full, 0);
    full.run(steps).unwrap();
    // The half re-sorts at every build: its mirror pairs' histories are
    // carried through index changes, with the pair's order swapped.
    let mut half = system(Far::Plane, 1);
    half.run(steps).unwrap();
    assert!(half.rebuild_count() > 10, "{} rebuilds", half.rebuild_count());
    let own = half.mirror_pairs().pairs.iter().filter(|m| m.i == m.j && m.hist.contact_radius > 0.0).count();
    assert!(own > 10, "{own} grains touch their images");
    let (to_half, asym) = gaps(&half, &full);
    // The full system is symmetric only up to the order of floating-point
    // sums (measured: 5.6e-8 m after these steps), and the half follows it
    // about as closely (2.8e-8 m): both far below the 0.1 µm asserted, for
    // grains of 1.5-2.5 mm.
    assert!(asym < 1e-7, "the full system lost its symmetry: {asym:e} m");
    assert!(to_half < 1e-7, "half against full: {to_half:e} m (full's own asymmetry {asym:e} m)");

    // The comparison can fail: a wall in the plane instead moves the
    // grains by far more.
    let mut walled = system(Far::Wall, 0);
    walled.run(steps).unwrap();
    let (to_walled, _) = gaps(&walled, &full);
    assert!(to_walled > 1e-4, "a wall instead of the images: {to_walled:e} m");
}

/// Two grains pressed into each other next to the plane, each touching
/// both images (in a symmetric system a grain reaches another's image
/// only when it overlaps that grain more), with spin; `far` as above.
fn pressed(far: Far) -> Simulation {
    let full = far == Far::Full;
    let config = SimConfig {
        domain: Domain {
            min: [-0.1; 3],
            max: [0.1, if full { 0.1 } else { 0.0 }, 0.1],
            periodic: [false; 3],
        },
        symmetry: (far == Far::Plane).then_some(PLANE),
        gravity: Vec3::zeros(),
        max_initial_overlap: 2.0,
        ..SimConfig::default()
    };
    let mut s =
        Simulation::new(config, law(), MaterialTable::single(Material::default(), coefficients())).unwrap();
    let r = 2e-3;
    let grains = [
        ParticleSpec {
            position: Vec3::new(0.0, -0.9 * r, 0.0),
            velocity: Vec3::new(0.05, 0.02, -0.03),
            omega: Vec3::new(30.0, -10.0, 20.0),
            radius: r,
            material: 0,
        },
        ParticleSpec {
            position: Vec3::new(0.5 * r, -0.85 * r, 0.2 * r),
            velocity: Vec3::new(-0.04, 0.01, 0.02),
            omega: Vec3::new(-10.0, 25.0, 5.0),
            radius: 0.9 * r,
            material: 0,
        },
    ];
    s.add_particles(&grains).unwrap();
    if full {
        s.add_particles(&images(&grains)).unwrap();
    }
    s
}

#[test]
fn a_grain_pressed_on_anothers_image_feels_it_as_in_the_full_system() {
    let mut half = pressed(Far::Plane);
    let mut full = pressed(Far::Full);
    half.step().unwrap();
    full.step().unwrap();
    let cross =
        half.mirror_pairs().pairs.iter().filter(|m| m.i != m.j && m.hist.contact_radius > 0.0).count();
    assert_eq!(cross, 1, "the two grains each touch the other's image");
    for steps in [10, 200] {
        half.run(steps).unwrap();
        full.run(steps).unwrap();
        for id in 0..2 {
            let (a, b) = (state_of(&half, id), state_of(&full, id));
            for (k, what) in ["position", "velocity", "angular velocity"].iter().enumerate() {
                let gap = (a[k] - b[k]).norm();
                let scale = b[k].norm().max(1e-3);
                // Near pairs keep their springs in f32 between steps, image
                // pairs in f64: the runs part at about 1e-8 of a value.
                assert!(gap < 1e-6 * scale, "grain {id}, {what}: {:?} against {:?}", a[k], b[k]);
            }
        }
    }
}

#[test]
fn with_the_plane_threads_and_a_restart_change_no_bit() {
    let run = |steps: u64| {
        let mut s = system(Far::Plane, 0);
        s.run(steps).unwrap();
        s
    };
    let pool = |n: usize| rayon::ThreadPoolBuilder::new().num_threads(n).build().unwrap();
    let one = pool(1).install(|| state_hash(&run(3000)));
    let two = pool(2).install(|| state_hash(&run(3000)));
    assert_eq!(one, two);
    let dir = std::env::temp_dir().join(format!("dem-sym-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("state.json");
    let mut first = run(1500);
    assert!(!first.mirror_pairs().is_empty());
    first.save_checkpoint(&path).unwrap();
    let mut resumed = Simulation::restore(&path, law()).unwrap();
    assert_eq!(resumed.mirror_pairs(), first.mirror_pairs());
    resumed.run(1500).unwrap();
    assert_eq!(state_hash(&resumed), one);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_grain_beyond_the_plane_or_a_bad_plane_is_refused_by_name() {
    let config = |plane: SymmetryPlane, periodic: [bool; 3]| SimConfig {
        domain: Domain { min: [0.0, -0.03, 0.0], max: [0.05, 0.01, 0.06], periodic },
        symmetry: Some(plane),
        ..SimConfig::default()
    };
    let table = || MaterialTable::single(Material::default(), coefficients());
    let mut s = Simulation::new(config(PLANE, [false; 3]), law(), table()).unwrap();
    s.add_particles(&[ParticleSpec::at_rest(Vec3::new(0.02, 0.004, 0.02), 2e-3, 0)]).unwrap();
    let e = s.step().unwrap_err();
    assert!(matches!(e, EngineError::BeyondSymmetryPlane { id: 0, .. }), "{e}");
    assert!(e.to_string().contains("beyond the plane of symmetry"), "{e}");
    for (plane, periodic, field) in [
        (SymmetryPlane { axis: 3, position: 0.0 }, [false; 3], "symmetry.axis"),
        (PLANE, [false, true, false], "symmetry.axis"),
        (SymmetryPlane { axis: 1, position: 0.02 }, [false; 3], "symmetry.position"),
        (SymmetryPlane { axis: 1, position: f64::NAN }, [false; 3], "symmetry.position"),
    ] {
        let e = Simulation::new(config(plane, periodic), law(), table()).err().expect("refused");
        assert!(e.to_string().starts_with(field), "{e}");
    }
}
