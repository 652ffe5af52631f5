//! The velocity Verlet's per-particle work: the half kicks and the drift.
//!
//! A step is: first half kick and drift (`v += f·½dt/m`, `x += v·dt`, with
//! the forces reset to gravity for the contact loops), the contact loops,
//! the second half kick with the new forces. The second half kick of one
//! step and the first half kick of the next use the same forces, so inside
//! [`crate::Simulation::run`] the wall pass, which kicks each chunk once its
//! forces are complete, also starts the next step on that chunk
//! ([`start_chunk`]): one pass over the particles a step instead of two.
//! Both ways run the very same operations on each particle, in the same
//! order, so they give the same bits.

use dem_contact::Vec3;

use crate::domain::Domain;
use crate::region::Region;

/// What the first pass of a step found.
#[derive(Debug, Default, Clone, Copy, PartialEq)]
pub(crate) struct PassSummary {
    /// Lowest index of a non-finite particle.
    pub bad: Option<usize>,
    /// Particles that left the domain or entered a removal region.
    pub leaving: usize,
    /// Largest squared displacement since the last build.
    pub max_disp2: f64,
}

impl PassSummary {
    /// The summary of two chunks (in any order: the same result).
    pub fn merge(a: Self, b: Self) -> Self {
        let bad = match (a.bad, b.bad) {
            (Some(x), Some(y)) => Some(x.min(y)),
            (x, None) => x,
            (None, y) => y,
        };
        Self { bad, leaving: a.leaving + b.leaving, max_disp2: a.max_disp2.max(b.max_disp2) }
    }
}

/// The inputs of a step's first pass that are the same for every particle.
pub(crate) struct StartStep<'a> {
    pub dt: f64,
    pub gravity: Vec3,
    pub domain: &'a Domain,
    pub regions: &'a [Region],
    /// Positions at the last neighbour-list build, or empty when there is
    /// none for these particles (the displacement is then not measured).
    pub reference: &'a [[f32; 3]],
}

/// The particles `base ..` of one chunk, as the first pass changes them.
pub(crate) struct ChunkState<'a> {
    pub vel: &'a mut [Vec3],
    pub omega: &'a mut [Vec3],
    pub pos: &'a mut [Vec3],
    pub force: &'a mut [Vec3],
    pub torque: &'a mut [Vec3],
    pub mass: &'a [f64],
    pub radius: &'a [f64],
}

/// A step's first pass over one chunk of particles starting at index
/// `base`: the first half kick with the forces of the last evaluation,
/// the reset of forces to gravity and torques to zero for this step's
/// contact loops, the drift, the periodic wrap, and the bookkeeping that
/// decides whether the neighbour list holds (finiteness, leaving the
/// domain, displacement since the last build).
#[inline]
pub(crate) fn start_chunk(s: &StartStep<'_>, base: usize, c: ChunkState<'_>) -> PassSummary {
    let ChunkState { vel: v, omega: w, pos: x, force: f, torque: t, mass: m, radius: r } = c;
    let mut out = PassSummary::default();
    for k in 0..v.len() {
        half_kick(&mut v[k], &mut w[k], &f[k], &t[k], m[k], r[k], 0.5 * s.dt);
        f[k] = s.gravity * m[k];
        t[k] = Vec3::zeros();
        x[k] += v[k] * s.dt;
        s.domain.wrap(&mut x[k]);
        account(s, base + k, &x[k], &v[k], &w[k], &mut out);
    }
    out
}

/// The first pass's bookkeeping for particle `i` after its drift:
/// finiteness, leaving the domain, displacement since the last build.
#[inline(always)]
pub(crate) fn account(s: &StartStep<'_>, i: usize, x: &Vec3, v: &Vec3, w: &Vec3, out: &mut PassSummary) {
    if out.bad.is_none() && !(finite(x) && finite(v) && finite(w)) {
        out.bad = Some(i);
    }
    if !s.domain.contains(x) || s.regions.iter().any(|g| g.contains(x)) {
        out.leaving += 1;
    }
    if !s.reference.is_empty() {
        let r = crate::broad_phase::neighbor::to_f64(&s.reference[i]);
        out.max_disp2 = out.max_disp2.max(s.domain.delta(x, &r).norm_squared());
    }
}

/// Half a velocity Verlet kick of a sphere: `v += f·(½dt/m)`,
/// `ω += τ·(½dt/I)` with `I = 0.4·m·r²` (both kicks of a step use it).
#[inline(always)]
pub(crate) fn half_kick(v: &mut Vec3, w: &mut Vec3, f: &Vec3, t: &Vec3, m: f64, r: f64, half_dt: f64) {
    *v += f * (half_dt / m);
    *w += t * (half_dt / (0.4 * m * r * r));
}

/// Whether every component is finite.
#[inline]
pub(crate) fn finite(v: &Vec3) -> bool {
    v.x.is_finite() && v.y.is_finite() && v.z.is_finite()
}
