//! Verlet neighbour list with a skin, holding each pair's contact state.
//!
//! # Layout
//!
//! Particles are split into blocks of `block` consecutive indices, the
//! blocks of the deterministic parallel pair loop (`contact/pass.rs`). Each block
//! owns its rows: row i holds the partners j > i (current indices) with
//! `j − i ≤ reach · block` within `r_i + r_j + gap + skin`, sorted, each with a
//! compact [`PairState`] (24 bytes) and, only when the contact law says it
//! needs them ([`dem_contact::ContactLaw::history_needs`]), a rolling spring
//! and a largest overlap. Pairs of wider span (periodic wrap-around, stray
//! particles) are "far": one list with full histories, evaluated serially.
//!
//! # Rebuilds
//!
//! The list is rebuilt when some particle (or wall) has moved more than half
//! the skin since the last build. Two kinds:
//!
//! * **in place** — no particle was re-sorted or removed since the last
//!   build, so indices and the block size are unchanged: each block rebuilds
//!   its own rows from the grid and carries its own states over (a pair's
//!   state lives in the block of its lower index). Blocks are replaced one
//!   at a time, so a rebuild needs memory for a few blocks, not a second
//!   list. A near pair stays near and a far pair far.
//! * **full** — after a re-sort or a removal: every pair's state is found
//!   through the particles' previous indices in the old list (its vectors
//!   negated when the re-sort swapped the pair's order, since they act on
//!   i), and the block size and reach are chosen again from the pair
//!   spans. Both lists
//!   exist meanwhile, so the engine re-sorts only when locality has decayed
//!   (`SimConfig::sort_every`).
//!
//! Stored states are `f32` vectors and `f64` scalars: the tangential and
//! rolling springs keep seven significant digits between steps (each
//! step's arithmetic is `f64`); the contact radius stays `f64` because the
//! tangential law rescales the spring by the ratio of the new radius to the
//! stored one, and a rounded denominator would bias that ratio the same way
//! at every step.

use std::cell::RefCell;

use dem_contact::{ContactHistory, HistoryNeeds, Vec3};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::broad_phase::grid::Grid;
use crate::domain::Domain;
use crate::materials::PairMatrix;
use crate::particles::Particles;

/// Largest block of the parallel loop (partners are stored as 16-bit
/// offsets); pairs of wider span are far.
pub const MAX_BLOCK: usize = 1 << 16;

/// The state of one near pair between steps (24 bytes): the parts of a
/// [`ContactHistory`] that every law stack keeps.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PairState {
    /// Tangential spring force on i (N).
    pub tangential: [f32; 3],
    /// Flag bits ([`ContactHistory::flags`]).
    pub flags: u32,
    /// Contact radius at the previous step (m).
    pub contact_radius: f64,
}

#[inline]
fn to_f32(v: &Vec3) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

#[inline]
pub(crate) fn to_f64(v: &[f32; 3]) -> Vec3 {
    Vec3::new(v[0] as f64, v[1] as f64, v[2] as f64)
}

/// The history the laws see, from a stored state and its optional parts.
#[inline]
fn unpack(s: &PairState, rolling: Option<&[f32; 3]>, max_overlap: Option<f64>) -> ContactHistory {
    ContactHistory {
        tangential: to_f64(&s.tangential),
        rolling: rolling.map_or(Vec3::zeros(), to_f64),
        contact_radius: s.contact_radius,
        max_overlap: max_overlap.unwrap_or(0.0),
        flags: s.flags,
    }
}

/// The stored state of a history (its optional parts go separately).
#[inline]
fn pack(h: &ContactHistory) -> PairState {
    PairState { tangential: to_f32(&h.tangential), flags: h.flags, contact_radius: h.contact_radius }
}

/// A near pair's stored state, borrowed from its block for one evaluation.
pub(crate) struct PackedSlot<'a> {
    pub state: &'a mut PairState,
    pub rolling: Option<&'a mut [f32; 3]>,
    pub max_overlap: Option<&'a mut f64>,
}

/// Where the contact loop reads and writes a pair's history.
pub(crate) trait HistorySlot {
    /// Whether the stored history is the default (no contact).
    fn is_clear(&self) -> bool;
    /// Forgets the history.
    fn clear(&mut self);
    /// The history as the laws see it.
    fn load(&self) -> ContactHistory;
    /// Stores what the laws left.
    fn store(&mut self, h: &ContactHistory);
}

