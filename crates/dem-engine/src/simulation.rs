//! The simulation: particles, walls and a contact law, stepped in time.

use std::ops::Range;

use dem_contact::{rayleigh_time_step, ContactLaw, HertzMindlinJkr, PairCoefficients, Vec3};
use rayon::prelude::*;

use crate::broad_phase::grid::Grid;
use crate::broad_phase::neighbor::{BuildInput, NeighborList};
use crate::clumps::{Bodies, ClumpTemplate, NO_BODY};
use crate::config::SimConfig;
use crate::contact::kernel::Shared;
use crate::contact::mirror::MirrorPairs;
use crate::contact::pass::pair_forces;
use crate::contact::PairKernel;
use crate::counters::{Counters, PhaseTimes};
use crate::error::EngineError;
use crate::integrate::{account, start_chunk, ChunkState, PassSummary, StartStep};
use crate::materials::{MaterialTable, PairMatrix};
use crate::particles::{ParticleSpec, Particles};
use crate::walls::contacts::{MeshCandidates, PlaneCandidates, WallContacts};
use crate::walls::pass::{wall_forces, Motion, WallNow};
use crate::walls::{Wall, WallLoad};

/// Particles per chunk of the integrator's passes (fixed: results never
/// depend on it, but it bounds the work per task).
const PASS_CHUNK: usize = 2048;

/// The grid's cell size: two of the largest radii, the widest attraction
/// gap and the Verlet skin (at least 1 nm).
fn cell_size_for(r_max: f64, max_gap: f64, skin: f64) -> f64 {
    (2.0 * r_max + max_gap + skin).max(1e-9)
}

/// The inputs of a step's first pass over `n` particles.
fn start_step<'a>(config: &'a SimConfig, dt: f64, neighbors: &'a NeighborList, n: usize) -> StartStep<'a> {
    StartStep {
        dt,
        gravity: config.gravity,
        domain: &config.domain,
        regions: &config.removal_regions,
        reference: neighbors.reference_for(n),
    }
}

/// A DEM simulation with contact law `L`.
///
/// Build it with [`Simulation::new`], add particles and walls, then call
/// [`Simulation::step`] or [`Simulation::run`]. The first step validates
/// everything (time step, overlaps, domain) and builds the neighbour list.
pub struct Simulation<L: ContactLaw = HertzMindlinJkr> {
    pub(crate) config: SimConfig,
    pub(crate) law: L,
    pub(crate) table: MaterialTable,
    pub(crate) matrix: PairMatrix,
    pub(crate) particles: Particles,
    pub(crate) walls: Vec<Wall>,
    pub(crate) time: f64,
    pub(crate) step: u64,
    pub(crate) dt: f64,
    pub(crate) next_id: u64,
    pub(crate) neighbors: NeighborList,
    pub(crate) wall_hist: WallContacts,
    /// Pairs of a particle and a mirror image, with a symmetry plane.
    pub(crate) mirror: MirrorPairs,
    pub(crate) mesh_cand: MeshCandidates,
    pub(crate) plane_cand: PlaneCandidates,
    pub(crate) wall_disp_at_build: Vec<Vec3>,
    pub(crate) wall_loads: Vec<WallLoad>,
    /// Contacts of each pair-loop block at the last force evaluation: the
    /// parallel schedule's estimate of each block's work (not state: a
    /// restored run starts from zeros and computes the same bits).
    pub(crate) block_contacts: Vec<u32>,
    /// Old index → new index at the last re-sort or removal (`u32::MAX`
    /// for a removed particle); a buffer kept between rebuilds, not state.
    pub(crate) new_of_old: Vec<u32>,
    pub(crate) rebuilds: u64,
    pub(crate) removed: u64,
    pub(crate) prepared: bool,
    /// Particles with an id below this have been through a step: their
    /// overlaps are the dynamics' own (a settled cohesive bed overlaps more
    /// than `max_initial_overlap`), so a later `prepare` (after a wall or
    /// particles are added mid-run) checks only pairs with a newer particle.
    pub(crate) checked_ids: u64,
    /// The user changed particles: rebuild the neighbour list before the
    /// next force evaluation (but keep the forces already computed).
    pub(crate) dirty: bool,
    pub(crate) grid: Option<Grid>,
    pub(crate) skin: f64,
    /// Radius the pair gaps were computed for, and the grid's cell size:
    /// fixed at `prepare` so that a restart reproduces them.
    pub(crate) gap_radius: f64,
    pub(crate) cell_size: f64,
    /// Inside [`Simulation::run`], the next step already begun by the last
    /// wall pass (its first half kick and drift done): what its first pass
    /// found. `None` whenever a caller can see the state.
    pub(crate) begun: Option<PassSummary>,
    /// Time per phase, when enabled ([`Simulation::enable_counters`]).
    pub(crate) counters: Counters,
    /// The pair loop's kernel (not state: every kernel gives the same bits).
    pub(crate) kernel: PairKernel,
    /// The clumps' rigid bodies (empty without clumps).
    pub(crate) bodies: Bodies,
    /// Registered clump shapes (not state: only insertion reads them).
    pub(crate) clump_shapes: Vec<ClumpTemplate>,
    pub(crate) next_body_id: u64,
}

