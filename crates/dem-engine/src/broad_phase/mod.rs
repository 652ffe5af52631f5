//! The broad phase: the uniform grid (`grid.rs`) and the Verlet neighbour
//! list built from it, with each pair's contact history carried across
//! rebuilds (`neighbor.rs`).

pub(crate) mod grid;
pub(crate) mod neighbor;