impl HistorySlot for ContactHistory {
    #[inline]
    fn is_clear(&self) -> bool {
        *self == ContactHistory::default()
    }
    #[inline]
    fn clear(&mut self) {
        *self = ContactHistory::default();
    }
    #[inline]
    fn load(&self) -> ContactHistory {
        *self
    }
    #[inline]
    fn store(&mut self, h: &ContactHistory) {
        *self = *h;
    }
}

impl HistorySlot for PackedSlot<'_> {
    #[inline]
    fn is_clear(&self) -> bool {
        *self.state == PairState::default()
            && self.rolling.as_ref().is_none_or(|r| **r == [0.0; 3])
            && self.max_overlap.as_ref().is_none_or(|m| **m == 0.0)
    }
    #[inline]
    fn clear(&mut self) {
        *self.state = PairState::default();
        if let Some(r) = self.rolling.as_mut() {
            **r = [0.0; 3];
        }
        if let Some(m) = self.max_overlap.as_mut() {
            **m = 0.0;
        }
    }
    #[inline]
    fn load(&self) -> ContactHistory {
        unpack(self.state, self.rolling.as_deref(), self.max_overlap.as_deref().copied())
    }
    #[inline]
    fn store(&mut self, h: &ContactHistory) {
        debug_assert!(
            self.rolling.is_some() || h.rolling == Vec3::zeros(),
            "a law wrote a rolling spring but its history_needs() did not ask for one"
        );
        debug_assert!(
            self.max_overlap.is_some() || h.max_overlap == 0.0,
            "a law wrote a largest overlap but its history_needs() did not ask for one"
        );
        *self.state = pack(h);
        if let Some(r) = self.rolling.as_mut() {
            **r = to_f32(&h.rolling);
        }
        if let Some(m) = self.max_overlap.as_mut() {
            **m = h.max_overlap;
        }
    }
}

/// The rows of one block of particles.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct BlockRows {
    /// `start[r]..start[r+1]` are the entries of the block's r-th particle.
    pub start: Vec<u32>,
    /// Partner of each entry as `j − i − 1` (spans are at most the block
    /// size, at most [`MAX_BLOCK`]).
    pub offset: Vec<u16>,
    /// State of each entry.
    pub state: Vec<PairState>,
    /// Rolling spring of each entry; empty unless the law needs it.
    pub rolling: Vec<[f32; 3]>,
    /// Largest overlap of each entry; empty unless the law needs it.
    pub max_overlap: Vec<f64>,
}

impl BlockRows {
    /// Entry `e`'s slot.
    #[inline]
    pub(crate) fn slot(&mut self, e: usize) -> PackedSlot<'_> {
        PackedSlot {
            state: &mut self.state[e],
            rolling: self.rolling.get_mut(e),
            max_overlap: self.max_overlap.get_mut(e),
        }
    }

    /// The history of entry `e`.
    fn history(&self, e: usize) -> ContactHistory {
        unpack(&self.state[e], self.rolling.get(e), self.max_overlap.get(e).copied())
    }

    /// Partner of entry `e` in the row of particle `i`.
    #[inline]
    pub(crate) fn partner(&self, i: usize, e: usize) -> usize {
        i + self.offset[e] as usize + 1
    }

    /// Entry of partner `j` in local row `r` (particle `i`), if any.
    fn find(&self, r: usize, i: usize, j: u32) -> Option<usize> {
        let lo = *self.start.get(r)? as usize;
        let hi = *self.start.get(r + 1)? as usize;
        let off = (j as usize).checked_sub(i + 1).and_then(|o| u16::try_from(o).ok())?;
        self.offset[lo..hi].binary_search(&off).ok().map(|k| lo + k)
    }

    fn push(&mut self, i: usize, j: u32, h: &ContactHistory, needs: HistoryNeeds) {
        self.offset.push((j as usize - i - 1) as u16);
        self.push_state(h, needs);
    }

    fn push_state(&mut self, h: &ContactHistory, needs: HistoryNeeds) {
        self.state.push(pack(h));
        if needs.rolling {
            self.rolling.push(to_f32(&h.rolling));
        }
        if needs.max_overlap {
            self.max_overlap.push(h.max_overlap);
        }
    }

    fn clear(&mut self) {
        self.start.clear();
        self.offset.clear();
        self.state.clear();
        self.rolling.clear();
        self.max_overlap.clear();
    }

    /// Copies `from` into `self`, reusing `self`'s buffers: a block that
    /// grew gets exactly the room it needs, one that shrank a lot is
    /// trimmed.
    fn assign(&mut self, from: &BlockRows) {
        fn copy<T: Copy>(to: &mut Vec<T>, from: &[T]) {
            to.clear();
            to.reserve_exact(from.len());
            to.extend_from_slice(from);
            if to.capacity() > from.len() + from.len() / 4 + 64 {
                to.shrink_to_fit();
            }
        }
        copy(&mut self.start, &from.start);
        copy(&mut self.offset, &from.offset);
        copy(&mut self.state, &from.state);
        copy(&mut self.rolling, &from.rolling);
        copy(&mut self.max_overlap, &from.max_overlap);
    }
}

