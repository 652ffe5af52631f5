//! Clumps (rigid grains of overlapping spheres) against closed forms:
//! the mass properties of a union of spheres, torque-free precession of a
//! symmetric top, conservation of momentum and angular momentum in a
//! collision, a dimer at rest on a plane (Hertz overlap under its weight);
//! then the engine's invariants with clumps: a clump leaves whole, the
//! thread count and a restart do not change a bit.

use std::f64::consts::PI;

use dem_engine::dem_contact::{HertzMindlinJkr, Material, PairCoefficients, Vec3};
use dem_engine::insertion::{FillTarget, RandomFill, SizeDistribution};
use dem_engine::nalgebra::UnitQuaternion;
use dem_engine::observe::state_hash;
use dem_engine::*;

const R: f64 = 1e-3;

fn coefficients(friction: f64, rolling: f64) -> PairCoefficients {
    PairCoefficients {
        restitution: 0.3,
        static_friction: friction,
        rolling_friction: rolling,
        surface_energy: 0.0,
    }
}

fn sim_in(domain: Domain, gravity: Vec3, c: PairCoefficients) -> Simulation {
    let config = SimConfig { domain, gravity, ..SimConfig::default() };
    Simulation::new(config, HertzMindlinJkr::default(), MaterialTable::single(Material::default(), c))
        .unwrap()
}

fn open_box(half: f64) -> Domain {
    Domain { min: [-half; 3], max: [half; 3], periodic: [false; 3] }
}

fn spec(
    shape: usize,
    position: Vec3,
    orientation: UnitQuaternion<f64>,
    velocity: Vec3,
    omega: Vec3,
) -> ClumpSpec {
    ClumpSpec { shape, position, orientation, velocity, omega, material: 0 }
}

/// Composite Simpson over [a, b] with `n` (even) intervals.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let inner: f64 = (1..n).map(|k| f(a + k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 }).sum();
    (f(a) + f(b) + inner) * h / 3.0
}

#[test]
fn a_single_sphere_clump_has_the_sphere_s_mass_properties_exactly() {
    let shape = ClumpShape { spheres: vec![ClumpSphere { centre: Vec3::new(1e-3, 2e-3, 0.0), radius: R }] };
    let p = shape.mass_properties("shape").unwrap();
    let v = 4.0 / 3.0 * PI * R.powi(3);
    assert!((p.volume - v).abs() < 1e-15 * v);
    for k in 0..3 {
        assert!((p.moments[k] - 0.4 * v * R * R).abs() < 1e-12 * v * R * R);
    }
    assert!(p.offsets[0].norm() < 1e-18);
}

#[test]
fn an_overlapping_dimer_has_the_union_s_volume_and_moments() {
    // Two spheres of radius r with centres d apart: the union's volume is
    // two spheres less the lens, and its moments follow from the discs
    // of radius ρ(x), ρ² = r² − (|x| − d/2)², by a 1-D integral.
    let d = 1.2 * R;
    let h = 0.5 * d;
    let p = ClumpShape::dimer(R, d).mass_properties("dimer").unwrap();
    let lens = PI * (4.0 * R + d) * (2.0 * R - d).powi(2) / 12.0;
    let volume = 2.0 * 4.0 / 3.0 * PI * R.powi(3) - lens;
    let rho2 = |x: f64| (R * R - (x.abs() - h).powi(2)).max(0.0);
    // Both halves separately, so that the kink at x = 0 is a node.
    let half = |f: &dyn Fn(f64) -> f64| 2.0 * simpson(f, 0.0, h + R, 200_000);
    let v1 = half(&|x| PI * rho2(x));
    let axial = half(&|x| 0.5 * PI * rho2(x).powi(2));
    let transverse = half(&|x| 0.25 * PI * rho2(x).powi(2) + PI * rho2(x) * x * x);
    assert!((v1 - volume).abs() < 1e-9 * volume, "the 1-D integral checks itself: {v1} vs {volume}");
    let rel = |a: f64, b: f64| (a - b).abs() / b;
    assert!(rel(p.volume, volume) < 1e-3, "volume {} vs {volume}", p.volume);
    assert!(rel(p.moments[0], axial) < 2e-3, "axial {} vs {axial}", p.moments[0]);
    assert!(rel(p.moments[1], transverse) < 2e-3, "transverse {} vs {transverse}", p.moments[1]);
    assert!(rel(p.moments[2], transverse) < 2e-3, "transverse {} vs {transverse}", p.moments[2]);
    // The body frame: origin at the centre, the spheres on the first axis.
    for o in &p.offsets {
        assert!((o.x.abs() - h).abs() < 1e-12 && o.y.abs() < 1e-12 && o.z.abs() < 1e-12, "{o:?}");
    }
    assert!(p.offsets[0].x * p.offsets[1].x < 0.0, "one sphere each side of the centre");
    assert!(p.centre.norm() < 1e-6 * R);
}

