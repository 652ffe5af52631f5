//! Uniform grid (cell list) over the domain, the first stage of the broad phase.

use dem_contact::Vec3;

use crate::domain::Domain;
use crate::error::EngineError;

/// How much longer (in cells spanned by the particles) an axis must be
/// than the default slowest one for [`Grid::adapt_order`] to make it the
/// slowest: 1.25. Within that the default stays, so a bed about as deep
/// as it is wide keeps its order.
const ADAPT_RATIO: f64 = 1.25;

/// The order of [`Grid::new`], from the cells per axis alone: slowest
/// first, non-periodic before periodic, then more cells first.
fn default_order(dims: [usize; 3], periodic: [bool; 3]) -> [usize; 3] {
    let mut order = [0usize, 1, 2];
    order.sort_by_key(|&k| (periodic[k], std::cmp::Reverse(dims[k]), k));
    order
}

/// Particles binned into cubic-ish cells at least `cell_size` wide.
///
/// Cells are numbered with the periodic axes varying fastest and the
/// longest remaining axis slowest, so that sorting particles by cell keeps
/// neighbours close in index (small index span between the two particles
/// of a pair, which the engine's deterministic parallel loop relies on).
#[derive(Debug, Clone)]
pub struct Grid {
    /// Cells per axis.
    pub dims: [usize; 3],
    /// Cell widths per axis (m).
    pub width: [f64; 3],
    /// Axes from slowest to fastest varying in the cell number: periodic
    /// axes fastest, then by cells per axis, unless
    /// [`Grid::adapt_order`] chose otherwise at the last re-sort.
    pub order: [usize; 3],
    /// `cell_start[c]..cell_start[c+1]` indexes `sorted` for cell c.
    pub cell_start: Vec<u32>,
    /// Particle indices sorted by cell.
    pub sorted: Vec<u32>,
    origin: [f64; 3],
    periodic: [bool; 3],
}

impl Grid {
    /// Lays out cells of at least `cell_size` over the domain.
    pub fn new(domain: &Domain, cell_size: f64) -> Result<Self, EngineError> {
        let mut dims = [1usize; 3];
        let mut width = [0.0; 3];
        for k in 0..3 {
            let l = domain.length(k);
            let n = ((l / cell_size).floor() as usize).clamp(1, 1 << 10);
            if domain.periodic[k] && n < 3 {
                return Err(EngineError::config(
                    format!("domain.periodic[{k}]"),
                    format!(
                        "a periodic axis must be at least 3 interaction ranges long: length {l:e} m, range {cell_size:e} m"
                    ),
                ));
            }
            dims[k] = n;
            width[k] = l / n as f64;
        }
        Ok(Self {
            dims,
            width,
            order: default_order(dims, domain.periodic),
            cell_start: vec![],
            sorted: vec![],
            origin: domain.min,
            periodic: domain.periodic,
        })
    }

    /// Chooses the order of the axes for a re-sort from where the
    /// particles are, so that pairs stay close in index: a pair's index
    /// span is about the particles of one layer of cells across the
    /// slowest axis, so that axis should be the one the particles span
    /// the most cells of. The default order (by the domain's cells per
    /// axis) stays unless a non-periodic axis spans at least 1.25 times
    /// the cells the particles span along the default's slowest axis; that
    /// axis then varies slowest, the other two by the same rule (periodic
    /// fastest). Depends on the positions only (not on the order before),
    /// so a restored run chooses as the uninterrupted one. On a collapsed
    /// heap in the 50 mm slice (4 000 particles, 0.25 m long and 0.1 m high
    /// in a domain 0.29 m high) the default (height slowest) gave pair
    /// spans of 2 048 indices, and the run went only 1.55 times as fast on
    /// two threads as on one; along the length the spans are half that and
    /// the pair loop goes 1.90 times as fast (`docs/explanations/collapse-fidelity.md`).
    pub fn adapt_order(&mut self, positions: &[Vec3]) {
        self.order = default_order(self.dims, self.periodic);
        if positions.is_empty() {
            return;
        }
        let mut lo = [usize::MAX; 3];
        let mut hi = [0usize; 3];
        for x in positions {
            let c = self.coords(x);
            for k in 0..3 {
                lo[k] = lo[k].min(c[k]);
                hi[k] = hi[k].max(c[k]);
            }
        }
        let spans: [usize; 3] = std::array::from_fn(|k| hi[k] - lo[k] + 1);
        let slow = self.order[0];
        let best = (0..3).filter(|&k| !self.periodic[k]).max_by_key(|&k| (spans[k], std::cmp::Reverse(k)));
        if let Some(best) = best {
            if best != slow && spans[best] as f64 >= ADAPT_RATIO * spans[slow] as f64 {
                let mut order = [0usize, 1, 2];
                order.sort_by_key(|&k| {
                    (
                        k != best,
                        self.periodic[k],
                        std::cmp::Reverse(spans[k]),
                        std::cmp::Reverse(self.dims[k]),
                        k,
                    )
                });
                self.order = order;
            }
        }
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.dims[0] * self.dims[1] * self.dims[2]
    }

