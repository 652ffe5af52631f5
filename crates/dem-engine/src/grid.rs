//! Uniform grid (cell list) over the domain, the first stage of the broad phase.

use dem_contact::Vec3;

use crate::domain::Domain;
use crate::error::EngineError;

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
    /// Axes from slowest to fastest varying in the cell number.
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
        let mut order = [0usize, 1, 2];
        // Slowest first: non-periodic before periodic, then more cells first.
        order.sort_by_key(|&k| (domain.periodic[k], std::cmp::Reverse(dims[k]), k));
        Ok(Self {
            dims,
            width,
            order,
            cell_start: vec![],
            sorted: vec![],
            origin: domain.min,
            periodic: domain.periodic,
        })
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
        // raise glibc's mmap threshold: `docs/benchmarks.md`, session 20).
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