thread_local! {
    /// Each thread's scratch for building one block's rows (the candidate
    /// partners of one particle and the block's new rows), kept for the
    /// thread's life and never freed. Made and freed at each build (as
    /// rayon's `map_init` would), a block-sized scratch is a freed mmapped
    /// block, which raises glibc's mmap threshold above the blocks' own
    /// size; the blocks then come from heaps that keep what they free (this
    /// scratch, the re-sort's maps and a full rebuild's old blocks, freed,
    /// cost 50 B a particle of peak RSS on the 64 000 Hertz bed:
    /// `docs/benchmarks.md`). The price is one block's rows a
    /// thread.
    static BUILD_SCRATCH: RefCell<(Vec<u32>, BlockRows)> = RefCell::new((Vec::with_capacity(32), BlockRows::default()));
}

/// A pair outside the block window, evaluated serially.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FarPair {
    /// Lower index.
    pub i: u32,
    /// Higher index.
    pub j: u32,
    /// History.
    #[serde(with = "crate::history_serde")]
    pub hist: ContactHistory,
}

/// The half neighbour list with contact states.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct NeighborList {
    /// Block b holds the rows of particles `b·block ..`.
    pub blocks: Vec<BlockRows>,
    /// Far pairs, sorted by (i, j).
    pub far: Vec<FarPair>,
    /// Block size of the parallel loop (a power of two).
    pub block: usize,
    /// How many blocks beyond its own a near pair may reach: a near pair
    /// has `j − i ≤ reach · block` (1, 2 or 4; `reach · block` is at most
    /// `MAX_BLOCK`, 65 536). 1 in checkpoints written before it was recorded.
    #[serde(default = "one")]
    pub reach: usize,
    /// Particles at the last build.
    pub particles: usize,
    /// Which optional history parts are stored.
    #[serde(with = "needs_serde")]
    pub needs: HistoryNeeds,
    /// Far pairs right after the last full build.
    pub far_after_full: usize,
    /// Positions at the last build, rounded to `f32`.
    pub reference: Vec<[f32; 3]>,
    /// Largest distance between a position at the last build and its
    /// rounded reference (m): the displacement test adds it, so rounding
    /// never hides a move.
    pub reference_error: f64,
}

fn one() -> usize {
    1
}

mod needs_serde {
    use dem_contact::HistoryNeeds;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(n: &HistoryNeeds, s: S) -> Result<S::Ok, S::Error> {
        (n.rolling, n.max_overlap).serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<HistoryNeeds, D::Error> {
        let (rolling, max_overlap) = <(bool, bool)>::deserialize(d)?;
        Ok(HistoryNeeds { rolling, max_overlap })
    }
}

/// What a build needs to know.
pub(crate) struct BuildInput<'a> {
    pub particles: &'a Particles,
    pub domain: &'a Domain,
    pub grid: &'a Grid,
    pub matrix: &'a PairMatrix,
    pub skin: f64,
    pub min_block: usize,
    pub needs: HistoryNeeds,
    /// Previous index → new index (`u32::MAX` for a removed particle),
    /// when particles were re-sorted or removed.
    pub new_of_old: Option<&'a [u32]>,
}

