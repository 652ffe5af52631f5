//! Rigid bodies (clumps) as structure-of-arrays, and their velocity Verlet.
//!
//! A body's state is its centre of mass, velocity, orientation (a unit
//! quaternion, body frame to world) and angular momentum in the world
//! frame; its angular velocity is `ω = R·I⁻¹·Rᵀ·L` with the principal
//! moments `I`. A step is the same velocity Verlet as a sphere's: half
//! kick (`V += F·½dt/M`, `L += T·½dt`), drift (`X += V·dt`, and the
//! orientation advanced by the explicit midpoint rule on the rotation
//! group: `q½ = exp(ω(q, L)·½dt)·q`, `q' = exp(ω(q½, L)·dt)·q`), the
//! forces, the second half kick. Without a torque `L` is constant exactly
//! and the rotation's error is of second order in the step.
//!
//! The member spheres are ordinary particles of the contact loops; after
//! each drift they are placed from their body (`x = X + R·o`, `v = V + ω ×
//! R·o`, their ω the body's), and after each force evaluation their forces
//! and torques are summed into the body's in particle index order (so the
//! sums do not depend on the thread count).

use dem_contact::Vec3;
use nalgebra::UnitQuaternion;
use serde::{Deserialize, Serialize};

use crate::domain::Domain;
use crate::particles::{keep_only, Particles};

/// A particle that belongs to no body.
pub const NO_BODY: u32 = u32::MAX;

/// All bodies, one array per quantity (SI units).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Bodies {
    /// Centre of mass (m).
    pub position: Vec<Vec3>,
    /// Velocity of the centre of mass (m/s).
    pub velocity: Vec<Vec3>,
    /// Orientation, body frame to world.
    pub orientation: Vec<UnitQuaternion<f64>>,
    /// Angular momentum about the centre of mass, world frame (kg·m²/s).
    pub angular_momentum: Vec<Vec3>,
    /// Mass (kg).
    pub mass: Vec<f64>,
    /// Principal moments of inertia (kg·m²).
    pub inertia: Vec<Vec3>,
    /// Force of the last evaluation, gravity included (N).
    pub force: Vec<Vec3>,
    /// Torque about the centre of mass of the last evaluation (N·m).
    pub torque: Vec<Vec3>,
    /// Stable id, unique over the run.
    pub id: Vec<u64>,
}

impl Bodies {
    /// Number of bodies.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Angular velocity of body `b` (rad/s, world frame).
    pub fn omega(&self, b: usize) -> Vec3 {
        omega_of(&self.orientation[b], &self.inertia[b], &self.angular_momentum[b])
    }

    /// Kinetic energy of body `b`, translational plus rotational (J).
    pub fn kinetic_energy(&self, b: usize) -> f64 {
        let w = self.omega(b);
        0.5 * self.mass[b] * self.velocity[b].norm_squared() + 0.5 * w.dot(&self.angular_momentum[b])
    }

    /// Total angular momentum about the origin (orbital plus spin) (kg·m²/s).
    pub fn total_angular_momentum(&self) -> Vec3 {
        (0..self.len())
            .map(|b| self.position[b].cross(&self.velocity[b]) * self.mass[b] + self.angular_momentum[b])
            .sum()
    }

    #[allow(clippy::too_many_arguments)] // one argument per state array
    pub(crate) fn push(
        &mut self,
        x: Vec3,
        v: Vec3,
        q: UnitQuaternion<f64>,
        w: Vec3,
        mass: f64,
        inertia: Vec3,
        id: u64,
    ) {
        // L = R·I·Rᵀ·ω.
        let l = q * inertia.component_mul(&(q.inverse() * w));
        self.position.push(x);
        self.velocity.push(v);
        self.orientation.push(q);
        self.angular_momentum.push(l);
        self.mass.push(mass);
        self.inertia.push(inertia);
        self.force.push(Vec3::zeros());
        self.torque.push(Vec3::zeros());
        self.id.push(id);
    }

    pub(crate) fn truncate(&mut self, len: usize) {
        self.position.truncate(len);
        self.velocity.truncate(len);
        self.orientation.truncate(len);
        self.angular_momentum.truncate(len);
        self.mass.truncate(len);
        self.inertia.truncate(len);
        self.force.truncate(len);
        self.torque.truncate(len);
        self.id.truncate(len);
    }

