//! A fast, deterministic DEM engine for spheres.
//!
//! The engine owns particles (structure-of-arrays, [`Particles`]), walls
//! (planes and triangle meshes with prescribed motion, [`Wall`]) and a
//! contact law from `dem-contact` (any [`dem_contact::ContactLaw`], by
//! default [`dem_contact::HertzMindlinJkr`]), and steps them with velocity
//! Verlet.
//!
//! # The key design decision: determinism without locks
//!
//! Results must be bitwise identical for any thread count. The pair loop
//! therefore never reduces floating-point sums in an order that depends on
//! scheduling: particles are sorted by grid cell, split into blocks whose
//! size depends only on the data, and each block's pairs are evaluated by
//! one task that writes only into its own and the next `reach` blocks; a
//! task runs after the tasks of lower colour (block index mod reach + 1)
//! that share particles with it (see `contact/pass.rs`). Newton's third law is
//! exact, because j receives the negation of the number i receives.
//! On CPUs with AVX2 a block's contacts of the standard law are evaluated
//! four at a time ([`PairKernel`]) and added in the same order: the same
//! bits.
//!
//! # Broad phase
//!
//! A uniform grid ([`Grid`]) with cells as wide as the largest interaction
//! range feeds a Verlet neighbour list ([`NeighborList`]) with a skin;
//! the list is rebuilt only when something moved more than half the skin,
//! and carries each pair's contact history across rebuilds. The range comes
//! from the law ([`dem_contact::ContactLaw::max_gap`]), so effects that
//! attract across a gap are found too.

mod broad_phase;
pub mod clumps;
mod config;
mod contact;
mod counters;
mod domain;
mod error;
mod history_serde;
pub mod insertion;
mod integrate;
mod io;
mod materials;
pub mod observe;
mod particles;
mod region;
mod simulation;
mod simulation_clumps;
pub mod walls;

pub use broad_phase::grid::Grid;
pub use broad_phase::neighbor::NeighborList;
pub use clumps::{random_orientation, Bodies, ClumpShape, ClumpSpec, ClumpSphere, NO_BODY};
pub use config::SimConfig;
pub use contact::mirror::{MirrorPair, MirrorPairs, SymmetryPlane};
pub use contact::PairKernel;
pub use counters::{PhaseMicros, PhaseTimes};
pub use domain::Domain;
pub use error::EngineError;
pub use io::vtk;
pub use materials::{MaterialTable, PairMatrix};
pub use particles::{ParticleSpec, Particles};
pub use region::Region;
pub use seeded_rng::Rng;
pub use simulation::Simulation;
pub use walls::{Wall, WallLoad, WallMotion, WallShape};

pub use dem_contact;
pub use nalgebra;