impl<L: ContactLaw> Simulation<L> {
    /// A simulation with no particles and no walls.
    pub fn new(config: SimConfig, law: L, table: MaterialTable) -> Result<Self, EngineError> {
        config.validate()?;
        let matrix = table.build()?;
        Ok(Self {
            config,
            law,
            table,
            matrix,
            particles: Particles::default(),
            walls: Vec::new(),
            time: 0.0,
            step: 0,
            dt: 0.0,
            next_id: 0,
            neighbors: NeighborList::default(),
            wall_hist: WallContacts::default(),
            mirror: MirrorPairs::default(),
            mesh_cand: MeshCandidates::default(),
            plane_cand: PlaneCandidates::default(),
            wall_disp_at_build: Vec::new(),
            wall_loads: Vec::new(),
            block_contacts: Vec::new(),
            kernel: PairKernel::default(),
            new_of_old: Vec::new(),
            rebuilds: 0,
            removed: 0,
            prepared: false,
            checked_ids: 0,
            dirty: false,
            grid: None,
            skin: 0.0,
            gap_radius: 0.0,
            cell_size: 0.0,
            begun: None,
            counters: Counters::default(),
            bodies: Bodies::default(),
            clump_shapes: Vec::new(),
            next_body_id: 0,
        })
    }

    /// Adds particles; returns their ids. Mass comes from the material's density.
    /// On a bad particle nothing is added and the error names its index.
    pub fn add_particles(&mut self, specs: &[ParticleSpec]) -> Result<Vec<u64>, EngineError> {
        Ok(self.extend_particles(specs.iter().copied())?.collect())
    }

    /// Adds particles one at a time from an iterator (for example
    /// [`Lattice::sites`](crate::insertion::Lattice::sites)); returns their
    /// ids, which are consecutive. Mass comes from the material's density.
    /// On a bad particle nothing is added and the error names its index.
    ///
    /// Unlike [`Simulation::add_particles`] it needs no list of all the
    /// particles and makes none of their ids, so adding a large bed frees
    /// no large temporary block (glibc's allocator raises the size above
    /// which it maps blocks to the largest mapped block freed, after which
    /// the engine's arrays come from heaps that keep what they free:
    /// `docs/benchmarks.md`).
    pub fn extend_particles<I>(&mut self, specs: I) -> Result<Range<u64>, EngineError>
    where
        I: IntoIterator<Item = ParticleSpec>,
    {
        let specs = specs.into_iter();
        let (len0, id0) = (self.particles.len(), self.next_id);
        self.particles.reserve_exact(specs.size_hint().0);
        for (k, p) in specs.enumerate() {
            if let Err(e) = self.push_particle(k, &p) {
                self.particles.truncate(len0);
                self.next_id = id0;
                return Err(e);
            }
        }
        self.prepared = false;
        Ok(id0..self.next_id)
    }

