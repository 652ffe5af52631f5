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
    /// The body (clump) each particle belongs to, [`crate::NO_BODY`] for a
    /// free sphere; empty while the simulation holds no clump.
    #[serde(default)]
    pub body: Vec<u32>,
    /// Each member's centre in its body's frame (m); empty with `body`.
    #[serde(default)]
    pub body_offset: Vec<Vec3>,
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

    /// Makes room for `n` more particles, exactly (no growth slack).
    pub(crate) fn reserve_exact(&mut self, n: usize) {
        self.position.reserve_exact(n);
        self.velocity.reserve_exact(n);
        self.omega.reserve_exact(n);
        self.force.reserve_exact(n);
        self.torque.reserve_exact(n);
        self.radius.reserve_exact(n);
        self.mass.reserve_exact(n);
        self.material.reserve_exact(n);
        self.id.reserve_exact(n);
        if !self.body.is_empty() {
            self.body.reserve_exact(n);
            self.body_offset.reserve_exact(n);
        }
    }

    /// Drops every particle from index `len` on (a batch that failed).
    pub(crate) fn truncate(&mut self, len: usize) {
        self.position.truncate(len);
        self.velocity.truncate(len);
        self.omega.truncate(len);
        self.force.truncate(len);
        self.torque.truncate(len);
        self.radius.truncate(len);
        self.mass.truncate(len);
        self.material.truncate(len);
        self.id.truncate(len);
        if !self.body.is_empty() {
            self.body.truncate(len);
            self.body_offset.truncate(len);
        }
    }

    /// Whether any particle belongs to a body (the per-body arrays exist).
    pub fn has_bodies(&self) -> bool {
        !self.body.is_empty()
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
        if !self.body.is_empty() {
            self.body.push(crate::NO_BODY);
            self.body_offset.push(Vec3::zeros());
        }
    }

    /// Appends a member sphere of body `body` at body-frame offset `offset`.
    pub(crate) fn push_member(&mut self, p: &ParticleSpec, mass: f64, id: u64, body: u32, offset: Vec3) {
        self.push(p, mass, id);
        let n = self.len();
        self.body.resize(n, crate::NO_BODY);
        self.body_offset.resize(n, Vec3::zeros());
        self.body[n - 1] = body;
        self.body_offset[n - 1] = offset;
    }

    /// Reorders every array so that new index `k` holds old index `perm[k]`
    /// (a permutation of all indices), in place: each array follows the
    /// permutation's cycles, so no second copy of the particles is held.
    pub(crate) fn permute(&mut self, perm: &[u32]) {
        debug_assert_eq!(perm.len(), self.len());
        let mut done = vec![0u64; perm.len().div_ceil(64)];
        let mut apply = |v: &mut dyn FnMut(usize, Option<usize>)| {
            done.iter_mut().for_each(|w| *w = 0);
            for k in 0..perm.len() {
                if done[k / 64] >> (k % 64) & 1 == 1 {
                    continue;
                }
                // Gather along the cycle through k: slot j takes perm[j].
                let mut j = k;
                loop {
                    done[j / 64] |= 1 << (j % 64);
                    let src = perm[j] as usize;
                    if src == k {
                        v(j, None);
                        break;
                    }
                    v(j, Some(src));
                    j = src;
                }
            }
        };
        fn gather<T: Copy>(a: &mut [T]) -> impl FnMut(usize, Option<usize>) + '_ {
            let mut first = None;
            move |j, src| match src {
                Some(s) => {
                    if first.is_none() {
                        first = Some(a[j]);
                    }
                    a[j] = a[s];
                }
                None => {
                    if let Some(f) = first.take() {
                        a[j] = f;
                    }
                }
            }
        }
        apply(&mut gather(&mut self.position));
        apply(&mut gather(&mut self.velocity));
        apply(&mut gather(&mut self.omega));
        apply(&mut gather(&mut self.force));
        apply(&mut gather(&mut self.torque));
        apply(&mut gather(&mut self.radius));
        apply(&mut gather(&mut self.mass));
        apply(&mut gather(&mut self.material));
        apply(&mut gather(&mut self.id));
        if !self.body.is_empty() {
            apply(&mut gather(&mut self.body));
            apply(&mut gather(&mut self.body_offset));
        }
    }

    /// Keeps only particles for which `keep[i]` is true, in order.
    pub(crate) fn retain(&mut self, keep: &[bool]) {
        keep_only(&mut self.position, keep);
        keep_only(&mut self.velocity, keep);
        keep_only(&mut self.omega, keep);
        keep_only(&mut self.force, keep);
        keep_only(&mut self.torque, keep);
        keep_only(&mut self.radius, keep);
        keep_only(&mut self.mass, keep);
        keep_only(&mut self.material, keep);
        keep_only(&mut self.id, keep);
        if !self.body.is_empty() {
            keep_only(&mut self.body, keep);
            keep_only(&mut self.body_offset, keep);
        }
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

    /// Translational kinetic energy (J).
    pub fn translational_kinetic_energy(&self) -> f64 {
        (0..self.len()).map(|i| 0.5 * self.mass[i] * self.velocity[i].norm_squared()).sum()
    }

    /// Total linear momentum (kg·m/s).
    pub fn momentum(&self) -> Vec3 {
        (0..self.len()).map(|i| self.velocity[i] * self.mass[i]).sum()
    }
}

/// Keeps the entries `i` of `v` with `keep[i]`, in order.
pub(crate) fn keep_only<T: Copy>(v: &mut Vec<T>, keep: &[bool]) {
    let mut k = 0;
    v.retain(|_| {
        k += 1;
        keep[k - 1]
    });
}