/// Sorted partners j > i of particle i within the list cut-off.
fn candidates(inp: &BuildInput<'_>, i: usize, out: &mut Vec<u32>) {
    let p = inp.particles;
    out.clear();
    let xi = p.position[i];
    let ri = p.radius[i];
    let mi = p.material[i];
    // Two spheres of one clump never interact.
    let bi = p.body.get(i).copied().unwrap_or(crate::NO_BODY);
    inp.grid.for_each_neighbour_cell(inp.grid.coords(&xi), |cell| {
        for &j in inp.grid.cell(cell) {
            let ju = j as usize;
            if ju <= i || (bi != crate::NO_BODY && p.body[ju] == bi) {
                continue;
            }
            let cut = ri + p.radius[ju] + inp.matrix.gap(mi, p.material[ju]) + inp.skin;
            if inp.domain.delta(&xi, &p.position[ju]).norm_squared() < cut * cut {
                out.push(j);
            }
        }
    });
    out.sort_unstable();
}

impl NeighborList {
    /// Number of near entries plus far pairs.
    pub fn pair_count(&self) -> usize {
        self.blocks.iter().map(|b| b.offset.len()).sum::<usize>() + self.far.len()
    }

    /// The build's reference positions when they are those of `n`
    /// particles, otherwise none (no build yet for these particles).
    pub(crate) fn reference_for(&self, n: usize) -> &[[f32; 3]] {
        if self.reference.len() == n {
            &self.reference
        } else {
            &[]
        }
    }

    /// Every listed pair (i < j), near ones by block and row, then far ones.
    pub fn pairs(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.histories().map(|(i, j, _)| (i, j))
    }

