//! The capillary bridge against the closed forms of Willett et al. (2000)
//! and Lian et al. (1993), and its formation/rupture hysteresis.

mod common;
use approx::assert_relative_eq;
use common::*;
use dem_contact::*;
use std::f64::consts::PI;

fn bridge(v: f64) -> CapillaryBridge {
    CapillaryBridge { volume_ratio: v, surface_tension: 0.072, contact_angle: 0.3 }
}

#[test]
fn contact_force_is_the_derjaguin_value() {
    let pair = soil_pair(PairCoefficients::default());
    let r = 2.5e-3;
    let b = bridge(0.05);
    // Equal spheres: R = r; sphere on a wall: R = 2r (twice the force).
    let f = at_rest(&b, &pair, two_spheres(r, 1e-5), &mut ContactHistory::default());
    assert_relative_eq!(-f.normal_elastic, 2.0 * PI * r * 0.072 * 0.3f64.cos(), max_relative = 1e-12);
    assert_relative_eq!(f.friction_load, -f.normal_elastic, max_relative = 1e-12);
    let f = at_rest(&b, &pair, sphere_wall(r, 1e-5), &mut ContactHistory::default());
    assert_relative_eq!(-f.normal_elastic, 4.0 * PI * r * 0.072 * 0.3f64.cos(), max_relative = 1e-12);
}

#[test]
fn force_across_a_gap_follows_willett_and_ruptures_at_lian() {
    let pair = soil_pair(PairCoefficients::default());
    let r = 2.0e-3;
    let v_ratio = 0.02;
    let b = bridge(v_ratio);
    let volume = v_ratio * r * r * r;
    let s_c = (1.0 + 0.15) * volume.cbrt();
    let f0 = 2.0 * PI * r * 0.072 * 0.3f64.cos();
    let mut h = ContactHistory::default();
    at_rest(&b, &pair, two_spheres(r, 1e-6), &mut h);
    for frac in [0.1, 0.5, 0.99] {
        let s = frac * s_c;
        let f = at_rest(&b, &pair, two_spheres(r, -s), &mut h);
        // S⁺ = (S/2)·√(R/V) with R = r for equal spheres.
        let sp = 0.5 * s * (r / volume).sqrt();
        assert_relative_eq!(-f.normal_elastic, f0 / (1.0 + 2.1 * sp + 10.0 * sp * sp), max_relative = 1e-12);
        assert_eq!(f.friction_load, 0.0, "no friction across a gap");
        assert!(f.interacting);
    }
    let f = at_rest(&b, &pair, two_spheres(r, -1.01 * s_c), &mut h);
    assert_eq!(f.normal_elastic, 0.0);
    assert!(!f.interacting, "a ruptured bridge lets the pair go");
    // Back inside the rupture distance without touching: no new bridge.
    let f = at_rest(&b, &pair, two_spheres(r, -0.5 * s_c), &mut h);
    assert_eq!(f.normal_elastic, 0.0, "a bridge forms only at contact");
}

#[test]
fn dry_spheres_approaching_feel_nothing_and_the_search_range_covers_rupture() {
    let pair = soil_pair(PairCoefficients::default());
    let b = bridge(0.05);
    let r = 2.5e-3;
    let f = at_rest(&b, &pair, two_spheres(r, -1e-5), &mut ContactHistory::default());
    assert_eq!(f.normal_elastic, 0.0);
    let g = two_spheres(r, 0.0);
    let rupture = b.rupture_distance(b.volume(r, r));
    assert!(b.max_gap(&pair, g.r_eff) >= rupture * (1.0 - 1e-12));
    let unequal = ContactGeometry::new(0.0, Vec3::z(), r, 3.0 * r, 1.0, 27.0);
    assert!(b.max_gap(&pair, unequal.r_eff) >= b.rupture_distance(b.volume(r, 3.0 * r)));
    assert_eq!(bridge(0.0).max_gap(&pair, g.r_eff), 0.0, "off: no wider search");
}

#[test]
fn invalid_parameters_name_the_field() {
    let e = CapillaryBridge { volume_ratio: -1.0, ..Default::default() }.validate().unwrap_err();
    assert!(e.to_string().contains("capillary.volume_ratio"), "{e}");
    let e = CapillaryBridge { contact_angle: 2.0, ..Default::default() }.validate().unwrap_err();
    assert!(e.to_string().contains("capillary.contact_angle"), "{e}");
}
