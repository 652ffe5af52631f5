//! Hertz normal force, stiffness and restitution against closed forms.

mod common;
use approx::assert_relative_eq;
use common::*;
use dem_contact::*;

#[test]
fn hertz_force_and_stiffness_match_closed_form_sphere_sphere() {
    let pair = soil_pair(PairCoefficients::default());
    let r = 2.5e-3;
    let r_eff = r / 2.0;
    // E* for equal materials: E / (2(1 − ν²)).
    let e_star = 2.88e6 / (2.0 * (1.0 - 0.04));
    for delta in [1e-7, 1e-5, 1e-4, 5e-4] {
        let f = at_rest(&HertzNormal, &pair, two_spheres(r, delta), &mut ContactHistory::default());
        assert_relative_eq!(
            f.normal_elastic,
            4.0 / 3.0 * e_star * r_eff.sqrt() * delta.powf(1.5),
            max_relative = 1e-12
        );
        assert_relative_eq!(f.normal_stiffness, 2.0 * e_star * (r_eff * delta).sqrt(), max_relative = 1e-12);
        assert_eq!(f.normal_damping, 0.0, "no motion, no damping");
        assert!(f.interacting);
    }
}

#[test]
fn hertz_force_matches_closed_form_sphere_wall() {
    let wall = Material::pmma();
    let pair = PairConstants::new(&soil(), &wall, &PairCoefficients::default()).unwrap();
    let e_star = 1.0 / ((1.0 - 0.04) / 2.88e6 + (1.0 - 0.09) / (2.0 * 2.0e6 * 1.3));
    let r = 2.5e-3;
    let delta = 2e-5;
    let f = at_rest(&HertzNormal, &pair, sphere_wall(r, delta), &mut ContactHistory::default());
    assert_relative_eq!(
        f.normal_elastic,
        4.0 / 3.0 * e_star * r.sqrt() * delta.powf(1.5),
        max_relative = 1e-12
    );
    // The wall acts as an infinite partner: R* = R.
    assert_relative_eq!(f.contact_radius, (r * delta).sqrt(), max_relative = 1e-12);
}

#[test]
fn no_force_without_overlap() {
    let pair = soil_pair(PairCoefficients::default());
    let f = at_rest(
        &HertzMindlinJkr::default(),
        &pair,
        two_spheres(2.5e-3, -1e-6),
        &mut ContactHistory::default(),
    );
    assert!(!f.interacting);
    assert_eq!(f.normal_total(), 0.0);
}

/// Integrates a head-on impact of two spheres with velocity Verlet and
/// returns the ratio of separation to approach speed.
fn measured_restitution(e: f64, v0: f64, wall: bool) -> f64 {
    let c = PairCoefficients { restitution: e, ..Default::default() };
    let pair = soil_pair(c);
    let r = 2.5e-3;
    let m = sphere_mass(r);
    let g = |delta| if wall { sphere_wall(r, delta) } else { two_spheres(r, delta) };
    let m_eff = g(0.0).m_eff;
    // Relative coordinate: overlap δ, relative velocity u = dδ/dt.
    let e_star = pair.e_star;
    let r_eff = g(0.0).r_eff;
    let t_contact = 2.87 * (m_eff * m_eff / (r_eff * e_star * e_star * v0)).powf(0.2);
    let dt = t_contact / 4000.0;
    let mut delta = 0.0;
    let mut u = v0; // approaching: overlap grows
    let mut h = ContactHistory::default();
    let accel = |delta: f64, u: f64, h: &mut ContactHistory| {
        // Normal points j → i; i approaches j, so v_rel·n = −u.
        let k = ContactKinematics { v_rel: -Vec3::z() * u, omega_rel: Vec3::zeros() };
        let f = evaluate(&HertzNormal, &pair, g(delta), k, dt, h);
        -f.normal_total() / m_eff
    };
    let mut a = accel(delta, u, &mut h);
    let mut steps = 0;
    while delta >= 0.0 {
        let u_half = u + 0.5 * dt * a;
        delta += dt * u_half;
        a = accel(delta, u_half, &mut h);
        u = u_half + 0.5 * dt * a;
        steps += 1;
        assert!(steps < 1_000_000);
    }
    let _ = m;
    -u / v0
}

#[test]
fn restitution_recovered_within_one_percent() {
    for e in [0.05, 0.3, 0.6, 0.9] {
        for v0 in [0.1, 1.0] {
            for wall in [false, true] {
                let got = measured_restitution(e, v0, wall);
                assert!((got - e).abs() / e < 0.01, "e = {e}, v0 = {v0}, wall = {wall}: measured {got}");
            }
        }
    }
}

#[test]
fn restitution_one_is_elastic() {
    let got = measured_restitution(1.0, 0.5, false);
    assert_relative_eq!(got, 1.0, max_relative = 1e-6);
}