    /// Every listed pair (i < j) with its history as the laws see it.
    pub fn histories(&self) -> impl Iterator<Item = (usize, usize, ContactHistory)> + '_ {
        let b = self.block;
        let near = self.blocks.iter().enumerate().flat_map(move |(k, blk)| {
            (0..blk.start.len().saturating_sub(1)).flat_map(move |r| {
                let i = k * b + r;
                (blk.start[r] as usize..blk.start[r + 1] as usize)
                    .map(move |e| (i, blk.partner(i, e), blk.history(e)))
            })
        });
        near.chain(self.far.iter().map(|f| (f.i as usize, f.j as usize, f.hist)))
    }

    /// Whether far pairs have grown enough since the last full build that a
    /// re-sort is worth it: more than twice as many as right after it, plus
    /// 1 % of all pairs. Far pairs run on one thread: at 1 % of the pair
    /// work, Amdahl's law caps two threads at 1.98× (not measured); a
    /// re-sort costs a full rebuild.
    pub fn locality_decayed(&self) -> bool {
        self.far.len() > 2 * self.far_after_full + self.pair_count() / 100
    }

    /// Builds a new list, carrying over states from `self`.
    pub(crate) fn rebuild(&mut self, inp: &BuildInput<'_>) {
        let n = inp.particles.len();
        let in_place = inp.new_of_old.is_none()
            && self.particles == n
            && self.block > 0
            && self.reach > 0
            && self.needs == inp.needs
            && self.blocks.len() == n.div_ceil(self.block);
        let mut reference = std::mem::take(&mut self.reference);
        if in_place {
            self.rebuild_in_place(inp);
        } else {
            self.rebuild_full(inp);
        }
        reference.clear();
        reference.extend(inp.particles.position.iter().map(to_f32));
        self.reference_error = inp
            .particles
            .position
            .iter()
            .zip(&reference)
            .map(|(x, r)| (x - to_f64(r)).norm())
            .fold(0.0, f64::max);
        self.reference = reference;
    }

    fn rebuild_in_place(&mut self, inp: &BuildInput<'_>) {
        let n = inp.particles.len();
        let b = self.block;
        let span = self.reach * b;
        let needs = self.needs;
        let far_new: Vec<Vec<(u32, u32)>> = self
            .blocks
            .par_iter_mut()
            .enumerate()
            .map(|(k, blk)| {
                BUILD_SCRATCH.with_borrow_mut(|(cand, scratch)| {
                    let mut far = Vec::new();
                    let rows = ((k + 1) * b).min(n) - k * b;
                    scratch.clear();
                    scratch.start.push(0);
                    for r in 0..rows {
                        let i = k * b + r;
                        candidates(inp, i, cand);
                        for &j in cand.iter() {
                            if j as usize - i <= span {
                                let h = blk.find(r, i, j).map(|e| blk.history(e)).unwrap_or_default();
                                scratch.push(i, j, &h, needs);
                            } else {
                                far.push((i as u32, j));
                            }
                        }
                        scratch.start.push(scratch.offset.len() as u32);
                    }
                    blk.assign(scratch);
                    far
                })
            })
            .collect();
        let old_far = std::mem::take(&mut self.far);
        let find_far = |i: u32, j: u32| -> ContactHistory {
            old_far.binary_search_by_key(&(i, j), |f| (f.i, f.j)).map(|k| old_far[k].hist).unwrap_or_default()
        };
        self.far =
            far_new.into_iter().flatten().map(|(i, j)| FarPair { i, j, hist: find_far(i, j) }).collect();
    }

    fn rebuild_full(&mut self, inp: &BuildInput<'_>) {
        let n = inp.particles.len();
        let needs = inp.needs;
        // 1. Block size: a power of two covering all but the widest 0.1 % of
        //    spans, from a count of spans per power of two (no list kept; the
        //    price is a second pass over the grid, at full rebuilds only).
        let counts: [u64; 33] = (0..n)
            .into_par_iter()
            .fold(
                || (Vec::with_capacity(32), [0u64; 33]),
                |(mut cand, mut c), i| {
                    candidates(inp, i, &mut cand);
                    for &j in &cand {
                        let span = j as usize - i;
                        c[(usize::BITS - (span - 1).leading_zeros()) as usize] += 1;
                    }
                    (cand, c)
                },
            )
            .map(|(_, c)| c)
            .reduce(|| [0u64; 33], |a, b| std::array::from_fn(|k| a[k] + b[k]));
        let total: u64 = counts.iter().sum();
        let min_block = inp.min_block.next_power_of_two();
        let cover = if total == 0 {
            min_block
        } else {
            let keep = total - total / 1000;
            let mut acc = 0u64;
            let mut bits = 0usize;
            for (k, &c) in counts.iter().enumerate() {
                acc += c;
                bits = k;
                if acc >= keep {
                    break;
                }
            }
            (1usize << bits).max(min_block)
        }
        .min(MAX_BLOCK);
        let (block, reach) = split_cover(cover, n, min_block);

        // 2. The old list's live states, keyed by new indices and bucketed
        //    by the new lower index. Each old block is emptied once read and
        //    its buffers hold a new block's rows in step 3: no block is
        //    freed (see `BUILD_SCRATCH`), and the carried states are only
        //    the live contacts, a fraction of the pairs.
        let bucket = min_block.min(block);
        let mut buckets: Vec<Carried> = (0..n.div_ceil(bucket)).map(|_| Carried::default()).collect();
        let old = std::mem::take(self);
        let map = |o: usize| -> Option<u32> {
            match inp.new_of_old {
                Some(m) => m.get(o).copied().filter(|&x| x != u32::MAX),
                None => (o < n).then_some(o as u32),
            }
        };
        let mut carry = |oi: usize, oj: usize, h: ContactHistory| {
            if let (Some(a), Some(b)) = (map(oi), map(oj)) {
                let (lo, hi, h) = if a < b { (a, b, h) } else { (b, a, flipped(h)) };
                buckets[lo as usize / bucket].push(lo, hi, &h, needs);
            }
        };
        let old_block = old.block;
        let mut blocks = old.blocks;
        for (k, blk) in blocks.iter_mut().enumerate() {
            for r in 0..blk.start.len().saturating_sub(1) {
                for e in blk.start[r] as usize..blk.start[r + 1] as usize {
                    let h = blk.history(e);
                    if !h.is_clear() {
                        let i = k * old_block + r;
                        carry(i, blk.partner(i, e), h);
                    }
                }
            }
            blk.clear();
        }
        for f in old.far {
            if !f.hist.is_clear() {
                carry(f.i as usize, f.j as usize, f.hist);
            }
        }
        buckets.par_iter_mut().for_each(Carried::sort);

        // 3. New rows, each block consuming its buckets, into the old
        //    blocks' buffers (fresh ones only when there are more blocks).
        let per = block / bucket;
        blocks.resize_with(buckets.len().div_ceil(per), BlockRows::default);
        let far_new: Vec<Vec<FarPair>> = buckets
            .par_chunks_mut(per)
            .zip(blocks.par_iter_mut())
            .enumerate()
            .map(|(k, (mine, exact))| {
                BUILD_SCRATCH.with_borrow_mut(|(cand, new)| {
                    let mine: Vec<Carried> = mine.iter_mut().map(std::mem::take).collect();
                    let mut far = Vec::new();
                    let rows = ((k + 1) * block).min(n) - k * block;
                    new.clear();
                    new.start.push(0);
                    for r in 0..rows {
                        let i = k * block + r;
                        candidates(inp, i, cand);
                        let from = &mine[r / bucket];
                        for &j in cand.iter() {
                            let h = from.find(i as u32, j).unwrap_or_default();
                            if j as usize - i <= cover {
                                new.push(i, j, &h, needs);
                            } else {
                                far.push(FarPair { i: i as u32, j, hist: h });
                            }
                        }
                        new.start.push(new.offset.len() as u32);
                    }
                    drop(mine);
                    exact.assign(new);
                    far
                })
            })
            .collect();
        let far: Vec<FarPair> = far_new.into_iter().flatten().collect();
        let far_after_full = far.len();
        *self = NeighborList {
            blocks,
            far,
            block,
            reach,
            particles: n,
            needs,
            far_after_full,
            reference: Vec::new(),
            reference_error: 0.0,
        };
    }
}

