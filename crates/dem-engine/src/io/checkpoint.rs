//! Checkpoint and restart of the full state, bitwise.
//!
//! A checkpoint holds everything the next step reads: particles with their
//! last forces, walls, contact histories, the neighbour list in its exact
//! order (the order of force sums), counters and the time step. A restarted
//! run therefore continues bitwise identically to an uninterrupted one.
//! The format is JSON with exact float round-trips, written atomically.

use std::path::Path;

use dem_contact::{ContactLaw, Vec3};
use serde::{Deserialize, Serialize};

use crate::broad_phase::grid::Grid;
use crate::broad_phase::neighbor::NeighborList;
use crate::config::SimConfig;
use crate::contact::mirror::MirrorPairs;
use crate::error::EngineError;
use crate::materials::MaterialTable;
use crate::particles::Particles;
use crate::simulation::Simulation;
use crate::walls::contacts::{MeshCandidates, PlaneCandidates, WallContacts};
use crate::walls::{Wall, WallLoad};

/// Format 2: the neighbour list in per-block rows with compact pair states.
const FORMAT: &str = "dem-engine-checkpoint-2";

#[derive(Deserialize)]
struct Head {
    format: String,
}

#[derive(Serialize, Deserialize)]
struct State {
    format: String,
    engine_version: String,
    config: SimConfig,
    table: MaterialTable,
    particles: Particles,
    walls: Vec<Wall>,
    time: f64,
    step: u64,
    dt: f64,
    next_id: u64,
    neighbors: NeighborList,
    wall_hist: WallContacts,
    /// Absent from checkpoints written before symmetry planes: none.
    #[serde(default)]
    mirror: MirrorPairs,
    mesh_cand: MeshCandidates,
    /// Absent from checkpoints written before the plane lists: every plane
    /// is then checked until the next rebuild (the same contacts).
    #[serde(default)]
    plane_cand: PlaneCandidates,
    wall_disp_at_build: Vec<Vec3>,
    wall_loads: Vec<WallLoad>,
    rebuilds: u64,
    removed: u64,
    skin: f64,
    gap_radius: f64,
    cell_size: f64,
    /// The grid's axis order ([`Grid::adapt_order`]); absent from
    /// checkpoints written before it adapted: the default order.
    #[serde(default)]
    grid_order: Option<[usize; 3]>,
    /// Absent from checkpoints written before clumps: none.
    #[serde(default)]
    bodies: crate::clumps::Bodies,
    #[serde(default)]
    next_body_id: u64,
}

impl<L: ContactLaw> Simulation<L> {
    /// Writes the full state to `path` (atomically: a temporary file, then
    /// a rename). Prepares the simulation first if needed.
    pub fn save_checkpoint(&mut self, path: &Path) -> Result<(), EngineError> {
        if !self.prepared {
            self.prepare()?;
        }
        let state = State {
            format: FORMAT.into(),
            engine_version: env!("CARGO_PKG_VERSION").into(),
            config: self.config.clone(),
            table: self.table.clone(),
            particles: self.particles.clone(),
            walls: self.walls.clone(),
            time: self.time,
            step: self.step,
            dt: self.dt,
            next_id: self.next_id,
            neighbors: self.neighbors.clone(),
            wall_hist: self.wall_hist.clone(),
            mirror: self.mirror.clone(),
            mesh_cand: self.mesh_cand.clone(),
            plane_cand: self.plane_cand.clone(),
            wall_disp_at_build: self.wall_disp_at_build.clone(),
            wall_loads: self.wall_loads.clone(),
            rebuilds: self.rebuilds,
            removed: self.removed,
            skin: self.skin,
            gap_radius: self.gap_radius,
            cell_size: self.cell_size,
            grid_order: self.grid.as_ref().map(|g| g.order),
            bodies: self.bodies.clone(),
            next_body_id: self.next_body_id,
        };
        let name = path.display().to_string();
        let text = serde_json::to_vec(&state)
            .map_err(|e| EngineError::Checkpoint { path: name.clone(), reason: e.to_string() })?;
        let tmp = path.with_extension("tmp");
        let io = |source| EngineError::Io { path: name.clone(), source };
        std::fs::write(&tmp, text).map_err(io)?;
        std::fs::rename(&tmp, path).map_err(io)
    }

    /// Restores a simulation from a checkpoint, with the contact law `law`
    /// (the law is code, not data: pass the one the run was made with).
    pub fn restore(path: &Path, law: L) -> Result<Self, EngineError> {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|source| EngineError::Io { path: name.clone(), source })?;
        let bad = |reason: String| EngineError::Checkpoint { path: name.clone(), reason };
        let head: Head = serde_json::from_slice(&bytes).map_err(|e| bad(e.to_string()))?;
        if head.format != FORMAT {
            return Err(bad(format!("format {:?}, this engine reads {FORMAT:?}", head.format)));
        }
        let s: State = serde_json::from_slice(&bytes).map_err(|e| bad(e.to_string()))?;
        let needs = law.history_needs();
        if s.neighbors.needs != needs {
            return Err(bad(format!(
                "written with a contact law that stores {:?}, but this law needs {needs:?}: restore with the law the run was made with",
                s.neighbors.needs
            )));
        }
        let mut sim = Simulation::new(s.config, law, s.table)?;
        sim.matrix.set_gaps(&sim.law, s.gap_radius);
        let mut grid = Grid::new(&sim.config.domain, s.cell_size)?;
        if let Some(order) = s.grid_order {
            let mut sorted = order;
            sorted.sort_unstable();
            if sorted != [0, 1, 2] {
                return Err(bad(format!("grid_order {order:?} is not an order of the axes 0, 1, 2")));
            }
            grid.order = order;
        }
        sim.grid = Some(grid);
        sim.particles = s.particles;
        sim.walls = s.walls;
        sim.time = s.time;
        sim.step = s.step;
        sim.dt = s.dt;
        sim.next_id = s.next_id;
        sim.neighbors = s.neighbors;
        sim.wall_hist = s.wall_hist;
        sim.mirror = s.mirror;
        sim.mesh_cand = s.mesh_cand;
        sim.plane_cand = s.plane_cand;
        sim.wall_disp_at_build = s.wall_disp_at_build;
        sim.wall_loads = s.wall_loads;
        sim.rebuilds = s.rebuilds;
        sim.removed = s.removed;
        sim.skin = s.skin;
        sim.gap_radius = s.gap_radius;
        sim.cell_size = s.cell_size;
        sim.bodies = s.bodies;
        sim.next_body_id = s.next_body_id;
        sim.prepared = true;
        sim.checked_ids = s.next_id;
        Ok(sim)
    }
}