    /// Checks and appends the `k`-th particle of a batch.
    fn push_particle(&mut self, k: usize, p: &ParticleSpec) -> Result<(), EngineError> {
        let m = self.table.materials.get(p.material as usize).ok_or_else(|| {
            EngineError::config(format!("particles[{k}].material"), format!("no material {}", p.material))
        })?;
        if !(p.radius.is_finite() && p.radius > 0.0) {
            return Err(EngineError::config(format!("particles[{k}].radius"), "must be > 0"));
        }
        let finite = |v: &Vec3| v.iter().all(|c| c.is_finite());
        if !(finite(&p.position) && finite(&p.velocity) && finite(&p.omega)) {
            return Err(EngineError::config(
                format!("particles[{k}]"),
                "position and velocities must be finite",
            ));
        }
        let mass = 4.0 / 3.0 * std::f64::consts::PI * p.radius.powi(3) * m.density;
        self.particles.push(p, mass, self.next_id);
        self.next_id += 1;
        Ok(())
    }

    /// Adds a wall; returns its index.
    pub fn add_wall(&mut self, wall: Wall) -> Result<usize, EngineError> {
        if wall.material as usize >= self.table.materials.len() {
            return Err(EngineError::config(
                format!("walls[{}].material", self.walls.len()),
                "no such material",
            ));
        }
        self.walls.push(wall);
        self.prepared = false;
        Ok(self.walls.len() - 1)
    }

    /// Adds the six inward planes of an axis-aligned box container.
    pub fn add_box(&mut self, min: Vec3, max: Vec3, material: u16) -> Result<Vec<usize>, EngineError> {
        let mut out = Vec::new();
        for k in 0..3 {
            let mut n = Vec3::zeros();
            n[k] = 1.0;
            out.push(self.add_wall(Wall::plane(&format!("box-{k}-min"), min, n, material))?);
            out.push(self.add_wall(Wall::plane(&format!("box-{k}-max"), max, -n, material))?);
        }
        Ok(out)
    }

    /// Mutable access to a wall (to change its motion mid-run).
    pub fn wall_mut(&mut self, w: usize) -> &mut Wall {
        &mut self.walls[w]
    }

    /// Changes the coefficients of material pair (a, b) mid-run: a sample
    /// prepared without cohesion that is then made cohesive, as DEM
    /// practice does before a shear test. Takes effect from the next step,
    /// whose neighbour list is rebuilt for the new interaction range (and
    /// the grid too, when the range grew past its cells); the forces already
    /// evaluated for that step's first half kick are the old coefficients'.
    /// Contact histories are kept; a checkpoint stores the changed table.
    /// Errors: a material not in the table, coefficients the pair
    /// constants refuse (the table is then unchanged).
    pub fn set_pair(&mut self, a: u16, b: u16, c: PairCoefficients) -> Result<(), EngineError> {
        let n = self.table.materials.len();
        if a as usize >= n || b as usize >= n {
            return Err(EngineError::config(
                "set_pair",
                format!("materials {a} and {b}: the table has {n} (0..{})", n.saturating_sub(1)),
            ));
        }
        let mut table = self.table.clone();
        table.set_pair(a, b, c);
        let mut matrix = table.build()?;
        if self.prepared {
            matrix.set_gaps(&self.law, self.gap_radius);
            let needed = cell_size_for(self.gap_radius, matrix.max_gap(), self.skin);
            if needed > self.cell_size {
                self.grid = Some(Grid::new(&self.config.domain, needed)?);
                self.cell_size = needed;
            }
            self.dirty = true;
        }
        self.table = table;
        self.matrix = matrix;
        Ok(())
    }

    /// The particles.
    pub fn particles(&self) -> &Particles {
        &self.particles
    }

    /// Mutable particles. The next step rebuilds the neighbour list. Do not
    /// add or remove entries: use [`Simulation::add_particles`].
    pub fn particles_mut(&mut self) -> &mut Particles {
        self.dirty = true;
        &mut self.particles
    }

    /// The walls.
    pub fn walls(&self) -> &[Wall] {
        &self.walls
    }

    /// Load on each wall at the last force evaluation.
    pub fn wall_loads(&self) -> &[WallLoad] {
        &self.wall_loads
    }

