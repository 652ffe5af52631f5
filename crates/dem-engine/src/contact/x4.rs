//! One block of the pair loop with the standard law evaluated four
//! contacts at a time ([`dem_contact::ContactsX4`]), on CPUs with AVX2.
//!
//! The block's rows are scanned in the scalar loop's order; each pair in
//! reach joins a batch of four, and a full batch is evaluated at once and
//! then added into the forces and torques in the order its pairs were
//! found. Every pair's force is computed with the scalar kernel's
//! operations in its order ([`super::kernel::contact_kernel`]) and the
//! sums receive the same numbers in the same order, so the results are
//! the scalar loop's bit for bit (tests `four_lane_pair_loop_keeps_every_bit`
//! and the benchmark's state hash). A batch may span rows: a pair's force
//! depends only on the state at the start of the step and its own history.

use std::sync::MutexGuard;

use dem_contact::lanes::{F4, V4};
use dem_contact::{ContactsX4, HertzMindlinJkr, Vec3};

use super::kernel::{in_reach, Shared, Window};
use crate::broad_phase::neighbor::{to_f64, BlockRows, HistorySlot, PairState};

/// Pairs in reach waiting for a batch.
#[derive(Default)]
struct Pending {
    len: usize,
    /// Local row (i − base).
    row: [usize; 4],
    j: [usize; 4],
    /// Neighbour entry.
    e: [usize; 4],
    d: [[f64; 3]; 4],
    dist2: [f64; 4],
}

/// What a block's evaluation reads besides its rows and windows.
pub(crate) struct BlockInputs<'a> {
    pub law: &'a HertzMindlinJkr,
    pub s: &'a Shared<'a>,
    /// The block's first particle.
    pub base: usize,
    /// log₂ of the block size.
    pub shift: u32,
}

/// Runs the block's pairs (as `forces::pair_forces`'s scalar block does)
/// and returns how many interact.
#[inline(always)]
pub(crate) fn run_block_x4(
    b: &BlockInputs<'_>,
    blk: &mut BlockRows,
    ws: &mut [MutexGuard<'_, Window<'_>>],
) -> u32 {
    let (s, base) = (b.s, b.base);
    let rows = blk.start.len() - 1;
    let mut touching = 0u32;
    let mut p = Pending::default();
    for r in 0..rows {
        let i = base + r;
        let (ri, mi) = (s.radius[i], s.material[i]);
        for e in blk.start[r] as usize..blk.start[r + 1] as usize {
            let j = blk.partner(i, e);
            let d = s.domain.delta(&s.pos[i], &s.pos[j]);
            let dist2 = d.norm_squared();
            if !in_reach(s, (ri, mi), (s.radius[j], s.material[j]), dist2) {
                let mut slot = blk.slot(e);
                if !slot.is_clear() {
                    slot.clear();
                }
                continue;
            }
            let l = p.len;
            (p.row[l], p.j[l], p.e[l], p.d[l], p.dist2[l]) = (r, j, e, d.into(), dist2);
            p.len += 1;
            if p.len == 4 {
                touching += flush(b, blk, &mut p, ws);
            }
        }
    }
    if p.len > 0 {
        touching += flush(b, blk, &mut p, ws);
    }
    touching
}

/// Four lanes gathered by index.
#[inline(always)]
fn f4(x: impl Fn(usize) -> f64) -> F4 {
    F4(std::array::from_fn(x))
}

/// Four vectors gathered by index.
#[inline(always)]
fn v4(x: impl Fn(usize) -> Vec3) -> V4 {
    V4::from_lanes(std::array::from_fn(|l| x(l).into()))
}

/// Evaluates the pending pairs (lanes past `p.len` are filled with lane 0
/// and dropped), stores their histories and adds their forces in order.
#[inline(always)]
fn flush(
    b: &BlockInputs<'_>,
    blk: &mut BlockRows,
    p: &mut Pending,
    ws: &mut [MutexGuard<'_, Window<'_>>],
) -> u32 {
    let (s, base, shift) = (b.s, b.base, b.shift);
    let n = p.len;
    p.len = 0;
    for l in n..4 {
        (p.row[l], p.j[l], p.e[l], p.d[l], p.dist2[l]) = (p.row[0], p.j[0], p.e[0], p.d[0], p.dist2[0]);
    }
    let i: [usize; 4] = p.row.map(|r| base + r);
    let j = p.j;
    let ri = f4(|l| s.radius[i[l]]);
    let rj = f4(|l| s.radius[j[l]]);
    // contact_kernel's geometry, lane by lane.
    let dist = F4(p.dist2).sqrt();
    let normal = V4::from_lanes(p.d) / dist;
    let delta = ri + rj - dist;
    let half = F4::splat(0.5);
    let (ai, aj) = (ri - half * delta, rj - half * delta);
    let vi = v4(|l| s.vel[i[l]]);
    let vj = v4(|l| s.vel[j[l]]);
    let wi = v4(|l| s.omega[i[l]]);
    let wj = v4(|l| s.omega[j[l]]);
    let v_rel = vi - vj - (wi * ai + wj * aj).cross(normal);
    let states: [PairState; 4] = p.e.map(|e| blk.state[e]);
    let c = ContactsX4 {
        pair: std::array::from_fn(|l| s.matrix.get(s.material[i[l]], s.material[j[l]])),
        overlap: delta,
        normal,
        radius_i: ri,
        radius_j: rj,
        mass_i: f4(|l| s.mass[i[l]]),
        mass_j: f4(|l| s.mass[j[l]]),
        v_rel,
        omega_rel: wi - wj,
        tangential: V4::from_lanes(states.map(|st| to_f64(&st.tangential).into())),
        contact_radius: F4(states.map(|st| st.contact_radius)),
        flags: states.map(|st| st.flags),
    };
    let out = b.law.evaluate_x4(&c, s.dt);
    // ContactForces::force (no extra force) and the tangential moments.
    let f = normal * out.normal_total + out.tangential + V4::zero();
    let m = normal.cross(f);
    let ti = out.torque_i - m * ai;
    let tj = out.torque_j - m * aj;
    let size = 1usize << shift;
    let mut touching = 0;
    for l in 0..n {
        let e = p.e[l];
        if !out.interacting.get(l) {
            blk.slot(e).clear();
            continue;
        }
        let sp = out.spring.lane(l);
        blk.state[e] = PairState {
            tangential: [sp[0] as f32, sp[1] as f32, sp[2] as f32],
            flags: out.flags[l],
            contact_radius: out.contact_radius.0[l],
        };
        let fl = Vec3::from(f.lane(l));
        let r = p.row[l];
        ws[0].force[r] += fl;
        ws[0].torque[r] += Vec3::from(ti.lane(l));
        let jr = j[l] - base;
        let w = &mut ws[jr >> shift];
        w.force[jr & (size - 1)] -= fl;
        w.torque[jr & (size - 1)] += Vec3::from(tj.lane(l));
        touching += 1;
    }
    touching
}

/// [`run_block_x4`] compiled for AVX2 (four lanes per instruction).
///
/// # Safety
///
/// The CPU must support AVX2 (`is_x86_feature_detected!("avx2")`).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
pub(crate) fn run_block_avx2(
    b: &BlockInputs<'_>,
    blk: &mut BlockRows,
    ws: &mut [MutexGuard<'_, Window<'_>>],
) -> u32 {
    run_block_x4(b, blk, ws)
}