    /// Keeps the bodies with `keep[b]`, in order; returns old → new index
    /// ([`NO_BODY`] for a removed body).
    pub(crate) fn retain(&mut self, keep: &[bool]) -> Vec<u32> {
        let mut map = vec![NO_BODY; keep.len()];
        let mut k = 0u32;
        for (b, &kb) in keep.iter().enumerate() {
            if kb {
                map[b] = k;
                k += 1;
            }
        }
        keep_only(&mut self.position, keep);
        keep_only(&mut self.velocity, keep);
        keep_only(&mut self.orientation, keep);
        keep_only(&mut self.angular_momentum, keep);
        keep_only(&mut self.mass, keep);
        keep_only(&mut self.inertia, keep);
        keep_only(&mut self.force, keep);
        keep_only(&mut self.torque, keep);
        keep_only(&mut self.id, keep);
        map
    }

    /// Half a kick of every body with the forces of the last evaluation.
    pub(crate) fn half_kick(&mut self, half_dt: f64) {
        for b in 0..self.len() {
            self.velocity[b] += self.force[b] * (half_dt / self.mass[b]);
            self.angular_momentum[b] += self.torque[b] * half_dt;
        }
    }

    /// The drift of every body: centre by its velocity (wrapped into a
    /// periodic domain), orientation by the midpoint rule.
    pub(crate) fn drift(&mut self, dt: f64, domain: &Domain) {
        for b in 0..self.len() {
            self.position[b] += self.velocity[b] * dt;
            domain.wrap(&mut self.position[b]);
            let (q, i, l) = (self.orientation[b], self.inertia[b], self.angular_momentum[b]);
            let half = UnitQuaternion::from_scaled_axis(omega_of(&q, &i, &l) * (0.5 * dt)) * q;
            let q1 = UnitQuaternion::from_scaled_axis(omega_of(&half, &i, &l) * dt) * q;
            self.orientation[b] = UnitQuaternion::new_normalize(q1.into_inner());
        }
    }

    /// Places every member particle from its body: position (wrapped),
    /// velocity and angular velocity. With `positions` false only the
    /// velocities (after a kick).
    pub(crate) fn place_members(&self, p: &mut Particles, domain: &Domain, positions: bool) {
        if self.is_empty() {
            return;
        }
        let omega: Vec<Vec3> = (0..self.len()).map(|b| self.omega(b)).collect();
        for i in 0..p.len() {
            let b = p.body[i];
            if b == NO_BODY {
                continue;
            }
            let b = b as usize;
            let r = self.orientation[b] * p.body_offset[i];
            if positions {
                let mut x = self.position[b] + r;
                domain.wrap(&mut x);
                p.position[i] = x;
            }
            p.velocity[i] = self.velocity[b] + omega[b].cross(&r);
            p.omega[i] = omega[b];
        }
    }

    /// Sums the members' forces and torques of the last evaluation into
    /// their bodies (particle index order). Each member's force holds its
    /// own gravity (`m·g` at its particle mass), replaced by the body's
    /// (`M·g` at the centre of mass, no torque).
    pub(crate) fn gather(&mut self, p: &Particles, gravity: Vec3) {
        if self.is_empty() {
            return;
        }
        for b in 0..self.len() {
            self.force[b] = gravity * self.mass[b];
            self.torque[b] = Vec3::zeros();
        }
        for i in 0..p.len() {
            let b = p.body[i];
            if b == NO_BODY {
                continue;
            }
            let b = b as usize;
            let f = p.force[i] - gravity * p.mass[i];
            let r = self.orientation[b] * p.body_offset[i];
            self.force[b] += f;
            self.torque[b] += r.cross(&f) + p.torque[i];
        }
    }
}

/// `ω = R·I⁻¹·Rᵀ·L`.
#[inline]
fn omega_of(q: &UnitQuaternion<f64>, inertia: &Vec3, l: &Vec3) -> Vec3 {
    q * (q.inverse() * l).component_div(inertia)
}