    /// The contact law.
    pub fn law(&self) -> &L {
        &self.law
    }

    /// The configuration.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken.
    pub fn step_count(&self) -> u64 {
        self.step
    }

    /// The time step (s); 0 before the first step or [`Simulation::prepare`].
    pub fn time_step(&self) -> f64 {
        self.dt
    }

    /// Starts (or with `false` stops) timing each phase of the steps that
    /// follow, adding to what was counted before ([`PhaseTimes`]). Off by
    /// default; on, a step reads the clock a few times.
    pub fn enable_counters(&mut self, on: bool) {
        self.counters.enabled = on;
    }

    /// Chooses the pair loop's kernel. Every kernel gives the same bits;
    /// [`PairKernel::Scalar`] is there to compare them and to time the
    /// four-lane one against it. Default: [`PairKernel::Auto`].
    pub fn set_pair_kernel(&mut self, kernel: PairKernel) {
        self.kernel = kernel;
    }

    /// Whether the pair loop evaluates its contacts four at a time (the
    /// kernel chosen, the law and the CPU allow it).
    pub fn four_lane_pairs(&self) -> bool {
        self.kernel.four_lane(&self.law).is_some()
    }

    /// The time per phase counted so far.
    pub fn phase_times(&self) -> PhaseTimes {
        self.counters.times
    }

    /// Forgets the time counted so far (the counters stay as they are).
    pub fn reset_phase_times(&mut self) {
        self.counters.times = PhaseTimes::default();
    }

    /// Neighbour-list rebuilds so far.
    pub fn rebuild_count(&self) -> u64 {
        self.rebuilds
    }

    /// Particles removed so far (left the domain or entered a removal region).
    pub fn removed_count(&self) -> u64 {
        self.removed
    }

    /// The broad phase's grid (none before the first step).
    pub fn grid(&self) -> Option<&Grid> {
        self.grid.as_ref()
    }

    /// The neighbour list (for observers).
    pub fn neighbors(&self) -> &NeighborList {
        &self.neighbors
    }

    /// The pairs of a particle and a mirror image (empty without
    /// [`SimConfig::symmetry`]).
    pub fn mirror_pairs(&self) -> &MirrorPairs {
        &self.mirror
    }

    /// The material pair constants.
    pub fn pair_matrix(&self) -> &PairMatrix {
        &self.matrix
    }

    /// Validates the set-up, chooses the time step, builds the neighbour
    /// list and evaluates the initial forces. Called by the first step.
    pub fn prepare(&mut self) -> Result<(), EngineError> {
        if self.config.symmetry.is_some() && !self.bodies.is_empty() {
            return Err(EngineError::config(
                "symmetry",
                "a plane of symmetry mirrors spheres, not clumps: use walls or a periodic axis with clumps",
            ));
        }
        let p = &self.particles;
        for i in 0..p.len() {
            if !self.config.domain.contains(&p.position[i]) {
                let x = p.position[i];
                return Err(EngineError::OutsideDomain { id: p.id[i], x: x.x, y: x.y, z: x.z });
            }
        }
        // Time step.
        let mut t_r = f64::INFINITY;
        for i in 0..p.len() {
            let m = &self.table.materials[p.material[i] as usize];
            t_r = t_r.min(rayleigh_time_step(m, p.radius[i])?);
        }
        if p.is_empty() {
            t_r = f64::INFINITY;
        }
        self.dt = match self.config.time_step {
            Some(dt) => {
                let limit = self.config.stability_limit_fraction * t_r;
                if dt > limit && !self.config.allow_unstable_time_step {
                    return Err(EngineError::UnstableTimeStep {
                        dt,
                        limit,
                        rayleigh: t_r,
                        fraction: self.config.stability_limit_fraction,
                    });
                }
                dt
            }
            None if t_r.is_finite() => self.config.rayleigh_fraction * t_r,
            None => 1e-5,
        };
        let r_max = p.radius.iter().copied().fold(0.0, f64::max);
        self.gap_radius = r_max.max(1e-12);
        self.matrix.set_gaps(&self.law, self.gap_radius);
        self.skin = self.config.skin.unwrap_or(0.4 * r_max);
        self.cell_size = cell_size_for(r_max, self.matrix.max_gap(), self.skin);
        self.grid = Some(Grid::new(&self.config.domain, self.cell_size)?);
        self.rebuild(true, None)?;
        self.check_initial_overlaps()?;
        self.checked_ids = self.next_id;
        self.prepared = true;
        self.reset_forces();
        self.forces_then_kick(false, false);
        self.bodies.gather(&self.particles, self.config.gravity);
        Ok(())
    }

