//! Adding clumps to a simulation: registering shapes and inserting
//! clumps (the rigid bodies and their member particles).

use std::ops::Range;

use dem_contact::{ContactLaw, Vec3};

use crate::clumps::{Bodies, ClumpShape, ClumpSpec, ClumpTemplate, MassProperties};
use crate::error::EngineError;
use crate::particles::ParticleSpec;
use crate::simulation::Simulation;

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