/// Splits the pairs' index span `cover` (a power of two, at least
/// `min_block`) into a block size and a reach, `block · reach = cover`:
/// the smallest reach among 1, 2 and 4 that gives at least
/// [`TARGET_BLOCKS`] blocks, with blocks no smaller than `min_block`.
/// Depends on the data only, never on the thread count.
fn split_cover(cover: usize, n: usize, min_block: usize) -> (usize, usize) {
    let mut reach = 1;
    while reach < 4 && n.div_ceil(cover / reach) < TARGET_BLOCKS && cover / (2 * reach) >= min_block {
        reach *= 2;
    }
    (cover / reach, reach)
}

/// How many blocks the pair loop should have at least, so that two or
/// more threads can share its tasks evenly: 16. On the 8 000 particle bed
/// (pair spans up to 1 024 indices) one block of 1 024 per reach gave
/// 8 blocks and its two threads were busy 90-92 % of the pair loop's time,
/// blocks of 512 reaching two blocks 94-97 %, blocks of 256 reaching four
/// 96 % (traced).
pub const TARGET_BLOCKS: usize = 16;

/// A history with its vectors negated: the same contact seen from j.
fn flipped(mut h: ContactHistory) -> ContactHistory {
    h.tangential = -h.tangential;
    h.rolling = -h.rolling;
    h
}

/// States carried through a full rebuild for pairs whose new lower index
/// falls in one bucket, sorted by (lower, higher) index.
#[derive(Debug, Default)]
struct Carried {
    key: Vec<(u32, u32)>,
    rows: BlockRows,
}

impl Carried {
    fn push(&mut self, lo: u32, hi: u32, h: &ContactHistory, needs: HistoryNeeds) {
        self.key.push((lo, hi));
        self.rows.push_state(h, needs);
    }

    fn sort(&mut self) {
        let mut order: Vec<u32> = (0..self.key.len() as u32).collect();
        order.sort_unstable_by_key(|&k| self.key[k as usize]);
        let r = &self.rows;
        let rows = BlockRows {
            start: Vec::new(),
            offset: Vec::new(),
            state: order.iter().map(|&k| r.state[k as usize]).collect(),
            rolling: if r.rolling.is_empty() {
                Vec::new()
            } else {
                order.iter().map(|&k| r.rolling[k as usize]).collect()
            },
            max_overlap: if r.max_overlap.is_empty() {
                Vec::new()
            } else {
                order.iter().map(|&k| r.max_overlap[k as usize]).collect()
            },
        };
        self.key = order.iter().map(|&k| self.key[k as usize]).collect();
        self.rows = rows;
    }

    fn find(&self, lo: u32, hi: u32) -> Option<ContactHistory> {
        self.key.binary_search(&(lo, hi)).ok().map(|e| self.rows.history(e))
    }
}