#[test]
fn spheres_that_do_not_overlap_are_refused_by_name() {
    let e = ClumpShape::dimer(R, 2.5 * R).mass_properties("grain").unwrap_err().to_string();
    assert!(e.contains("grain.spheres[1]") && e.contains("overlap"), "{e}");
    let e = ClumpShape { spheres: vec![] }.validate("grain").unwrap_err().to_string();
    assert!(e.contains("grain.spheres") && e.contains("at least one"), "{e}");
    let mut s = ClumpShape::dimer(R, R);
    s.spheres[0].radius = 0.0;
    let e = s.validate("grain").unwrap_err().to_string();
    assert!(e.contains("grain.spheres[0].radius"), "{e}");
    let mut sim = sim_in(open_box(0.01), Vec3::zeros(), coefficients(0.5, 0.0));
    let e = sim
        .add_clumps(&[spec(3, Vec3::zeros(), UnitQuaternion::identity(), Vec3::zeros(), Vec3::zeros())])
        .unwrap_err()
        .to_string();
    assert!(e.contains("clumps[0].shape"), "{e}");
    assert_eq!(sim.particles().len(), 0);
}

#[test]
fn a_free_symmetric_top_precesses_about_its_angular_momentum_at_the_closed_form_rate() {
    // Torque-free: L is constant and the symmetry axis e turns about L at
    // |L|/I⊥ (de/dt = ω × e, and ω = L/I⊥ + (1/I∥ − 1/I⊥)(L·e)e).
    let mut sim = sim_in(open_box(0.01), Vec3::zeros(), coefficients(0.5, 0.0));
    let k = sim.add_clump_shape(ClumpShape::dimer(R, 1.2 * R)).unwrap();
    let q0 = UnitQuaternion::from_euler_angles(0.3, -0.2, 0.5);
    sim.add_clumps(&[spec(k, Vec3::zeros(), q0, Vec3::zeros(), Vec3::new(40.0, 25.0, -10.0))]).unwrap();
    sim.prepare().unwrap();
    let b = sim.bodies();
    let (l, i_perp) = (b.angular_momentum[0], b.inertia[0][1]);
    let axis0 = b.orientation[0] * Vec3::x();
    let e0 = b.kinetic_energy(0);
    let steps = 20_000;
    sim.run(steps).unwrap();
    let b = sim.bodies();
    assert_eq!(b.angular_momentum[0], l, "no torque: L is constant exactly");
    let t = sim.time();
    let expected = UnitQuaternion::from_scaled_axis(l * (t / i_perp)) * axis0;
    let axis = b.orientation[0] * Vec3::x();
    let angle = axis.angle(&expected);
    assert!(
        angle < 1e-6,
        "axis off the closed form by {angle:e} rad after {:.1} turns",
        l.norm() / i_perp * t / (2.0 * PI)
    );
    let e1 = b.kinetic_energy(0);
    assert!((e1 - e0).abs() < 1e-9 * e0, "energy {e0} → {e1}");
    // The members stay where the body puts them.
    let p = sim.particles();
    let gap = (p.position[0] - p.position[1]).norm();
    assert!((gap - 1.2 * R).abs() < 1e-15, "{gap}");
}