    fn check_initial_overlaps(&self) -> Result<(), EngineError> {
        let p = &self.particles;
        let limit = self.config.max_initial_overlap;
        // `image`: the partner's position as i sees it.
        let check = |i: usize, j: usize, image: &dyn Fn(&Vec3) -> Vec3| -> Result<(), EngineError> {
            if p.id[i] < self.checked_ids && p.id[j] < self.checked_ids {
                return Ok(());
            }
            let d = self.config.domain.delta(&p.position[i], &image(&p.position[j])).norm();
            let overlap = p.radius[i] + p.radius[j] - d;
            let ratio = overlap / p.radius[i].min(p.radius[j]);
            if ratio > limit {
                return Err(EngineError::InitialOverlap { a: p.id[i], b: p.id[j], overlap, ratio, limit });
            }
            Ok(())
        };
        for (i, j) in self.neighbors.pairs() {
            check(i, j, &|x| *x)?;
        }
        // A particle and an image: the overlap of the mirrored pair.
        if let Some(plane) = &self.config.symmetry {
            for m in &self.mirror.pairs {
                check(m.i as usize, m.j as usize, &|x| plane.point(x))?;
            }
        }
        Ok(())
    }

    /// Rebuilds the neighbour list (re-sorting when due) after removing
    /// particles that left.
    fn rebuild(&mut self, force_sort: bool, removed: Option<Vec<bool>>) -> Result<(), EngineError> {
        let n_old = self.particles.len();
        // The map old → new index through removal and sorting lives in a
        // buffer kept between rebuilds: a list of 4 bytes a particle freed
        // at each re-sort raises glibc's mmap threshold above the engine's
        // large arrays, which then come from heaps that keep what they free
        // (`docs/benchmarks.md`). Removal, rare, may allocate.
        let mut new_of_old = std::mem::take(&mut self.new_of_old);
        let mut kept: Option<Vec<u32>> = None;
        if let Some(keep) = removed {
            kept = Some((0..n_old as u32).filter(|&i| keep[i as usize]).collect());
            self.particles.retain(&keep);
        }
        let grid = self.grid.as_mut().expect("prepared");
        // Re-sort when asked, at the configured interval, or when locality
        // has decayed (far pairs, which the serial loop evaluates, grew).
        let sort = force_sort
            || (self.config.sort_every > 0 && self.rebuilds % self.config.sort_every as u64 == 0)
            || self.neighbors.locality_decayed();
        if sort {
            grid.adapt_order(&self.particles.position);
        }
        grid.bin(&self.particles.position);
        if sort {
            self.particles.permute(&grid.sorted);
        }
        let mapped = sort || kept.is_some();
        if mapped {
            new_of_old.clear();
            new_of_old.resize(n_old, u32::MAX);
            // New index k holds what was index `sorted[k]` after removal,
            // which was old index `kept[sorted[k]]`.
            let before_sort = |k: usize| if sort { grid.sorted[k] as usize } else { k };
            for k in 0..self.particles.len() {
                let r = before_sort(k);
                let old = kept.as_ref().map_or(r, |kept| kept[r] as usize);
                new_of_old[old] = k as u32;
            }
            self.wall_hist.remap(&new_of_old, self.particles.len());
        }
        drop(kept);
        if sort {
            grid.bin(&self.particles.position);
        }
        let input = BuildInput {
            particles: &self.particles,
            domain: &self.config.domain,
            grid,
            matrix: &self.matrix,
            skin: self.skin,
            min_block: self.config.min_block,
            needs: self.law.history_needs(),
            new_of_old: mapped.then_some(&new_of_old[..]),
        };
        self.neighbors.rebuild(&input);
        if let Some(plane) = &self.config.symmetry {
            self.mirror.rebuild(plane, &input, self.cell_size, input.new_of_old)?;
        }
        self.mesh_cand.rebuild(&self.particles, &self.walls, self.time, grid, &self.matrix, self.skin);
        self.plane_cand.rebuild(&self.particles, &self.walls, self.time, &self.matrix, self.skin);
        self.wall_disp_at_build = self.walls.iter().map(|w| w.motion.displacement(self.time)).collect();
        self.new_of_old = new_of_old;
        self.rebuilds += 1;
        Ok(())
    }

