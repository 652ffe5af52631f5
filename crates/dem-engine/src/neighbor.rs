//! Verlet neighbour list with a skin, holding each pair's contact history.
//!
//! The list is a half list in compressed rows: row i holds partners j > i
//! (current indices) within `r_i + r_j + gap + skin`. It is rebuilt only
//! when some particle (or wall) has moved more than half the skin since the
//! last build. On rebuild every pair's history moves to the new list,
//! matched by the particles' previous indices (negated when a re-sort swapped
//! the pair's order, since history vectors act on i).
//!
//! Pairs whose index span `j − i` is at most the block size are "near" and
//! are evaluated by the block-parallel loop; the rare others (periodic
//! wrap-around, stray particles) are "far" and are evaluated serially.

use std::collections::HashMap;

use dem_contact::{ContactHistory, Vec3};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::domain::Domain;
use crate::grid::Grid;
use crate::materials::PairMatrix;
use crate::particles::Particles;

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

/// The half neighbour list with histories.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct NeighborList {
    /// `start[i]..start[i+1]` are row i's near entries.
    pub start: Vec<u32>,
    /// Partner index of each near entry.
    pub partner: Vec<u32>,
    /// History of each near entry.
    #[serde(with = "crate::history_serde::vec")]
    pub hist: Vec<ContactHistory>,
    /// Far pairs.
    pub far: Vec<FarPair>,
    /// Block size of the parallel loop (a power of two).
    pub block: usize,
    /// Positions at the last build.
    pub reference: Vec<Vec3>,
}

/// What a build needs to know.
pub(crate) struct BuildInput<'a> {
    pub particles: &'a Particles,
    pub domain: &'a Domain,
    pub grid: &'a Grid,
    pub matrix: &'a PairMatrix,
    pub skin: f64,
    pub min_block: usize,
    /// New index → previous index, when particles were re-sorted or removed.
    pub previous_index: Option<&'a [u32]>,
}

impl NeighborList {
    /// Number of near entries plus far pairs.
    pub fn pair_count(&self) -> usize {
        self.partner.len() + self.far.len()
    }

    /// Builds a new list, carrying over histories from `self`.
    pub(crate) fn rebuild(&mut self, inp: &BuildInput<'_>) {
        let p = inp.particles;
        let n = p.len();
        let chunk = 512;
        // 1. Candidate partners of every particle, found through the grid:
        //    per chunk one flat list and the row lengths (no per-row
        //    allocations, which fragment the heap at every rebuild).
        let chunks: Vec<(Vec<u32>, Vec<u32>)> = (0..n.div_ceil(chunk))
            .into_par_iter()
            .map(|c| {
                let mut lens = Vec::with_capacity(chunk);
                let mut flat = Vec::with_capacity(chunk * 8);
                for i in c * chunk..((c + 1) * chunk).min(n) {
                    let row_start = flat.len();
                    let xi = p.position[i];
                    let ri = p.radius[i];
                    let mi = p.material[i];
                    let cc = inp.grid.coords(&xi);
                    inp.grid.for_each_neighbour_cell(cc, |cell| {
                        for &j in inp.grid.cell(cell) {
                            let ju = j as usize;
                            if ju <= i {
                                continue;
                            }
                            let cut = ri + p.radius[ju] + inp.matrix.gap(mi, p.material[ju]) + inp.skin;
                            if inp.domain.delta(&xi, &p.position[ju]).norm_squared() < cut * cut {
                                flat.push(j);
                            }
                        }
                    });
                    flat[row_start..].sort_unstable();
                    lens.push((flat.len() - row_start) as u32);
                }
                (lens, flat)
            })
            .collect();
        let mut rows: Vec<&[u32]> = Vec::with_capacity(n);
        for (lens, flat) in &chunks {
            let mut at = 0usize;
            for &l in lens {
                rows.push(&flat[at..at + l as usize]);
                at += l as usize;
            }
        }

        // 2. Block size: a power of two covering all but the widest spans.
        let mut spans: Vec<u32> =
            rows.iter().enumerate().flat_map(|(i, r)| r.iter().map(move |&j| j - i as u32)).collect();
        let block = if spans.is_empty() {
            inp.min_block
        } else {
            let q = ((spans.len() as f64) * 0.999) as usize;
            let q = q.min(spans.len() - 1);
            let (_, v, _) = spans.select_nth_unstable(q);
            (*v as usize).max(inp.min_block).next_power_of_two()
        };

        // 3. History transfer from the old list.
        let old = std::mem::take(self);
        let old_far: HashMap<(u32, u32), ContactHistory> =
            old.far.iter().map(|f| ((f.i, f.j), f.hist)).collect();
        let lookup = |a: u32, b: u32| -> ContactHistory {
            let (oa, ob) = match inp.previous_index {
                Some(prev) => (prev[a as usize], prev[b as usize]),
                None => (a, b),
            };
            let (lo, hi, flip) = if oa < ob { (oa, ob, false) } else { (ob, oa, true) };
            let mut h = None;
            if (lo as usize) + 1 < old.start.len() {
                let r = old.start[lo as usize] as usize..old.start[lo as usize + 1] as usize;
                if let Some(k) = old.partner[r.clone()].iter().position(|&x| x == hi) {
                    h = Some(old.hist[r.start + k]);
                }
            }
            if h.is_none() {
                h = old_far.get(&(lo, hi)).copied();
            }
            let mut h = h.unwrap_or_default();
            if flip {
                h.tangential = -h.tangential;
                h.rolling = -h.rolling;
            }
            h
        };

        let mut start = Vec::with_capacity(n + 1);
        let mut partner = Vec::new();
        let mut far_idx = Vec::new();
        start.push(0u32);
        for (i, r) in rows.iter().enumerate() {
            for &j in r.iter() {
                if (j as usize - i) <= block {
                    partner.push(j);
                } else {
                    far_idx.push((i as u32, j));
                }
            }
            start.push(partner.len() as u32);
        }
        let hist: Vec<ContactHistory> = (0..n)
            .into_par_iter()
            .flat_map_iter(|i| {
                let r = start[i] as usize..start[i + 1] as usize;
                let partner = &partner;
                let lookup = &lookup;
                r.map(move |k| lookup(i as u32, partner[k]))
            })
            .collect();
        let far = far_idx.iter().map(|&(i, j)| FarPair { i, j, hist: lookup(i, j) }).collect();
        drop(spans);
        let mut reference = old.reference;
        reference.clear();
        reference.extend_from_slice(&p.position);
        *self = NeighborList { start, partner, hist, far, block, reference };
    }
}