    /// Whether the grid has no cells (never: at least one).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Cell coordinates of a position, clamped into the grid.
    #[inline]
    pub fn coords(&self, x: &Vec3) -> [usize; 3] {
        let mut c = [0usize; 3];
        for k in 0..3 {
            let f = ((x[k] - self.origin[k]) / self.width[k]).floor();
            c[k] = if f < 0.0 { 0 } else { (f as usize).min(self.dims[k] - 1) };
        }
        c
    }

    /// Linear cell number of cell coordinates.
    #[inline]
    pub fn linear(&self, c: [usize; 3]) -> usize {
        let [s, m, f] = self.order;
        (c[s] * self.dims[m] + c[m]) * self.dims[f] + c[f]
    }

    /// Bins the positions (a counting sort, stable in particle index).
    pub fn bin(&mut self, positions: &[Vec3]) {
        // No scratch: each particle's cell is computed twice (counting, then
        // placing) rather than kept in a list that would be freed here, and
        // the placing pass runs backwards through `cell_start` so that no
        // copy of it is needed either (large blocks freed at each rebuild
        // raise glibc's mmap threshold: `docs/benchmarks.md`).
        let n_cells = self.len();
        let mut start = std::mem::take(&mut self.cell_start);
        let mut sorted = std::mem::take(&mut self.sorted);
        let cell = |x: &Vec3| self.linear(self.coords(x));
        start.clear();
        start.resize(n_cells + 1, 0);
        for x in positions {
            start[cell(x) + 1] += 1;
        }
        for c in 0..n_cells {
            start[c + 1] += start[c];
        }
        // Now start[c + 1] is where cell c ends; filling each cell from its
        // end, the particles in descending index, leaves it holding where
        // cell c begins and each cell in ascending index (stable).
        sorted.clear();
        sorted.resize(positions.len(), 0);
        for (i, x) in positions.iter().enumerate().rev() {
            let c = cell(x);
            start[c + 1] -= 1;
            sorted[start[c + 1] as usize] = i as u32;
        }
        start.copy_within(1.., 0);
        start[n_cells] = positions.len() as u32;
        self.cell_start = start;
        self.sorted = sorted;
    }

    /// Calls `f(cell)` for the cell at `c` and its neighbours (up to 27,
    /// wrapped on periodic axes, clipped on the others), each once.
    #[inline]
    pub fn for_each_neighbour_cell(&self, c: [usize; 3], mut f: impl FnMut(usize)) {
        let mut range = [[0isize; 3]; 3];
        let mut count = [0usize; 3];
        for k in 0..3 {
            let n = self.dims[k] as isize;
            let ck = c[k] as isize;
            let mut m = 0;
            for d in -1..=1 {
                let mut v = ck + d;
                if self.periodic[k] {
                    v = v.rem_euclid(n);
                } else if v < 0 || v >= n {
                    continue;
                }
                range[k][m] = v;
                m += 1;
            }
            count[k] = m;
        }
        for a in 0..count[0] {
            for b in 0..count[1] {
                for d in 0..count[2] {
                    let cc = [range[0][a] as usize, range[1][b] as usize, range[2][d] as usize];
                    f(self.linear(cc));
                }
            }
        }
    }

    /// Particle indices in cell `cell`.
    #[inline]
    pub fn cell(&self, cell: usize) -> &[u32] {
        &self.sorted[self.cell_start[cell] as usize..self.cell_start[cell + 1] as usize]
    }
}