    /// Sets every force to gravity's and every torque to zero (`step` does
    /// it in its first pass instead, one parallel loop fewer).
    fn reset_forces(&mut self) {
        let p = &mut self.particles;
        let g = self.config.gravity;
        p.force.par_iter_mut().zip(p.mass.par_iter()).for_each(|(f, m)| *f = g * *m);
        p.torque.par_iter_mut().for_each(|t| *t = Vec3::zeros());
    }

    /// Adds the pair and wall forces to forces already reset; with `kick`,
    /// the wall pass then applies the second half kick chunk by chunk, and
    /// with `chain` also begins the next step (its first pass, stored in
    /// `begun`). Returns whether a kicked velocity is not finite.
    fn forces_then_kick(&mut self, kick: bool, chain: bool) -> bool {
        let p = &mut self.particles;
        // The wall pass reads the state it advances from `Motion`, so its
        // inputs carry none; the pair loop's borrow it for itself only.
        let shared = Shared {
            pos: &[],
            vel: &[],
            omega: &[],
            radius: &p.radius,
            mass: &p.mass,
            material: &p.material,
            matrix: &self.matrix,
            domain: &self.config.domain,
            dt: self.dt,
        };
        let pairs = Shared { pos: &p.position, vel: &p.velocity, omega: &p.omega, ..shared };
        let t0 = self.counters.start();
        pair_forces(
            &self.law,
            self.kernel,
            &pairs,
            &mut self.neighbors,
            &mut p.force,
            &mut p.torque,
            &mut self.block_contacts,
        );
        if let Some(plane) = &self.config.symmetry {
            self.mirror.forces(&self.law, plane, &pairs, &mut p.force, &mut p.torque);
        }
        Counters::add(t0, &mut self.counters.times.pair_loop);
        let t0 = self.counters.start();
        let t = self.time;
        let walls: Vec<WallNow<'_>> = self
            .walls
            .iter()
            .map(|w| WallNow {
                wall: w,
                active: w.motion.active(t),
                offset: w.motion.displacement(t),
                velocity: w.motion.velocity_at(t),
                reference: w.reference_point(t),
            })
            .collect();
        let start = start_step(&self.config, self.dt, &self.neighbors, p.len());
        let motion = Motion {
            pos: &mut p.position,
            vel: &mut p.velocity,
            omega: &mut p.omega,
            kick,
            next: chain.then_some(&start),
        };
        let pass = wall_forces(
            &self.law,
            &shared,
            &walls,
            &self.mesh_cand,
            &self.plane_cand,
            &mut self.wall_hist,
            &mut p.force,
            &mut p.torque,
            motion,
        );
        self.wall_loads = pass.loads;
        self.begun = pass.next;
        Counters::add(t0, &mut self.counters.times.wall_pass);
        pass.bad
    }

    /// Advances one time step (velocity Verlet).
    pub fn step(&mut self) -> Result<(), EngineError> {
        self.advance(false)
    }

