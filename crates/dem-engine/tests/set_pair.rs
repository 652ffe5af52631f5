//! Changing a pair's coefficients mid-run (`Simulation::set_pair`): the new
//! coefficients act from the next step, against closed forms; a larger
//! interaction range regrows the grid; a checkpoint keeps the change.

use approx::assert_relative_eq;
use dem_engine::dem_contact::{HertzMindlinJkr, Material, PairCoefficients, Vec3};
use dem_engine::*;

const R: f64 = 2.5e-3;

fn sim(c: PairCoefficients, gravity: f64) -> Simulation {
    let config = SimConfig {
        domain: Domain { min: [-0.2, -0.2, -0.01], max: [0.2, 0.2, 0.2], periodic: [false; 3] },
        gravity: Vec3::new(0.0, 0.0, -gravity),
        time_step: Some(2e-6),
        ..SimConfig::default()
    };
    Simulation::new(config, HertzMindlinJkr::default(), MaterialTable::single(Material::default(), c))
        .unwrap()
}

fn smooth() -> PairCoefficients {
    PairCoefficients { restitution: 0.3, static_friction: 0.0, rolling_friction: 0.0, surface_energy: 0.0 }
}

/// A sphere slides without friction, then friction is switched on: it
/// slides on at constant speed until then and starts rolling at 5/7 of
/// its speed 2u₀/(7μg) after the switch.
#[test]
fn friction_switched_on_mid_run_acts_from_then() {
    let (mu, g, u0) = (0.3, 9.81, 0.2);
    let mut s = sim(smooth(), g);
    s.add_wall(Wall::plane("floor", Vec3::zeros(), Vec3::z(), 0)).unwrap();
    let weight = 4.0 / 3.0 * std::f64::consts::PI * R.powi(3) * Material::default().density * g;
    s.prepare().unwrap();
    let e_star = s.pair_matrix().get(0, 0).e_star;
    let delta = (3.0 * weight / (4.0 * e_star * R.sqrt())).powf(2.0 / 3.0);
    let mut p = ParticleSpec::at_rest(Vec3::new(0.0, 0.0, R - delta), R, 0);
    p.velocity = Vec3::new(u0, 0.0, 0.0);
    s.add_particles(&[p]).unwrap();
    s.run(5000).unwrap();
    assert_relative_eq!(s.particles().velocity[0].x, u0, max_relative = 1e-9);
    assert_eq!(s.particles().omega[0].y, 0.0);
    s.set_pair(0, 0, PairCoefficients { static_friction: mu, ..smooth() }).unwrap();
    let t_switch = s.time();
    let t_roll = 2.0 * u0 / (7.0 * mu * g);
    let mut t_slip_end = None;
    while s.time() < t_switch + 2.0 * t_roll {
        s.step().unwrap();
        let (v, w) = (s.particles().velocity[0].x, s.particles().omega[0].y);
        if t_slip_end.is_none() && (v - w * R).abs() < 1e-4 * u0 {
            t_slip_end = Some(s.time() - t_switch);
        }
    }
    assert_relative_eq!(s.particles().velocity[0].x, 5.0 / 7.0 * u0, max_relative = 0.01);
    let t = t_slip_end.expect("rolls");
    assert!((t - t_roll).abs() / t_roll < 0.03, "slip ends {t} s after the switch, closed form {t_roll}");
}

/// Two touching spheres without gravity: cohesion switched on pulls them
/// to the JKR zero-load overlap δ₀ = a₀²/(3R*), a₀³ = 9πwR*²/(2E*), with
/// the work of adhesion w = 2γ (EDEM's surface energy γ: pull-off 3πγR*).
/// The JKR range is wider than the prepared grid's cells, so the grid
/// regrows.
#[test]
fn cohesion_switched_on_mid_run_reaches_the_jkr_zero_load_overlap() {
    let gamma = 0.5;
    let mut s = sim(smooth(), 0.0);
    s.add_particles(&[
        ParticleSpec::at_rest(Vec3::new(0.0, 0.0, 0.05), R, 0),
        ParticleSpec::at_rest(Vec3::new(2.0 * R - 1e-9, 0.0, 0.05), R, 0),
    ])
    .unwrap();
    s.run(1000).unwrap();
    let gap = |s: &Simulation| {
        let p = s.particles();
        (p.position[1] - p.position[0]).norm() - 2.0 * R
    };
    assert!(gap(&s) > -1e-8, "no cohesion yet: the spheres do not pull together ({})", gap(&s));
    s.set_pair(0, 0, PairCoefficients { surface_energy: gamma, ..smooth() }).unwrap();
    assert!(s.pair_matrix().max_gap() > 0.0, "JKR reaches past contact");
    s.run(100_000).unwrap();
    let e_star = s.pair_matrix().get(0, 0).e_star;
    let r_eff = 0.5 * R;
    let w = 2.0 * gamma;
    let a0 = (9.0 * std::f64::consts::PI * w * r_eff * r_eff / (2.0 * e_star)).cbrt();
    let delta0 = a0 * a0 / (3.0 * r_eff);
    assert_relative_eq!(-gap(&s), delta0, max_relative = 0.01);
}

/// A checkpoint written after the change restores it: the resumed run
/// equals the uninterrupted one bitwise. Bad material indices are refused
/// and leave the table as it was.
#[test]
fn a_changed_pair_survives_a_checkpoint_and_bad_indices_are_refused() {
    let mut a = sim(smooth(), 9.81);
    a.add_wall(Wall::plane("floor", Vec3::zeros(), Vec3::z(), 0)).unwrap();
    let specs: Vec<ParticleSpec> = (0..20)
        .map(|k| {
            let mut p =
                ParticleSpec::at_rest(Vec3::new(0.006 * (k % 5) as f64, 0.006 * (k / 5) as f64, 0.004), R, 0);
            p.velocity = Vec3::new(0.05, 0.0, -0.1);
            p
        })
        .collect();
    a.add_particles(&specs).unwrap();
    a.run(500).unwrap();
    let cohesive = PairCoefficients { static_friction: 0.5, surface_energy: 0.3, ..smooth() };
    a.set_pair(0, 0, cohesive).unwrap();
    let e = a.set_pair(0, 7, smooth()).unwrap_err().to_string();
    assert!(e.contains("set_pair") && e.contains("materials 0 and 7"), "{e}");
    assert_eq!(a.pair_matrix().get(0, 0).coefficients, cohesive);
    let dir = std::env::temp_dir().join(format!("dem-set-pair-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("after-change.json");
    a.save_checkpoint(&path).unwrap();
    let mut b = Simulation::restore(&path, HertzMindlinJkr::default()).unwrap();
    a.run(2000).unwrap();
    b.run(2000).unwrap();
    assert_eq!(b.pair_matrix().get(0, 0).coefficients, cohesive);
    let bits = |s: &Simulation| -> Vec<u64> {
        s.particles()
            .position
            .iter()
            .flat_map(|x| x.iter().map(|c| c.to_bits()).collect::<Vec<_>>())
            .collect()
    };
    assert_eq!(bits(&a), bits(&b));
    std::fs::remove_dir_all(&dir).ok();
}
