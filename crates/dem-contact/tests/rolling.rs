//! Rolling resistance against closed forms.

mod common;
use approx::assert_relative_eq;
use common::*;
use dem_contact::*;

const R: f64 = 2.5e-3;
const G: f64 = 9.81;

/// Overlap at which a sphere of radius R rests on a wall under its weight.
fn resting_overlap(p: &PairConstants) -> f64 {
    let w = sphere_mass(R) * G;
    (3.0 * w / (4.0 * p.e_star * R.sqrt())).powf(2.0 / 3.0)
}

#[test]
fn constant_torque_decelerates_at_five_mu_g_over_two_r() {
    let mu_r = 0.2;
    let p = soil_pair(PairCoefficients { rolling_friction: mu_r, ..Default::default() });
    let law = (HertzNormal, RollingResistance::ConstantTorque);
    let g = sphere_wall(R, resting_overlap(&p));
    let m = sphere_mass(R);
    let dt = 1e-5;
    let w0 = 50.0;
    let mut w = Vec3::new(0.0, w0, 0.0);
    let mut h = ContactHistory::default();
    let decel = 5.0 * mu_r * G / (2.0 * R);
    let t_stop = w0 / decel;
    let mut t = 0.0;
    while t < 1.5 * t_stop {
        let k = ContactKinematics { v_rel: Vec3::zeros(), omega_rel: w };
        let f = evaluate(&law, &p, g, k, dt, &mut h);
        assert_relative_eq!(f.normal_elastic, m * G, max_relative = 1e-9);
        w += f.torque_i / g.inertia_i * dt;
        t += dt;
        let expected = (w0 - decel * t).max(0.0);
        // Closed form until the cap (1/8 of the speed per step) takes over
        // in the last 8·decel·dt, then a geometric decay to rest.
        let tail = 8.0 * decel * dt;
        if expected > tail {
            assert!(
                (w.y - expected).abs() <= decel * dt * 1.0001,
                "t = {t}: ω = {}, expected {expected}",
                w.y
            );
        } else {
            assert!(w.y <= tail * 1.0001, "t = {t}: ω = {}", w.y);
        }
        assert!(w.y >= 0.0, "no reversal: ω = {}", w.y);
    }
    assert!(w.y < 1e-12 * w0, "comes to rest, no chatter: ω = {}", w.y);
}

#[test]
fn constant_torque_uses_each_particles_radius() {
    let p = soil_pair(PairCoefficients { rolling_friction: 0.1, ..Default::default() });
    let law = (HertzNormal, RollingResistance::ConstantTorque);
    let (ri, rj) = (2e-3, 3e-3);
    let (mi, mj) = (sphere_mass(ri), sphere_mass(rj));
    let g = ContactGeometry::new(1e-5, Vec3::z(), ri, rj, mi, mj);
    let k = ContactKinematics { v_rel: Vec3::zeros(), omega_rel: Vec3::new(100.0, 0.0, 7.0) };
    let f = evaluate(&law, &p, g, k, 1e-7, &mut ContactHistory::default());
    let fn_ = f.normal_elastic;
    // Twisting (z) is not rolling: only x is resisted.
    assert_relative_eq!(f.torque_i, Vec3::new(-0.1 * fn_ * ri, 0.0, 0.0), max_relative = 1e-12);
    assert_relative_eq!(f.torque_j, Vec3::new(0.1 * fn_ * rj, 0.0, 0.0), max_relative = 1e-12);
}

#[test]
fn epsd_is_elastic_below_the_limit_and_plastic_above() {
    let mu_r = 0.2;
    let p = soil_pair(PairCoefficients { rolling_friction: mu_r, ..Default::default() });
    let law = (HertzNormal, RollingResistance::Epsd(EpsdParams::default()));
    let g = sphere_wall(R, resting_overlap(&p));
    let dt = 1e-6;
    let omega = 0.5;
    let mut h = ContactHistory::default();
    let k = ContactKinematics { v_rel: Vec3::zeros(), omega_rel: Vec3::new(omega, 0.0, 0.0) };
    let f0 = evaluate(&law, &p, g, k, dt, &mut h);
    let k_r = 2.25 * f0.normal_stiffness * mu_r * mu_r * R * R;
    let limit = mu_r * R * f0.friction_load;
    let mut theta = omega * dt;
    let mut plastic_seen = false;
    for _ in 0..200_000 {
        let f = evaluate(&law, &p, g, k, dt, &mut h);
        theta += omega * dt;
        if k_r * theta < limit * (1.0 - 1e-9) {
            // Elastic: the spring moment is −k_r θ.
            assert_relative_eq!(h.rolling.x, -k_r * theta, max_relative = 1e-9);
        } else {
            // Plastic: the moment sits on μ_r R* F_n and the dashpot is off.
            assert_relative_eq!(h.rolling.norm(), limit, max_relative = 1e-12);
            assert_relative_eq!(f.torque_i.norm(), limit, max_relative = 1e-12);
            plastic_seen = true;
        }
    }
    assert!(plastic_seen);
    // Reverse: unloads along the elastic slope.
    let back = ContactKinematics { omega_rel: -k.omega_rel, ..k };
    evaluate(&law, &p, g, back, dt, &mut h);
    assert_relative_eq!(h.rolling.x, -limit + k_r * omega * dt, max_relative = 1e-9);
}

#[test]
fn epsd_damping_ratio_matches_its_definition() {
    let mu_r = 0.2;
    let p = soil_pair(PairCoefficients { rolling_friction: mu_r, ..Default::default() });
    let params = EpsdParams { damping_ratio: 0.5, ..Default::default() };
    let law = (HertzNormal, RollingResistance::Epsd(params));
    let g = sphere_wall(R, resting_overlap(&p));
    let k = ContactKinematics { v_rel: Vec3::zeros(), omega_rel: Vec3::new(0.0, 1e-3, 0.0) };
    let mut h = ContactHistory::default();
    let f = evaluate(&law, &p, g, k, 1e-9, &mut h);
    let k_r = 2.25 * f.normal_stiffness * mu_r * mu_r * R * R;
    let i_r = g.inertia_i + g.mass_i * R * R;
    let c_r = 2.0 * 0.5 * (i_r * k_r).sqrt();
    assert_relative_eq!(f.torque_i.y, h.rolling.y - c_r * 1e-3, max_relative = 1e-12);
}
