//! Shared helpers for the physics tests: a soil pair and a one-pair evaluator.
#![allow(dead_code)]

use dem_contact::*;

/// The paper's soil: G = 1.2 MPa, ν = 0.2, ρ = 1661 kg/m³.
pub fn soil() -> Material {
    Material::default()
}

/// Pair constants of soil on soil with the given coefficients.
pub fn soil_pair(c: PairCoefficients) -> PairConstants {
    PairConstants::new(&soil(), &soil(), &c).unwrap()
}

/// Mass of a soil sphere of radius r.
pub fn sphere_mass(r: f64) -> f64 {
    4.0 / 3.0 * std::f64::consts::PI * r * r * r * soil().density
}

/// Geometry of two equal soil spheres of radius r (normal +z) at overlap δ.
pub fn two_spheres(r: f64, delta: f64) -> ContactGeometry {
    let m = sphere_mass(r);
    ContactGeometry::new(delta, Vec3::z(), r, r, m, m)
}

/// Geometry of a soil sphere of radius r on a wall (normal +z) at overlap δ.
pub fn sphere_wall(r: f64, delta: f64) -> ContactGeometry {
    ContactGeometry::new(delta, Vec3::z(), r, f64::INFINITY, sphere_mass(r), f64::INFINITY)
}

/// Evaluate a law at rest (no relative motion).
pub fn at_rest<L: ContactLaw>(
    law: &L,
    pair: &PairConstants,
    g: ContactGeometry,
    h: &mut ContactHistory,
) -> ContactForces {
    evaluate(law, pair, g, ContactKinematics::default(), 1e-6, h)
}
