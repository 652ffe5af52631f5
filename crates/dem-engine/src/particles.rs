//! Particle state as structure-of-arrays: the layout of the hot loop.

use dem_contact::Vec3;
use serde::{Deserialize, Serialize};

/// All particles, one array per quantity (SI units).
///
/// Index order is an implementation detail: the engine re-sorts particles
/// by grid cell for cache locality. Use [`Particles::id`] to follow one.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Particles {
    /// Position (m).
    pub position: Vec<Vec3>,
    /// Velocity (m/s).
    pub velocity: Vec<Vec3>,
    /// Angular velocity (rad/s).
    pub omega: Vec<Vec3>,
    /// Force of the last evaluation (N).
    pub force: Vec<Vec3>,
    /// Torque of the last evaluation (N·m).
    pub torque: Vec<Vec3>,
    /// Radius (m).
    pub radius: Vec<f64>,
    /// Mass (kg).
    pub mass: Vec<f64>,
    /// Material index into the simulation's material table.
    pub material: Vec<u16>,
    /// Stable id, unique over the run.
    pub id: Vec<u64>,
}

/// One particle to add.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParticleSpec {
    /// Position (m).
    pub position: Vec3,
    /// Velocity (m/s).
    pub velocity: Vec3,
    /// Angular velocity (rad/s).
    pub omega: Vec3,
    /// Radius (m).
    pub radius: f64,
    /// Material index.
    pub material: u16,
}

impl ParticleSpec {
    /// A particle at rest.
    pub fn at_rest(position: Vec3, radius: f64, material: u16) -> Self {
        Self { position, velocity: Vec3::zeros(), omega: Vec3::zeros(), radius, material }
    }
}

impl Particles {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Moment of inertia of particle `i` (solid sphere, kg·m²).
    #[inline]
    pub fn inertia(&self, i: usize) -> f64 {
        0.4 * self.mass[i] * self.radius[i] * self.radius[i]
    }

    pub(crate) fn push(&mut self, p: &ParticleSpec, mass: f64, id: u64) {
        self.position.push(p.position);
        self.velocity.push(p.velocity);
        self.omega.push(p.omega);
        self.force.push(Vec3::zeros());
        self.torque.push(Vec3::zeros());
        self.radius.push(p.radius);
        self.mass.push(mass);
        self.material.push(p.material);
        self.id.push(id);
    }

    /// Reorders every array so that new index `k` holds old index `perm[k]`.
    pub(crate) fn permute(&mut self, perm: &[u32]) {
        fn apply<T: Copy>(v: &mut Vec<T>, perm: &[u32]) {
            let out: Vec<T> = perm.iter().map(|&k| v[k as usize]).collect();
            *v = out;
        }
        apply(&mut self.position, perm);
        apply(&mut self.velocity, perm);
        apply(&mut self.omega, perm);
        apply(&mut self.force, perm);
        apply(&mut self.torque, perm);
        apply(&mut self.radius, perm);
        apply(&mut self.mass, perm);
        apply(&mut self.material, perm);
        apply(&mut self.id, perm);
    }

    /// Keeps only particles for which `keep[i]` is true, in order.
    pub(crate) fn retain(&mut self, keep: &[bool]) {
        let perm: Vec<u32> = (0..self.len() as u32).filter(|&i| keep[i as usize]).collect();
        self.permute(&perm);
    }

    /// Total kinetic energy, translational plus rotational (J).
    pub fn kinetic_energy(&self) -> f64 {
        (0..self.len())
            .map(|i| {
                0.5 * self.mass[i] * self.velocity[i].norm_squared()
                    + 0.5 * self.inertia(i) * self.omega[i].norm_squared()
            })
            .sum()
    }

    /// Total linear momentum (kg·m/s).
    pub fn momentum(&self) -> Vec3 {
        (0..self.len()).map(|i| self.velocity[i] * self.mass[i]).sum()
    }
}
