//! Storage of particle-wall contact histories and of the candidate lists
//! (planes and mesh triangles near each particle) built with the neighbour
//! list.
//!
//! Histories live in fixed chunks of particles (their size never depends
//! on the thread count), each chunk a list sorted by particle, so that the
//! parallel wall loop reads its chunk's old list and writes a new one
//! without sharing.

use dem_contact::{ContactHistory, Vec3};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::broad_phase::grid::Grid;
use crate::materials::PairMatrix;
use crate::particles::Particles;
use crate::walls::{closest_point_on_triangle, Plane, Wall, WallShape};

/// Particles per chunk of the wall loop.
pub(crate) const WALL_CHUNK: usize = 1024;

/// One particle-wall contact's history.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WallEntry {
    /// Particle index.
    pub particle: u32,
    /// Wall index.
    pub wall: u16,
    /// Feature key within the wall (0 for a plane).
    pub key: u32,
    /// History.
    #[serde(with = "crate::history_serde")]
    pub hist: ContactHistory,
}

/// All wall-contact histories, by chunk.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct WallContacts {
    /// Chunk c holds the entries of particles `c·WALL_CHUNK ..`, sorted.
    pub chunks: Vec<Vec<WallEntry>>,
}

impl WallContacts {
    /// Number of wall contacts.
    #[allow(clippy::len_without_is_empty)]
    pub fn len(&self) -> usize {
        self.chunks.iter().map(Vec::len).sum()
    }

    /// Renumbers particles after a permutation or removal: `new_of_old[o]`
    /// is the new index of old particle o, or `u32::MAX` if it was removed.
    pub(crate) fn remap(&mut self, new_of_old: &[u32], n_new: usize) {
        let mut all: Vec<WallEntry> = self
            .chunks
            .drain(..)
            .flatten()
            .filter_map(|mut e| {
                let n = new_of_old[e.particle as usize];
                (n != u32::MAX).then(|| {
                    e.particle = n;
                    e
                })
            })
            .collect();
        all.sort_by_key(|e| (e.particle, e.wall, e.key));
        self.chunks = vec![Vec::new(); n_new.div_ceil(WALL_CHUNK)];
        for e in all {
            self.chunks[e.particle as usize / WALL_CHUNK].push(e);
        }
    }

    /// Makes sure there is one chunk per `WALL_CHUNK` particles.
    pub(crate) fn fit(&mut self, n: usize) {
        self.chunks.resize(n.div_ceil(WALL_CHUNK), Vec::new());
    }
}

/// Candidate planes, found at neighbour-list rebuilds: the (particle,
/// plane wall) pairs whose distance lies within a skin behind the plane
/// and `radius + gap + skin` in front of it. Between rebuilds no particle
/// and no wall moves more than half a skin (the rebuild rule), so no
/// contact is missed; the wall loop then checks a few planes for the
/// particles near walls instead of every plane for every particle (the
/// 8 000-particle bed has 1 327 wall contacts a step; without the lists it
/// made 40 000 plane checks).
///
/// Sparse on purpose: no per-particle offsets, a few bytes per particle
/// near a wall and none for the others (the 64 000-particle bed's memory
/// budget is 400 bytes a particle).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PlaneCandidates {
    /// (particle, wall), sorted.
    pub pairs: Vec<(u32, u16)>,
    /// Particles at the build (0 before any build: a checkpoint from before
    /// the lists has none, and every plane is checked until the next
    /// build).
    pub particles: usize,
    /// Each plane wall's index and geometry at the build: a plane moved
    /// other than by its motion (through `Simulation::wall_mut`) makes the
    /// lists invalid, and every plane is then checked until the next build.
    pub built_for: Vec<(u16, Plane)>,
}

impl PlaneCandidates {
    /// Rebuilds the lists for walls at time `t`.
    pub(crate) fn rebuild(
        &mut self,
        particles: &Particles,
        walls: &[Wall],
        t: f64,
        matrix: &PairMatrix,
        skin: f64,
    ) {
        let planes: Vec<(u16, &Plane, Vec3, u16)> = walls
            .iter()
            .enumerate()
            .filter_map(|(w, wall)| match &wall.shape {
                WallShape::Plane(p) => Some((w as u16, p, wall.motion.displacement(t), wall.material)),
                WallShape::Mesh(_) => None,
            })
            .collect();
        self.pairs = (0..particles.len())
            .into_par_iter()
            .flat_map_iter(|i| {
                let x = particles.position[i];
                let reach = particles.radius[i] + skin;
                let mi = particles.material[i];
                planes.iter().filter_map(move |&(w, p, off, mw)| {
                    let d = p.distance(&x, &off);
                    (d > -skin && d < reach + matrix.gap(mi, mw)).then_some((i as u32, w))
                })
            })
            .collect();
        self.particles = particles.len();
        self.built_for = planes.iter().map(|&(w, p, _, _)| (w, *p)).collect();
    }

