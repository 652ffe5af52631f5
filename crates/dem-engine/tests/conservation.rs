//! An elastic, frictionless gas in a periodic box conserves energy and
//! momentum; in a walled box it conserves energy.

use dem_engine::dem_contact::{HertzMindlinJkr, Material, PairCoefficients, RollingResistance, Vec3};
use dem_engine::insertion::{FillTarget, RandomFill, SizeDistribution};
use dem_engine::*;

const R: f64 = 2.5e-3;

/// Kinetic plus Hertz elastic energy, U = 8/15·E*·√R*·δ^{5/2} per contact.
fn total_energy(s: &Simulation, walls: bool) -> f64 {
    let p = s.particles();
    let e_star = s.pair_matrix().get(0, 0).e_star;
    let d = &s.config().domain;
    let mut u = 0.0;
    for i in 0..p.len() {
        for j in i + 1..p.len() {
            let delta = p.radius[i] + p.radius[j] - d.delta(&p.position[i], &p.position[j]).norm();
            if delta > 0.0 {
                let r = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
                u += 8.0 / 15.0 * e_star * r.sqrt() * delta.powf(2.5);
            }
        }
        if walls {
            for k in 0..3 {
                for (dist, ok) in
                    [(p.position[i][k] - d.min[k] - 0.002, true), (d.max[k] - 0.002 - p.position[i][k], true)]
                {
                    let delta = p.radius[i] - dist;
                    if ok && delta > 0.0 {
                        u += 8.0 / 15.0 * e_star * p.radius[i].sqrt() * delta.powf(2.5);
                    }
                }
            }
        }
    }
    p.kinetic_energy() + u
}

fn gas(periodic: bool, sizes: SizeDistribution) -> Simulation {
    let l = 0.03;
    let config = SimConfig {
        domain: Domain { min: [0.0; 3], max: [l; 3], periodic: [periodic; 3] },
        gravity: Vec3::zeros(),
        // About 100 steps per collision (3 % of the Rayleigh step): the
        // test is about the integrator's accuracy, not the default step.
        time_step: Some(1e-5),
        min_block: 16,
        ..SimConfig::default()
    };
    let c = PairCoefficients {
        restitution: 1.0,
        static_friction: 0.0,
        rolling_friction: 0.0,
        surface_energy: 0.0,
    };
    let law = HertzMindlinJkr { rolling: RollingResistance::None, ..Default::default() };
    let mut s = Simulation::new(config, law, MaterialTable::single(Material::default(), c)).unwrap();
    let inset = if periodic { 0.0 } else { 0.002 };
    let fill = RandomFill {
        region: Region { min: [inset; 3], max: [l - inset; 3] },
        sizes,
        material: 0,
        target: FillTarget::Count(60),
        seed: 7,
        max_attempts: 10_000,
    };
    let mut specs = fill.generate().unwrap();
    let mut rng = Rng::new(11);
    for p in &mut specs {
        p.velocity = Vec3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)) * 0.3;
    }
    s.add_particles(&specs).unwrap();
    if !periodic {
        s.add_box(Vec3::repeat(0.002), Vec3::repeat(l - 0.002), 0).unwrap();
    }
    s
}

#[test]
fn elastic_gas_conserves_energy_and_momentum_over_1e5_steps() {
    let mut s = gas(true, SizeDistribution::Uniform { min: 0.8 * R, max: R });
    s.prepare().unwrap();
    let e0 = total_energy(&s, false);
    let p0 = s.particles().momentum();
    let scale = s.particles().mass.iter().sum::<f64>() * 0.3;
    let mut worst: f64 = 0.0;
    for _ in 0..100 {
        s.run(1000).unwrap();
        worst = worst.max(((total_energy(&s, false) - e0) / e0).abs());
        let dp = (s.particles().momentum() - p0).norm();
        assert!(dp < 1e-12 * scale, "momentum drifted by {dp}");
    }
    assert_eq!(s.step_count(), 100_000);
    assert!(s.rebuild_count() > 10, "the gas moved");
    // Velocity Verlet, ~100 steps per collision: the error stays bounded
    // (measured: at most 2.5e-5 over the run), no drift.
    assert!(worst < 1e-4, "energy drifted by {worst}");
}

#[test]
fn elastic_gas_in_a_box_conserves_energy() {
    let mut s = gas(false, SizeDistribution::Mono { radius: R });
    s.prepare().unwrap();
    let e0 = total_energy(&s, true);
    s.run(20_000).unwrap();
    let e1 = total_energy(&s, true);
    assert!(((e1 - e0) / e0).abs() < 1e-4, "energy {e0} → {e1}");
    assert_eq!(s.particles().len(), 60, "nobody escaped");
}