#[test]
fn a_collision_of_two_clumps_conserves_momentum_and_angular_momentum() {
    // Hertz-Mindlin with friction, no rolling resistance (its constant
    // torque is not equal and opposite): every contact force acts at the
    // contact point, so the total linear and angular momentum (orbital plus
    // spin) are conserved to rounding, while energy is lost.
    let mut sim = sim_in(open_box(0.02), Vec3::zeros(), coefficients(0.5, 0.0));
    let trimer = ClumpShape {
        spheres: vec![
            ClumpSphere { centre: Vec3::zeros(), radius: R },
            ClumpSphere { centre: Vec3::new(1.3 * R, 0.0, 0.0), radius: 0.8 * R },
            ClumpSphere { centre: Vec3::new(0.0, 1.1 * R, 0.3 * R), radius: 0.9 * R },
        ],
    };
    let k = sim.add_clump_shape(trimer).unwrap();
    let qa = UnitQuaternion::from_euler_angles(0.1, 0.7, -0.4);
    let qb = UnitQuaternion::from_euler_angles(-1.1, 0.2, 2.0);
    sim.add_clumps(&[
        spec(k, Vec3::new(-3.5 * R, 0.4 * R, 0.0), qa, Vec3::new(0.3, 0.0, 0.01), Vec3::new(0.0, 0.0, 30.0)),
        spec(
            k,
            Vec3::new(3.5 * R, -0.3 * R, 0.2 * R),
            qb,
            Vec3::new(-0.3, 0.02, 0.0),
            Vec3::new(10.0, -5.0, 0.0),
        ),
    ])
    .unwrap();
    sim.prepare().unwrap();
    let momentum = |b: &Bodies| -> Vec3 { (0..b.len()).map(|k| b.velocity[k] * b.mass[k]).sum() };
    let energy = |b: &Bodies| -> f64 { (0..b.len()).map(|k| b.kinetic_energy(k)).sum() };
    let (p0, l0, e0) = (momentum(sim.bodies()), sim.bodies().total_angular_momentum(), energy(sim.bodies()));
    let (mut touched, mut after) = (false, 0);
    while after < 2000 && sim.step_count() < 20_000 {
        sim.step().unwrap();
        touched |= sim.bodies().force[0].norm() > 0.0;
        after += touched as u32;
    }
    let b = sim.bodies();
    assert!(touched, "the clumps met");
    let scale_p = b.mass[0] * 0.3;
    let scale_l = l0.norm().max(b.mass[0] * 0.3 * 3.5 * R);
    assert!((momentum(b) - p0).norm() < 1e-12 * scale_p, "momentum {p0:?} → {:?}", momentum(b));
    let l1 = b.total_angular_momentum();
    assert!((l1 - l0).norm() < 1e-9 * scale_l, "angular momentum {l0:?} → {l1:?}");
    assert!(energy(b) < 0.99 * e0, "a damped collision loses energy: {e0} → {}", energy(b));
}

#[test]
fn a_dimer_comes_to_rest_on_a_plane_at_the_hertz_overlap_of_its_weight() {
    // Released tilted, the dimer lands on one sphere, tips over and rests
    // on both: each carries half the weight, so each overlaps the floor by
    // δ with M·g/2 = 4/3·E*·√r·δ^1.5 (E* of the sphere-plane pair).
    let g = 9.81;
    let c = coefficients(0.5, 0.1);
    let mut sim = sim_in(open_box(0.01), Vec3::new(0.0, 0.0, -g), c);
    let k = sim.add_clump_shape(ClumpShape::dimer(R, 1.2 * R)).unwrap();
    sim.add_wall(Wall::plane("floor", Vec3::new(0.0, 0.0, -0.005), Vec3::z(), 0)).unwrap();
    let q = UnitQuaternion::from_euler_angles(0.0, -0.35, 0.2);
    sim.add_clumps(&[spec(k, Vec3::new(0.0, 0.0, -0.005 + 2.0 * R), q, Vec3::zeros(), Vec3::zeros())])
        .unwrap();
    let settle = observe::SettleDetector { kinetic_energy_per_particle: 1e-16, rotation: true };
    assert!(settle.run_until_settled(&mut sim, 500, 0.05, 1.0).unwrap(), "settled");
    let m = Material::default();
    let e = 2.0 * m.shear_modulus * (1.0 + m.poisson_ratio);
    let e_star = e / (2.0 * (1.0 - m.poisson_ratio * m.poisson_ratio));
    let weight = sim.bodies().mass[0] * g;
    let delta = (0.5 * weight / (4.0 / 3.0 * e_star * R.sqrt())).powf(2.0 / 3.0);
    let p = sim.particles();
    for i in 0..2 {
        let overlap = R - (p.position[i].z + 0.005);
        assert!((overlap - delta).abs() < 0.02 * delta, "sphere {i}: overlap {overlap:e} vs {delta:e}");
    }
    let b = sim.bodies();
    assert!(b.velocity[0].norm() < 1e-5 && b.omega(0).norm() < 1e-2, "{:?} {:?}", b.velocity[0], b.omega(0));
}

