//! The contact loops: particle pairs (block-parallel, deterministic) and
//! particle-wall contacts (chunk-parallel).
//!
//! # Determinism
//!
//! Particle i's force is a sum of pair forces; floating-point sums depend on
//! their order, so the order must not depend on the thread count. The pair
//! loop splits particles into blocks of `B` consecutive indices and a near
//! pair (i, j) has `i < j ≤ i + R·B` (`B` and the reach `R` are set at
//! neighbour-list builds from the data, never from the thread count), so
//! the task of block k writes only into blocks k ..= k + R. Blocks are
//! coloured k mod (R + 1); a task runs after every task of a lower colour
//! that writes into one of its blocks ([`block_order`]). No two running
//! tasks write the same particle, and every particle receives its
//! contributions in the order of the colours of the tasks that write it,
//! whatever the number of threads and the schedule. Far pairs follow
//! serially. Newton's third law holds exactly: j receives the negation of
//! the very number i receives.

use std::sync::{Mutex, MutexGuard};

use dem_contact::{ContactLaw, Vec3};

use super::kernel::{pair_kernel, Shared, Window};
use super::PairKernel;
use crate::broad_phase::neighbor::{BlockRows, NeighborList};

/// Adds all pair forces and torques into `force` and `torque`.
/// `contacts[k]` holds block k's interacting pairs of the previous call
/// (the schedule's estimate of its work) and is updated with this call's.
pub(crate) fn pair_forces<L: ContactLaw>(
    law: &L,
    kernel: PairKernel,
    s: &Shared<'_>,
    nl: &mut NeighborList,
    force: &mut [Vec3],
    torque: &mut [Vec3],
    contacts: &mut Vec<u32>,
) {
    let n = force.len();
    if n == 0 {
        return;
    }
    let b = nl.block;
    let nb = nl.blocks.len();
    debug_assert_eq!(nb, n.div_ceil(b));
    // Block k writes into windows k ..= k + reach (`ws`, fewer at the end):
    // partner j of row r lies in window (j − base) / b.
    let reach = nl.reach;
    let shift = b.trailing_zeros();
    let run_block = |k: usize, blk: &mut BlockRows, ws: &mut [MutexGuard<'_, Window<'_>>]| -> u32 {
        let base = k * b;
        let rows = blk.start.len() - 1;
        let mut touching = 0u32;
        for r in 0..rows {
            let i = base + r;
            for e in blk.start[r] as usize..blk.start[r + 1] as usize {
                let j = blk.partner(i, e);
                if let Some(o) = pair_kernel(law, s, i, j, &mut blk.slot(e)) {
                    ws[0].force[r] += o.f;
                    ws[0].torque[r] += o.ti;
                    let jr = j - base;
                    let w = &mut ws[jr >> shift];
                    w.force[jr & (b - 1)] -= o.f;
                    w.torque[jr & (b - 1)] += o.tj;
                    touching += 1;
                }
            }
        }
        touching
    };
    contacts.resize(nb, 0);
    let priority: Vec<u64> = nl
        .blocks
        .iter()
        .zip(contacts.iter())
        .map(|(rows, &c)| rows.offset.len() as u64 + CONTACT_WEIGHT * u64::from(c))
        .collect();
    let windows: Vec<Mutex<Window<'_>>> = force
        .chunks_mut(b)
        .zip(torque.chunks_mut(b))
        .map(|(force, torque)| Mutex::new(Window { force, torque }))
        .collect();
    let tasks: Vec<(usize, &mut BlockRows)> = nl.blocks.iter_mut().enumerate().collect();
    let workers = rayon::current_num_threads();
    let x4 = kernel.four_lane(law);
    let counted = work_queue::run_graph(tasks, &priority, &block_order(nb, reach), workers, |(k, rows)| {
        // Never contended: the order of `block_order` keeps tasks that
        // share a window apart; the locks only prove it to the compiler.
        let mut ws: Vec<_> =
            windows[k..(k + reach + 1).min(nb)].iter().map(|w| w.lock().expect("pair-loop window")).collect();
        match x4 {
            #[cfg(target_arch = "x86_64")]
            #[allow(unsafe_code)]
            // SAFETY: `four_lane` returns a law only where the CPU has
            // AVX2, the one requirement of `run_block_avx2`.
            Some(law) => {
                let inputs = super::x4::BlockInputs { law, s, base: k * b, shift };
                unsafe { super::x4::run_block_avx2(&inputs, rows, &mut ws) }
            }
            _ => run_block(k, rows, &mut ws),
        }
    });
    drop(windows);
    contacts.copy_from_slice(&counted);
    for fp in nl.far.iter_mut() {
        let (i, j) = (fp.i as usize, fp.j as usize);
        if let Some(o) = pair_kernel(law, s, i, j, &mut fp.hist) {
            force[i] += o.f;
            force[j] -= o.f;
            torque[i] += o.ti;
            torque[j] += o.tj;
        }
    }
}

/// How many neighbour entries a contact is worth in the schedule's
/// estimate of a block's work (a contact is evaluated by the law; a
/// neighbour out of reach costs a distance check): 8.
const CONTACT_WEIGHT: u64 = 8;

/// The pair loop's order of blocks, as the tasks each one unlocks: block
/// k (colour k mod (R + 1)) writes into blocks k ..= k + R, so it shares
/// particles with the blocks within R of it, and of any two such tasks the
/// one of lower colour runs first. With R = 1 that is the even-then-odd
/// order of a two-phase loop; without its barrier an odd block starts as
/// soon as its two even neighbours are done, and the threads take ready
/// blocks heaviest first ([`work_queue::run_graph`]). Blocks differ in
/// work: on the 8 000 bed the bottom block took 1.8 times as long as the
/// top full one while their neighbour entries were within 4 % of each
/// other. Traced there (2 threads, share of the pair loop's
/// time the threads were busy): two phases with a barrier, 8 blocks, 86 %;
/// this order, 8 blocks (R = 1) 90-92 %, 16 blocks (R = 2) 94-97 %, 32 blocks
/// (R = 4) 96 %.
fn block_order(nb: usize, reach: usize) -> Vec<Vec<usize>> {
    let c = reach + 1;
    (0..nb)
        .map(|k| {
            (k.saturating_sub(reach)..(k + reach + 1).min(nb))
                .filter(|&d| d % c > k % c && d.abs_diff(k) <= reach)
                .collect()
        })
        .collect()
}
