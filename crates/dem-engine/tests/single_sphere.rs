//! One sphere against a wall: bounce, 5/7 slip cessation, rolling stop
//! distance, mesh against analytic plane.

use approx::assert_relative_eq;
use dem_engine::dem_contact::{HertzMindlinJkr, Material, PairCoefficients, RollingResistance, Vec3};
use dem_engine::walls::TriMesh;
use dem_engine::*;

const R: f64 = 2.5e-3;

fn sim(c: PairCoefficients, rolling: RollingResistance, gravity: f64) -> Simulation {
    let config = SimConfig {
        domain: Domain { min: [-0.2, -0.2, -0.01], max: [0.2, 0.2, 0.2], periodic: [false; 3] },
        gravity: Vec3::new(0.0, 0.0, -gravity),
        time_step: Some(2e-6),
        ..SimConfig::default()
    };
    let law = HertzMindlinJkr { rolling, ..Default::default() };
    Simulation::new(config, law, MaterialTable::single(Material::default(), c)).unwrap()
}

/// Overlap at which a sphere of radius R rests on the floor under gravity g.
fn resting_overlap(s: &Simulation, g: f64) -> f64 {
    let weight = 4.0 / 3.0 * std::f64::consts::PI * R.powi(3) * 1661.0 * g;
    (3.0 * weight / (4.0 * s.pair_matrix().get(0, 0).e_star * R.sqrt())).powf(2.0 / 3.0)
}

fn drop_and_measure(wall: Wall, e: f64) -> f64 {
    let c =
        PairCoefficients { restitution: e, static_friction: 0.0, rolling_friction: 0.0, surface_energy: 0.0 };
    // Without gravity: with it, the soft sphere's millisecond contact would
    // lose g·t_c of rebound speed, which is not restitution.
    let mut s = sim(c, RollingResistance::None, 0.0);
    s.add_wall(wall).unwrap();
    let mut p = ParticleSpec::at_rest(Vec3::new(0.001, 0.0007, R + 1e-4), R, 0);
    p.velocity = Vec3::new(0.0, 0.0, -0.5);
    s.add_particles(&[p]).unwrap();
    // Speed at first touch and at separation.
    let mut v_in = None;
    loop {
        let z = s.particles().position[0].z;
        let v = s.particles().velocity[0].z;
        if v_in.is_none() && z <= R {
            v_in = Some(v);
        }
        if let Some(v0) = v_in {
            if z > R && v > 0.0 {
                return -v / v0;
            }
        }
        s.step().unwrap();
        assert!(s.time() < 0.1, "no rebound");
    }
}

#[test]
fn dropped_sphere_bounces_with_its_restitution() {
    for e in [0.1, 0.3, 0.6, 0.9] {
        let plane = Wall::plane("floor", Vec3::zeros(), Vec3::z(), 0);
        let got = drop_and_measure(plane, e);
        assert!((got - e).abs() / e < 0.02, "plane e = {e}: measured {got}");
    }
}

#[test]
fn mesh_and_plane_give_the_same_bounce() {
    for e in [0.3, 0.9] {
        let plane = drop_and_measure(Wall::plane("floor", Vec3::zeros(), Vec3::z(), 0), e);
        // The sphere lands near the shared diagonal of the two triangles.
        let mesh = TriMesh::rectangle(2, 0.0, [-0.05, -0.05], [0.05, 0.05]);
        let m = drop_and_measure(Wall::mesh("floor", mesh, 0), e);
        assert_relative_eq!(plane, m, max_relative = 1e-9);
    }
}

#[test]
fn sliding_sphere_starts_rolling_at_five_sevenths() {
    let mu = 0.3;
    let g = 9.81;
    let c = PairCoefficients {
        restitution: 0.3,
        static_friction: mu,
        rolling_friction: 0.0,
        surface_energy: 0.0,
    };
    let mut s = sim(c, RollingResistance::None, g);
    s.add_wall(Wall::plane("floor", Vec3::zeros(), Vec3::z(), 0)).unwrap();
    // Rest it on the floor first.
    let delta = resting_overlap(&s, g);
    let u0 = 0.2;
    let mut p = ParticleSpec::at_rest(Vec3::new(0.0, 0.0, R - delta), R, 0);
    p.velocity = Vec3::new(u0, 0.0, 0.0);
    s.add_particles(&[p]).unwrap();
    let t_roll = 2.0 * u0 / (7.0 * mu * g);
    let mut t_slip_end = None;
    while s.time() < 2.0 * t_roll {
        s.step().unwrap();
        let v = s.particles().velocity[0].x;
        let w = s.particles().omega[0].y;
        // Slip velocity at the contact point: v − ωR (ω about +y rolls +x).
        if t_slip_end.is_none() && (v - w * R).abs() < 1e-4 * u0 {
            t_slip_end = Some(s.time());
        }
    }
    let v = s.particles().velocity[0].x;
    assert_relative_eq!(v, 5.0 / 7.0 * u0, max_relative = 0.01);
    let t = t_slip_end.expect("rolls");
    assert!((t - t_roll).abs() / t_roll < 0.03, "slip ends at {t}, closed form {t_roll}");
}

