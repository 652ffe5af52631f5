//! Mindlin tangential spring: Coulomb cap, stick-slip, energy balance.

mod common;
use approx::assert_relative_eq;
use common::*;
use dem_contact::*;

const R: f64 = 2.5e-3;

fn elastic_pair(mu: f64) -> PairConstants {
    soil_pair(PairCoefficients { restitution: 1.0, static_friction: mu, ..Default::default() })
}

fn law() -> (HertzNormal, MindlinTangential) {
    (HertzNormal, MindlinTangential)
}

fn slide(v: Vec3) -> ContactKinematics {
    ContactKinematics { v_rel: v, omega_rel: Vec3::zeros() }
}

#[test]
fn stick_then_slip_at_coulomb_limit() {
    let mu = 0.3;
    let p = elastic_pair(mu);
    let delta = 2e-5;
    let g = two_spheres(R, delta);
    let dt = 1e-6;
    let v = 1e-3;
    let mut h = ContactHistory::default();
    let f_n = 4.0 / 3.0 * p.e_star * g.r_eff.sqrt() * delta.powf(1.5);
    let s_t = 8.0 * p.g_star * (g.r_eff * delta).sqrt();
    let limit = mu * f_n;
    let mut x = 0.0;
    let mut slipped = false;
    for _ in 0..20_000 {
        let f = evaluate(&law(), &p, g, slide(Vec3::x() * v), dt, &mut h);
        x += v * dt;
        let ft = f.tangential.norm();
        assert!(ft <= limit * (1.0 + 1e-12), "force {ft} above the Coulomb limit {limit}");
        assert!(f.tangential.x < 0.0 && f.tangential.y == 0.0 && f.tangential.z == 0.0, "opposes sliding");
        if s_t * x < limit * (1.0 - 1e-9) {
            assert_relative_eq!(ft, s_t * x, max_relative = 1e-9);
        } else {
            assert_relative_eq!(ft, limit, max_relative = 1e-12);
            slipped = true;
        }
    }
    assert!(slipped, "the test must reach sliding");
    // Reversing the motion unloads elastically from the limit.
    let f = evaluate(&law(), &p, g, slide(-Vec3::x() * v), dt, &mut h);
    assert_relative_eq!(f.tangential.norm(), limit - s_t * v * dt, max_relative = 1e-9);
}

#[test]
fn friction_cap_holds_with_damping() {
    let p = soil_pair(PairCoefficients { restitution: 0.05, static_friction: 0.2, ..Default::default() });
    let g = two_spheres(R, 1e-5);
    let mut h = ContactHistory::default();
    for i in 0..2000 {
        let v = Vec3::new((i as f64 * 0.01).sin(), (i as f64 * 0.013).cos(), 0.0) * 0.5;
        let f = evaluate(&law(), &p, g, slide(v), 1e-6, &mut h);
        assert!(f.tangential.norm() <= 0.2 * f.friction_load * (1.0 + 1e-12));
    }
}

/// Drives a contact through a closed loop of tangential displacement while
/// the overlap changes, and returns (work done on the spring, elastic
/// energy stored at the end).
fn loop_energy(deltas: &[f64], moves: &[Vec3], mu: f64) -> (f64, f64) {
    let p = elastic_pair(mu);
    let dt = 1e-6;
    let mut h = ContactHistory::default();
    let mut work_in = 0.0;
    let sub = 200;
    let mut last_a = 0.0;
    let mut f_prev = Vec3::zeros();
    for (delta, step) in deltas.iter().zip(moves) {
        let v = *step / (sub as f64 * dt);
        for _ in 0..sub {
            let f = evaluate(&law(), &p, two_spheres(R, *delta), slide(v), dt, &mut h);
            // Work done *on* the contact by the motion, −F_t·v dt, by the
            // trapezoid rule (exact for a spring that is linear in a step).
            work_in -= 0.5 * (f.tangential + f_prev).dot(&v) * dt;
            f_prev = f.tangential;
            last_a = f.contact_radius;
        }
    }
    let s_t = 8.0 * p.g_star * last_a;
    (work_in, 0.5 * h.tangential.norm_squared() / s_t)
}

#[test]
fn tangential_spring_never_creates_energy() {
    // Load at high stiffness, unload the normal, return: the classic cycle
    // that makes an unrescaled incremental spring release energy it never
    // stored.
    let hi = 4e-5;
    let lo = 5e-6;
    let d = Vec3::x() * 2e-7;
    let (w, stored) = loop_energy(&[hi, lo, lo, hi], &[d, Vec3::zeros(), -d, Vec3::zeros()], 10.0);
    assert!(w >= stored - 1e-15, "work in {w} below energy stored {stored}");
    // Pseudo-random loops in the plane with a varying normal, with and
    // without sliding.
    let mut seed = 12345u64;
    let mut rnd = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for mu in [10.0, 0.3, 0.05] {
        for _ in 0..20 {
            let n = 8;
            let deltas: Vec<f64> = (0..n).map(|_| 2e-6 + 5e-5 * rnd()).collect();
            let mut moves: Vec<Vec3> =
                (0..n - 1).map(|_| Vec3::new(rnd() - 0.5, rnd() - 0.5, 0.0) * 1e-6).collect();
            let back: Vec3 = -moves.iter().sum::<Vec3>();
            moves.push(back);
            let (w, stored) = loop_energy(&deltas, &moves, mu);
            assert!(w >= stored - 1e-15 * (1.0 + w.abs()), "μ = {mu}: work in {w} < stored {stored}");
        }
    }
}

#[test]
fn elastic_cycle_without_normal_change_is_reversible() {
    let d = Vec3::new(1e-7, 5e-8, 0.0);
    let delta = 2e-5;
    let (w, stored) = loop_energy(&[delta, delta], &[d, -d], 10.0);
    // Peak stored energy is about ½·S_t·|d|² ≈ 3e-12 J.
    assert!(w.abs() < 1e-21 && stored < 1e-21, "w = {w}, stored = {stored}");
}

#[test]
fn spring_rotates_with_the_contact_frame() {
    let p = elastic_pair(10.0);
    let mut h = ContactHistory::default();
    let g = two_spheres(R, 2e-5);
    evaluate(&law(), &p, g, slide(Vec3::x() * 1e-3), 1e-6, &mut h);
    let before = h.tangential.norm();
    // Tilt the normal by 0.1 rad about y: the spring stays tangent, same length.
    let n = Vec3::new(0.1f64.sin(), 0.0, 0.1f64.cos());
    let g2 = ContactGeometry { normal: n, ..g };
    evaluate(&law(), &p, g2, slide(Vec3::zeros()), 1e-6, &mut h);
    assert!(h.tangential.dot(&n).abs() < 1e-15 * before);
    assert_relative_eq!(h.tangential.norm(), before, max_relative = 1e-12);
}