    /// Whether the lists hold for `n > 0` particles (the wall loop has
    /// nothing to do for none) and the walls `wall(0..count)`.
    pub(crate) fn valid_for<'w>(&self, count: usize, wall: impl Fn(usize) -> &'w Wall, n: usize) -> bool {
        let plane = |w: usize| match &wall(w).shape {
            WallShape::Plane(p) => Some(p),
            WallShape::Mesh(_) => None,
        };
        self.particles == n
            && self.built_for.iter().all(|&(w, p)| (w as usize) < count && plane(w as usize) == Some(&p))
            && (0..count).filter(|&w| plane(w).is_some()).count() == self.built_for.len()
    }

    /// The pairs of particles `lo..hi`.
    pub(crate) fn range(&self, lo: usize, hi: usize) -> &[(u32, u16)] {
        let a = self.pairs.partition_point(|e| (e.0 as usize) < lo);
        let b = self.pairs.partition_point(|e| (e.0 as usize) < hi);
        &self.pairs[a..b]
    }
}

/// Candidate mesh triangles of each particle, found at neighbour-list
/// rebuilds within `radius + gap + skin`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct MeshCandidates {
    /// `start[i]..start[i+1]` index `cand` for particle i.
    pub start: Vec<u32>,
    /// (wall, triangle), sorted.
    pub cand: Vec<(u16, u32)>,
}

impl MeshCandidates {
    /// Candidates of particle i.
    #[inline]
    pub fn of(&self, i: usize) -> &[(u16, u32)] {
        if self.start.len() <= i + 1 {
            return &[];
        }
        &self.cand[self.start[i] as usize..self.start[i + 1] as usize]
    }

    /// Rebuilds the lists for walls at time `t`.
    pub(crate) fn rebuild(
        &mut self,
        particles: &Particles,
        walls: &[Wall],
        t: f64,
        grid: &Grid,
        matrix: &PairMatrix,
        skin: f64,
    ) {
        let n = particles.len();
        let r_max = particles.radius.iter().copied().fold(0.0, f64::max);
        // Bin every triangle into the cells its inflated bounds overlap.
        let mut binned: Vec<(u32, u16, u32)> = Vec::new();
        for (w, wall) in walls.iter().enumerate() {
            let WallShape::Mesh(mesh) = &wall.shape else { continue };
            if !wall.motion.active(t) {
                continue;
            }
            let off = wall.motion.displacement(t);
            let reach = r_max + matrix.max_gap() + skin;
            for tri in 0..mesh.triangles.len() {
                let (lo, hi) = mesh.triangle_bounds(tri);
                let lo = lo + off - Vec3::repeat(reach);
                let hi = hi + off + Vec3::repeat(reach);
                let (a, b) = (grid.coords(&lo), grid.coords(&hi));
                for x in a[0]..=b[0] {
                    for y in a[1]..=b[1] {
                        for z in a[2]..=b[2] {
                            binned.push((grid.linear([x, y, z]) as u32, w as u16, tri as u32));
                        }
                    }
                }
            }
        }
        if binned.is_empty() {
            // No mesh: no per-particle rows at all (`of` returns none).
            self.start = Vec::new();
            self.cand.clear();
            return;
        }
        binned.sort_unstable();
        let cell_range = |c: u32| {
            let lo = binned.partition_point(|e| e.0 < c);
            let hi = binned.partition_point(|e| e.0 <= c);
            &binned[lo..hi]
        };
        let rows: Vec<Vec<(u16, u32)>> = (0..n)
            .into_par_iter()
            .map(|i| {
                let x = particles.position[i];
                let c = grid.linear(grid.coords(&x)) as u32;
                let mut row = Vec::new();
                for &(_, w, tri) in cell_range(c) {
                    let wall = &walls[w as usize];
                    let WallShape::Mesh(mesh) = &wall.shape else { unreachable!() };
                    let local = x - wall.motion.displacement(t);
                    let [a, b, cc] = mesh.corners(tri as usize);
                    let (p, _) = closest_point_on_triangle(&local, &a, &b, &cc);
                    let reach = particles.radius[i] + matrix.gap(particles.material[i], wall.material) + skin;
                    if (local - p).norm_squared() < reach * reach {
                        row.push((w, tri));
                    }
                }
                row
            })
            .collect();
        self.start.clear();
        self.start.push(0);
        self.cand.clear();
        for r in rows {
            self.cand.extend_from_slice(&r);
            self.start.push(self.cand.len() as u32);
        }
    }
}