#[test]
fn rolling_sphere_stops_at_closed_form_distance() {
    let mu_r = 0.05;
    let g = 9.81;
    let c = PairCoefficients {
        restitution: 0.3,
        static_friction: 0.5,
        rolling_friction: mu_r,
        surface_energy: 0.0,
    };
    let mut s = sim(c, RollingResistance::ConstantTorque, g);
    s.add_wall(Wall::plane("floor", Vec3::zeros(), Vec3::z(), 0)).unwrap();
    let delta = resting_overlap(&s, g);
    let v0 = 0.1;
    let mut p = ParticleSpec::at_rest(Vec3::new(0.0, 0.0, R - delta), R, 0);
    p.velocity = Vec3::new(v0, 0.0, 0.0);
    p.omega = Vec3::new(0.0, v0 / (R - delta / 2.0), 0.0);
    s.add_particles(&[p]).unwrap();
    // a = 5 μ_r g / 7 when rolling without slip; stop at 7 v0² / (10 μ_r g).
    let expected = 7.0 * v0 * v0 / (10.0 * mu_r * g);
    while s.particles().velocity[0].x > 1e-5 && s.time() < 1.0 {
        s.step().unwrap();
    }
    let x = s.particles().position[0].x;
    assert!((x - expected).abs() / expected < 0.02, "stopped at {x}, closed form {expected}");
}

#[test]
fn sliding_across_a_shared_edge_feels_the_plane_force() {
    // A sphere pressed into the floor slides across the diagonal shared by
    // the two triangles of a square, and across a second square's edge:
    // the force history equals that of an infinite plane.
    let c = PairCoefficients {
        restitution: 0.5,
        static_friction: 0.3,
        rolling_friction: 0.1,
        surface_energy: 0.0,
    };
    let run = |wall: Wall| -> Vec<Vec3> {
        let mut s = sim(c, RollingResistance::ConstantTorque, 9.81);
        s.add_wall(wall).unwrap();
        // Starts in the second triangle of the left square, crosses its
        // diagonal, then the edge x = 0 between the squares.
        let mut p = ParticleSpec::at_rest(Vec3::new(-0.014, -0.004, R - 2e-6), R, 0);
        p.velocity = Vec3::new(1.0, 0.2, 0.0);
        s.add_particles(&[p]).unwrap();
        let mut f = Vec::new();
        for _ in 0..16000 {
            s.step().unwrap();
            f.push(s.wall_loads()[0].force);
        }
        assert!(s.particles().position[0].x > 0.005, "crossed x = 0");
        f
    };
    let plane = run(Wall::plane("floor", Vec3::zeros(), Vec3::z(), 0));
    let tris = [
        // Two squares side by side at x = 0, each split along a diagonal.
        [Vec3::new(-0.02, -0.02, 0.0), Vec3::new(0.0, -0.02, 0.0), Vec3::new(0.0, 0.02, 0.0)],
        [Vec3::new(-0.02, -0.02, 0.0), Vec3::new(0.0, 0.02, 0.0), Vec3::new(-0.02, 0.02, 0.0)],
        [Vec3::new(0.0, -0.02, 0.0), Vec3::new(0.02, -0.02, 0.0), Vec3::new(0.02, 0.02, 0.0)],
        [Vec3::new(0.0, -0.02, 0.0), Vec3::new(0.02, 0.02, 0.0), Vec3::new(0.0, 0.02, 0.0)],
    ];
    let mesh = run(Wall::mesh("floor", TriMesh::from_triangles("floor", &tris).unwrap(), 0));
    let mut crossed = 0;
    for (k, (a, b)) in plane.iter().zip(&mesh).enumerate() {
        assert!((a - b).norm() <= 1e-9 * a.norm().max(1e-12), "step {k}: plane {a:?}, mesh {b:?}");
        crossed += (a.norm() > 0.0) as usize;
    }
    assert!(crossed > 15000, "the sphere stayed in contact");
}

#[test]
fn two_rolling_contacts_do_not_chatter() {
    // A sphere in a corner under tilted gravity has two rolling contacts
    // acting on one ω. With a per-contact cap that removes the whole rolling
    // speed, their torques overshoot together and flip sign every step, and
    // the wall loads no longer balance the weight at any instant.
    for gamma in [0.0, 0.5] {
        let c = PairCoefficients {
            restitution: 0.3,
            static_friction: 0.5,
            rolling_friction: 0.2,
            surface_energy: gamma,
        };
        let mut s = {
            let config = SimConfig {
                domain: Domain { min: [0.0; 3], max: [0.04, 0.04, 0.1], periodic: [false; 3] },
                gravity: Vec3::new(-9.81, 0.0, -9.81),
                ..SimConfig::default()
            };
            Simulation::new(config, HertzMindlinJkr::default(), MaterialTable::single(Material::default(), c))
                .unwrap()
        };
        s.add_particles(&[ParticleSpec::at_rest(Vec3::new(0.00249, 0.02, 0.00249), R, 0)]).unwrap();
        s.add_wall(Wall::plane("floor", Vec3::zeros(), Vec3::z(), 0)).unwrap();
        s.add_wall(Wall::plane("lateral", Vec3::zeros(), Vec3::x(), 0)).unwrap();
        s.run(3000).unwrap();
        let weight = s.particles().mass[0] * 9.81;
        for _ in 0..200 {
            s.step().unwrap();
            let sum = s.wall_loads()[0].force + s.wall_loads()[1].force;
            assert!(
                (sum - Vec3::new(-weight, 0.0, -weight)).norm() < 1e-6 * weight,
                "γ = {gamma}: loads {sum:?}"
            );
        }
    }
}
