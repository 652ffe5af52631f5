//! Clumps: rigid grains of several overlapping spheres.
//!
//! The multisphere convention of EDEM and LIGGGHTS: a clump's spheres are
//! ordinary particles of the contact loops (the broad phase never pairs two
//! spheres of one clump), and the clump moves as one rigid body
//! ([`Bodies`]). Register a shape once ([`Simulation::add_clump_shape`],
//! which computes its mass properties), then add clumps of it
//! ([`Simulation::add_clumps`]).
//!
//! A member sphere's particle mass is its clump's mass: the contact laws'
//! effective mass, and with it the damping that sets the restitution, is
//! that of the grains that collide, so two clumps that meet centre to
//! centre rebound as two spheres of their mass would.

mod bodies;
mod shape;

pub use bodies::{Bodies, NO_BODY};
pub use shape::{ClumpShape, ClumpSphere, MassProperties};

use std::ops::Range;

use dem_contact::{ContactLaw, Vec3};
use nalgebra::UnitQuaternion;

use crate::error::EngineError;
use crate::particles::ParticleSpec;
use crate::simulation::Simulation;

/// A registered shape: its spheres and unit-density mass properties.
#[derive(Debug, Clone)]
pub(crate) struct ClumpTemplate {
    pub shape: ClumpShape,
    pub props: MassProperties,
}

/// One clump to add.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClumpSpec {
    /// Shape index from [`Simulation::add_clump_shape`].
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

impl<L: ContactLaw> Simulation<L> {
    /// Registers a clump shape; returns its index for [`ClumpSpec::shape`].
    /// Errors: a shape with no sphere, a radius ≤ 0, or spheres that do not
    /// overlap into one grain (the error names the sphere).
    pub fn add_clump_shape(&mut self, shape: ClumpShape) -> Result<usize, EngineError> {
        let field = format!("clump_shapes[{}]", self.clump_shapes.len());
        let props = shape.mass_properties(&field)?;
        self.clump_shapes.push(ClumpTemplate { shape, props });
        Ok(self.clump_shapes.len() - 1)
    }

    /// The mass properties (unit density) of registered shape `k`.
    pub fn clump_shape(&self, k: usize) -> Option<(&ClumpShape, &MassProperties)> {
        self.clump_shapes.get(k).map(|t| (&t.shape, &t.props))
    }

    /// Adds clumps; returns their body ids. Mass and inertia come from the
    /// material's density. On a bad clump nothing is added and the error
    /// names its index.
    pub fn add_clumps(&mut self, specs: &[ClumpSpec]) -> Result<Range<u64>, EngineError> {
        let (n_particles, n_bodies, id0, body_id0) =
            (self.particles.len(), self.bodies.len(), self.next_id, self.next_body_id);
        let out = specs.iter().enumerate().try_for_each(|(k, c)| self.push_clump(k, c));
        if let Err(e) = out {
            self.particles.truncate(n_particles);
            self.bodies.truncate(n_bodies);
            self.next_id = id0;
            self.next_body_id = body_id0;
            return Err(e);
        }
        self.prepared = false;
        Ok(body_id0..self.next_body_id)
    }

    /// The clumps' rigid bodies.
    pub fn bodies(&self) -> &Bodies {
        &self.bodies
    }

    fn push_clump(&mut self, k: usize, c: &ClumpSpec) -> Result<(), EngineError> {
        let t = self.clump_shapes.get(c.shape).ok_or_else(|| {
            EngineError::config(format!("clumps[{k}].shape"), format!("no clump shape {}", c.shape))
        })?;
        let m = self.table.materials.get(c.material as usize).ok_or_else(|| {
            EngineError::config(format!("clumps[{k}].material"), format!("no material {}", c.material))
        })?;
        let finite = |v: &Vec3| v.iter().all(|x| x.is_finite());
        let unit = c.orientation.coords.iter().all(|x| x.is_finite());
        if !(finite(&c.position) && finite(&c.velocity) && finite(&c.omega) && unit) {
            return Err(EngineError::config(
                format!("clumps[{k}]"),
                "position, orientation and velocities must be finite",
            ));
        }
        let mass = t.props.volume * m.density;
        let inertia = t.props.moments * m.density;
        let b = self.bodies.len() as u32;
        self.bodies.push(c.position, c.velocity, c.orientation, c.omega, mass, inertia, self.next_body_id);
        self.next_body_id += 1;
        for (s, o) in t.shape.spheres.iter().zip(&t.props.offsets) {
            let r = c.orientation * o;
            let mut x = c.position + r;
            self.config.domain.wrap(&mut x);
            let spec = ParticleSpec {
                position: x,
                velocity: c.velocity + c.omega.cross(&r),
                omega: c.omega,
                radius: s.radius,
                material: c.material,
            };
            self.particles.push_member(&spec, mass, self.next_id, b, *o);
            self.next_id += 1;
        }
        Ok(())
    }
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