#[test]
fn a_clump_leaves_the_domain_whole() {
    let mut sim = sim_in(open_box(0.005), Vec3::zeros(), coefficients(0.5, 0.0));
    let k = sim.add_clump_shape(ClumpShape::dimer(R, 1.2 * R)).unwrap();
    let along_x = UnitQuaternion::identity();
    sim.add_clumps(&[
        spec(k, Vec3::new(0.0, 0.0, 0.0), along_x, Vec3::new(1.0, 0.0, 0.0), Vec3::zeros()),
        spec(k, Vec3::new(0.0, 0.003, 0.0), along_x, Vec3::zeros(), Vec3::zeros()),
    ])
    .unwrap();
    sim.prepare().unwrap();
    let stay = sim.bodies().id[1];
    while sim.removed_count() == 0 {
        sim.run(10).unwrap();
    }
    assert_eq!(sim.removed_count(), 2, "both spheres of the clump go");
    assert_eq!(sim.bodies().len(), 1);
    assert_eq!(sim.bodies().id[0], stay);
    assert!(sim.particles().body.iter().all(|&b| b == 0));
}

/// Dimers poured into a box with a periodic axis.
fn dimer_pour() -> Simulation {
    let domain = Domain { min: [0.0, 0.0, 0.0], max: [0.03, 0.015, 0.05], periodic: [false, true, false] };
    let config = SimConfig { domain, min_block: 16, ..SimConfig::default() };
    let c = PairCoefficients {
        restitution: 0.3,
        static_friction: 0.4,
        rolling_friction: 0.1,
        surface_energy: 0.5,
    };
    let mut sim =
        Simulation::new(config, HertzMindlinJkr::default(), MaterialTable::single(Material::default(), c))
            .unwrap();
    let k = sim.add_clump_shape(ClumpShape::dimer(R, 1.2 * R)).unwrap();
    let bound = 1.6 * R;
    let sites = RandomFill {
        region: Region { min: [0.0, 0.0, 0.0], max: [0.03, 0.015, 0.05] },
        sizes: SizeDistribution::Mono { radius: bound },
        material: 0,
        target: FillTarget::Count(120),
        seed: 5,
        max_attempts: 100_000,
    }
    .generate()
    .unwrap();
    let mut rng = Rng::new(9);
    let specs: Vec<ClumpSpec> = sites
        .iter()
        .map(|s| spec(k, s.position, random_orientation(&mut rng), Vec3::zeros(), Vec3::zeros()))
        .collect();
    sim.add_clumps(&specs).unwrap();
    sim.add_box(Vec3::zeros(), Vec3::new(0.03, 0.015, 0.05), 0).unwrap();
    sim
}

fn with_threads<T: Send>(n: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new().num_threads(n).build().unwrap().install(f)
}

#[test]
fn clumps_give_the_same_bits_on_any_thread_count_and_after_a_restart() {
    let run = || {
        let mut s = dimer_pour();
        s.run(3000).unwrap();
        (state_hash(&s), s.bodies().clone())
    };
    let (h1, b1) = with_threads(1, run);
    let (h2, b2) = with_threads(2, run);
    assert_eq!(h1, h2);
    assert_eq!(b1, b2);
    assert!(b1.position.iter().all(|x| x.z < 0.045), "the clumps fell");

    let dir = std::env::temp_dir().join(format!("dem-clumps-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("c.json");
    let mut s = dimer_pour();
    s.run(1500).unwrap();
    s.save_checkpoint(&path).unwrap();
    let mut r = Simulation::restore(&path, HertzMindlinJkr::default()).unwrap();
    r.run(1500).unwrap();
    assert_eq!(state_hash(&r), h1);
    assert_eq!(r.bodies(), &b1);
    std::fs::remove_dir_all(&dir).ok();
}
