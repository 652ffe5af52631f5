//! Clumps: rigid grains of several overlapping spheres.
//!
//! The multisphere convention of EDEM and LIGGGHTS: a clump's spheres are
//! ordinary particles of the contact loops (the broad phase never pairs two
//! spheres of one clump), and the clump moves as one rigid body
//! ([`Bodies`]). Register a shape once (`Simulation::add_clump_shape`,
//! which computes its mass properties), then add clumps of it
//! (`Simulation::add_clumps`, in `simulation_clumps.rs`).
//!
//! A member sphere's particle mass is its clump's mass: the contact laws'
//! effective mass, and with it the damping that sets the restitution, is
//! that of the grains that collide, so two clumps that meet centre to
//! centre rebound as two spheres of their mass would.

mod bodies;
mod shape;

pub use bodies::{Bodies, NO_BODY};
pub use shape::{ClumpShape, ClumpSphere, MassProperties};

use dem_contact::Vec3;
use nalgebra::UnitQuaternion;

/// A registered shape: its spheres and unit-density mass properties.
#[derive(Debug, Clone)]
pub(crate) struct ClumpTemplate {
    pub shape: ClumpShape,
    pub props: MassProperties,
}

/// One clump to add.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClumpSpec {
    /// Shape index from `Simulation::add_clump_shape`.
    pub shape: usize,
    /// Centre of mass (m).
    pub position: Vec3,
    /// Orientation of the shape's principal frame (body to world).
    pub orientation: UnitQuaternion<f64>,
    /// Velocity of the centre of mass (m/s).
    pub velocity: Vec3,
    /// Angular velocity (rad/s).
    pub omega: Vec3,
    /// Material index (of every sphere).
    pub material: u16,
}

/// An orientation drawn uniformly over all rotations (Shoemake's method:
/// three uniform numbers give a uniformly distributed unit quaternion).
pub fn random_orientation(rng: &mut seeded_rng::Rng) -> UnitQuaternion<f64> {
    use std::f64::consts::TAU;
    let (u1, u2, u3) = (rng.uniform(), rng.uniform(), rng.uniform());
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    let q = nalgebra::Quaternion::new(
        b * (TAU * u3).cos(),
        a * (TAU * u2).sin(),
        a * (TAU * u2).cos(),
        b * (TAU * u3).sin(),
    );
    UnitQuaternion::new_normalize(q)
}