    /// One step; with `chain`, its wall pass also begins the next one (for
    /// a step that another follows before any caller sees the state).
    fn advance(&mut self, chain: bool) -> Result<(), EngineError> {
        if !self.prepared {
            self.prepare()?;
        }
        let dt = self.dt;
        // First half kick and drift, fused with the per-step bookkeeping
        // (finiteness, leaving the domain, displacement since the last
        // build) and with the reset of forces to gravity for this step's
        // contact loops: one pass over the particles instead of six. Done
        // already by the last wall pass inside a run.
        let summary = match self.begun.take() {
            Some(s) => s,
            None => {
                let t0 = self.counters.start();
                let s =
                    if self.bodies.is_empty() { self.start_pass() } else { self.start_pass_with_bodies() };
                Counters::add(t0, &mut self.counters.times.first_pass);
                if self.counters.enabled {
                    self.counters.times.first_passes += 1;
                }
                s
            }
        };
        self.time += dt;
        self.step += 1;
        if self.counters.enabled {
            self.counters.times.steps += 1;
        }
        if summary.bad.is_some() {
            return self.check_finite();
        }

        // Removal of particles that left; rebuild when particles or walls
        // moved more than half the skin.
        let disp = if self.neighbors.reference.len() == self.particles.len() {
            summary.max_disp2.sqrt() + self.neighbors.reference_error
        } else {
            f64::INFINITY
        };
        let wall_disp = self
            .walls
            .iter()
            .zip(&self.wall_disp_at_build)
            .map(|(w, d0)| (w.motion.displacement(self.time) - d0).norm())
            .fold(0.0, f64::max);
        let t0 = self.counters.start();
        if summary.leaving > 0 {
            let p = &self.particles;
            let domain = self.config.domain;
            let regions = &self.config.removal_regions;
            let mut keep: Vec<bool> = p
                .position
                .iter()
                .map(|x| domain.contains(x) && !regions.iter().any(|g| g.contains(x)))
                .collect();
            if !self.bodies.is_empty() {
                self.remove_whole_bodies(&mut keep);
            }
            self.removed += keep.iter().filter(|k| !**k).count() as u64;
            self.rebuild(false, Some(keep))?;
        } else if self.dirty || disp + wall_disp > 0.5 * self.skin {
            self.dirty = false;
            self.rebuild(false, None)?;
        }
        Counters::add(t0, &mut self.counters.times.rebuild);
        // Pair and wall forces, then the second half kick (fused into the
        // wall pass, and with `chain` the next step's first pass too), with
        // a finiteness check.
        if self.forces_then_kick(true, chain) {
            return self.check_finite();
        }
        if !self.bodies.is_empty() {
            // The bodies' second half kick; the members' velocities follow.
            self.bodies.gather(&self.particles, self.config.gravity);
            self.bodies.half_kick(0.5 * dt);
            self.bodies.place_members(&mut self.particles, &self.config.domain, false);
        }
        Ok(())
    }

    /// A step's first pass with clumps: the bodies' half kick and drift,
    /// the spheres' pass (which also resets every force to gravity), the
    /// members placed from their bodies, and the pass's bookkeeping made
    /// again over the placed positions.
    fn start_pass_with_bodies(&mut self) -> PassSummary {
        self.bodies.half_kick(0.5 * self.dt);
        self.bodies.drift(self.dt, &self.config.domain);
        self.start_pass();
        self.bodies.place_members(&mut self.particles, &self.config.domain, true);
        let p = &self.particles;
        let start = start_step(&self.config, self.dt, &self.neighbors, p.len());
        (0..p.len())
            .map(|i| {
                let mut out = PassSummary::default();
                account(&start, i, &p.position[i], &p.velocity[i], &p.omega[i], &mut out);
                out
            })
            .fold(PassSummary::default(), PassSummary::merge)
    }

    /// A step's first pass over every particle ([`start_chunk`]), chunk
    /// by chunk in parallel.
    fn start_pass(&mut self) -> PassSummary {
        let p = &mut self.particles;
        let start = start_step(&self.config, self.dt, &self.neighbors, p.len());
        p.velocity
            .par_chunks_mut(PASS_CHUNK)
            .zip(p.omega.par_chunks_mut(PASS_CHUNK))
            .zip(p.position.par_chunks_mut(PASS_CHUNK))
            .zip(p.force.par_chunks_mut(PASS_CHUNK).zip(p.torque.par_chunks_mut(PASS_CHUNK)))
            .zip(p.mass.par_chunks(PASS_CHUNK).zip(p.radius.par_chunks(PASS_CHUNK)))
            .enumerate()
            .map(|(c, ((((vel, omega), pos), (force, torque)), (mass, radius)))| {
                let state = ChunkState { vel, omega, pos, force, torque, mass, radius };
                start_chunk(&start, c * PASS_CHUNK, state)
            })
            .reduce(PassSummary::default, PassSummary::merge)
    }

