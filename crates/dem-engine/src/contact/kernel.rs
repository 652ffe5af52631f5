//! One contact of the pair and mirror loops: the partner's geometry and
//! motion into the law, the law's forces out as a force on i and torques
//! on i and j ([`contact_kernel`]). The four-lane kernel (`x4.rs`)
//! performs the same operations in the same order.

use dem_contact::{evaluate, ContactGeometry, ContactKinematics, ContactLaw, Vec3};

use crate::broad_phase::neighbor::HistorySlot;
use crate::domain::Domain;
use crate::materials::PairMatrix;

/// Read-only inputs of the contact loops.
pub(crate) struct Shared<'a> {
    pub pos: &'a [Vec3],
    /// Velocities (read by the pair loop; the wall pass reads its own,
    /// see [`crate::walls::pass::wall_forces`]).
    pub vel: &'a [Vec3],
    /// Angular velocities (as `vel`).
    pub omega: &'a [Vec3],
    pub radius: &'a [f64],
    pub mass: &'a [f64],
    pub material: &'a [u16],
    pub matrix: &'a PairMatrix,
    pub domain: &'a Domain,
    pub dt: f64,
}

/// Result of one interacting pair: force on i, torques on i and j.
pub(crate) struct PairOut {
    pub f: Vec3,
    pub ti: Vec3,
    pub tj: Vec3,
}

/// The partner of particle i in a contact: a particle, or a particle's
/// mirror image ([`super::mirror`]).
pub(crate) struct Other {
    /// `x_i − x_partner` (nearest periodic image).
    pub d: Vec3,
    pub radius: f64,
    pub mass: f64,
    pub material: u16,
}

#[inline(always)]
pub(crate) fn pair_kernel<L: ContactLaw, H: HistorySlot>(
    law: &L,
    s: &Shared<'_>,
    i: usize,
    j: usize,
    slot: &mut H,
) -> Option<PairOut> {
    let other = Other {
        d: s.domain.delta(&s.pos[i], &s.pos[j]),
        radius: s.radius[j],
        mass: s.mass[j],
        material: s.material[j],
    };
    contact_kernel(law, s, i, other, || (s.vel[j], s.omega[j]), slot)
}

/// Whether partners of these radii and materials at squared distance
/// `dist2` interact: within their radii and the law's gap, and apart.
#[inline(always)]
pub(crate) fn in_reach(s: &Shared<'_>, (ri, mi): (f64, u16), (rj, mj): (f64, u16), dist2: f64) -> bool {
    let cut = ri + rj + s.matrix.gap(mi, mj);
    // Written as the complement so that a NaN distance counts as in reach
    // (and fails the finiteness checks downstream), as it always did.
    !(dist2 >= cut * cut || dist2 == 0.0)
}

/// The contact of particle i with `o`, whose velocity and angular
/// velocity `motion` gives (read only when they touch).
#[inline(always)]
pub(crate) fn contact_kernel<L: ContactLaw, H: HistorySlot>(
    law: &L,
    s: &Shared<'_>,
    i: usize,
    o: Other,
    motion: impl FnOnce() -> (Vec3, Vec3),
    slot: &mut H,
) -> Option<PairOut> {
    let d = o.d;
    let (ri, rj) = (s.radius[i], o.radius);
    let (mi, mj) = (s.material[i], o.material);
    let dist2 = d.norm_squared();
    if !in_reach(s, (ri, mi), (rj, mj), dist2) {
        // Most neighbours are not in contact: write only when there is
        // history to forget (saves dirtying a cache line per pair).
        if !slot.is_clear() {
            slot.clear();
        }
        return None;
    }
    let (vel_j, omega_j) = motion();
    let dist = dist2.sqrt();
    let n = d / dist;
    let delta = ri + rj - dist;
    let (ai, aj) = (ri - 0.5 * delta, rj - 0.5 * delta);
    let v_rel = s.vel[i] - vel_j - (s.omega[i] * ai + omega_j * aj).cross(&n);
    let g = ContactGeometry::new(delta, n, ri, rj, s.mass[i], o.mass);
    let k = ContactKinematics { v_rel, omega_rel: s.omega[i] - omega_j };
    let mut h = slot.load();
    let out = evaluate(law, s.matrix.get(mi, mj), g, k, s.dt, &mut h);
    if !out.interacting {
        slot.clear();
        return None;
    }
    slot.store(&h);
    let f = out.force(&n);
    let c = n.cross(&f);
    Some(PairOut { f, ti: out.torque_i - c * ai, tj: out.torque_j - c * aj })
}

/// The force and torque rows of one block, written by the pair loop's
/// tasks of that block and of the `reach` blocks before it.
pub(crate) struct Window<'a> {
    pub force: &'a mut [Vec3],
    pub torque: &'a mut [Vec3],
}
