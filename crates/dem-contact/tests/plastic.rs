//! Plastic unloading against its closed forms: residual indentation,
//! restitution √(1 − λ_p), and exact Hertz when off.

mod common;
use approx::assert_relative_eq;
use common::*;
use dem_contact::*;

/// Integrates an undamped head-on impact (e = 1 in the Hertz damping) with
/// the plastic law and returns the rebound/approach speed ratio.
fn plastic_restitution(ratio: f64, v0: f64) -> f64 {
    let pair = soil_pair(PairCoefficients { restitution: 1.0, ..Default::default() });
    let law = (HertzNormal, PlasticUnloading { ratio });
    let r = 2.5e-3;
    let g = |d| two_spheres(r, d);
    let (m_eff, r_eff) = (g(0.0).m_eff, g(0.0).r_eff);
    let t_contact = 2.87 * (m_eff * m_eff / (r_eff * pair.e_star * pair.e_star * v0)).powf(0.2);
    let dt = t_contact / 20_000.0;
    let (mut delta, mut u) = (0.0, v0);
    let mut h = ContactHistory::default();
    let mut accel = |d: f64, u: f64| {
        let k = ContactKinematics { v_rel: -Vec3::z() * u, omega_rel: Vec3::zeros() };
        -evaluate(&law, &pair, g(d), k, dt, &mut h).normal_total() / m_eff
    };
    let mut a = accel(delta, u);
    let mut steps = 0;
    // Contact ends when the force has vanished on the way out.
    while !(u < 0.0 && a == 0.0) {
        let u_half = u + 0.5 * dt * a;
        delta += dt * u_half;
        a = accel(delta, u_half);
        u = u_half + 0.5 * dt * a;
        steps += 1;
        assert!(steps < 10_000_000);
    }
    -u / v0
}

#[test]
fn plastic_restitution_is_sqrt_one_minus_ratio() {
    for ratio in [0.1, 0.36, 0.7] {
        for v0 in [0.1, 1.0] {
            let e = plastic_restitution(ratio, v0);
            assert_relative_eq!(e, (1.0 - ratio).sqrt(), max_relative = 2e-3);
        }
    }
}

#[test]
fn unloading_leaves_the_residual_indentation() {
    let pair = soil_pair(PairCoefficients::default());
    let law = (HertzNormal, PlasticUnloading { ratio: 0.4 });
    let r = 2.5e-3;
    let mut h = ContactHistory::default();
    let d_max = 2e-4;
    let f_max = at_rest(&law, &pair, two_spheres(r, d_max), &mut h).normal_elastic;
    assert_relative_eq!(
        f_max,
        at_rest(&HertzNormal, &pair, two_spheres(r, d_max), &mut ContactHistory::default()).normal_elastic
    );
    // Zero force at δ_p = 0.4·δ_max, the Hertz shape in between.
    let f = at_rest(&law, &pair, two_spheres(r, 0.4 * d_max), &mut h);
    assert!(f.normal_elastic.abs() < 1e-12 * f_max, "{}", f.normal_elastic);
    assert!(f.interacting, "the indentation is remembered");
    let f = at_rest(&law, &pair, two_spheres(r, 0.7 * d_max), &mut h);
    assert_relative_eq!(f.normal_elastic, f_max * 0.5f64.powf(1.5), max_relative = 1e-12);
    // Reloading beyond δ_max is Hertz again.
    let f = at_rest(&law, &pair, two_spheres(r, 1.1 * d_max), &mut h);
    assert_relative_eq!(
        f.normal_elastic,
        at_rest(&HertzNormal, &pair, two_spheres(r, 1.1 * d_max), &mut ContactHistory::default())
            .normal_elastic
    );
}

#[test]
fn off_is_exactly_hertz_and_bad_ratios_are_rejected() {
    let pair = soil_pair(PairCoefficients::default());
    let law = (HertzNormal, PlasticUnloading::default());
    let mut h = ContactHistory::default();
    let r = 2.5e-3;
    at_rest(&law, &pair, two_spheres(r, 2e-4), &mut h);
    let a = at_rest(&law, &pair, two_spheres(r, 1e-4), &mut h);
    let b = at_rest(&HertzNormal, &pair, two_spheres(r, 1e-4), &mut ContactHistory::default());
    assert_eq!(a, b);
    let e = PlasticUnloading { ratio: 0.9 }.validate().unwrap_err();
    assert!(e.to_string().contains("plastic.ratio"), "{e}");
}