    /// A clump leaves whole: when one member leaves, every member does, and
    /// the body with them (the members' body indices are renumbered).
    fn remove_whole_bodies(&mut self, keep: &mut [bool]) {
        let p = &mut self.particles;
        let mut keep_body = vec![true; self.bodies.len()];
        for i in 0..p.len() {
            if !keep[i] && p.body[i] != NO_BODY {
                keep_body[p.body[i] as usize] = false;
            }
        }
        for i in 0..p.len() {
            if p.body[i] != NO_BODY && !keep_body[p.body[i] as usize] {
                keep[i] = false;
            }
        }
        let map = self.bodies.retain(&keep_body);
        for b in p.body.iter_mut().filter(|b| **b != NO_BODY) {
            *b = map[*b as usize];
        }
    }

    /// Stops with the first particle (in index order) whose state is not finite.
    fn check_finite(&self) -> Result<(), EngineError> {
        let p = &self.particles;
        let finite = |v: &Vec3| v.iter().all(|c| c.is_finite());
        let bad = (0..p.len())
            .into_par_iter()
            .find_first(|&i| !(finite(&p.position[i]) && finite(&p.velocity[i]) && finite(&p.omega[i])));
        if let Some(i) = bad {
            let quantity = if !finite(&p.position[i]) {
                "position"
            } else if !finite(&p.velocity[i]) {
                "velocity"
            } else {
                "angular velocity"
            };
            return Err(EngineError::NonFinite { step: self.step, id: p.id[i], quantity });
        }
        Ok(())
    }

    /// Advances `n` steps.
    ///
    /// The steps run on a rayon worker thread (the caller's own when it is
    /// one, otherwise one of the global pool's, the caller waiting): every
    /// parallel loop of a step called from outside the pool would hand its
    /// work to the pool and sleep until it is done, two context switches
    /// per loop, which cost 10 % of a 2 000-particle collapse.
    pub fn run(&mut self, n: u64) -> Result<(), EngineError> {
        let out = rayon::scope(|_| {
            let chain = self.bodies.is_empty();
            for k in 0..n {
                self.advance(chain && k + 1 < n)?;
            }
            Ok(())
        });
        self.begun = None;
        out
    }

    /// Advances until `t_end` (s), on a rayon worker as [`Simulation::run`].
    pub fn run_until(&mut self, t_end: f64) -> Result<(), EngineError> {
        if !self.prepared {
            self.prepare()?;
        }
        let out = rayon::scope(|_| {
            while self.time + 0.5 * self.dt < t_end {
                // Exactly the loop's test after this step's `time += dt`.
                let chain = self.bodies.is_empty() && (self.time + self.dt) + 0.5 * self.dt < t_end;
                self.advance(chain)?;
            }
            Ok(())
        });
        self.begun = None;
        out
    }
}

impl<L: ContactLaw> Simulation<L> {
    /// Particle-wall contacts at the last force evaluation.
    pub fn wall_contact_count(&self) -> usize {
        self.wall_hist.len()
    }
}

impl<L: ContactLaw> Simulation<L> {
    /// Rebuilds the neighbour list now (the broad phase), keeping histories.
    /// The engine does this by itself when needed; this is for benchmarks
    /// and for callers that moved particles by hand.
    pub fn rebuild_neighbors(&mut self) -> Result<(), EngineError> {
        if !self.prepared {
            return self.prepare();
        }
        self.rebuild(false, None)
    }

    /// Re-sorts the particles by grid cell and rebuilds the neighbour list
    /// from scratch, keeping histories. The engine does this by itself when
    /// locality has decayed ([`SimConfig::sort_every`]).
    pub fn resort(&mut self) -> Result<(), EngineError> {
        if !self.prepared {
            return self.prepare();
        }
        self.rebuild(true, None)
    }
}
