//! Designs of experiments for simulation campaigns.
//!
//! A [`Design`] is data: factors with their ranges, runs in coded units
//! (−1 … +1) in standard order, and an execution order. Everything that
//! builds a design returns one, so a campaign can serialise it, run it
//! in any order, and resume. Builders: two-level [`full_factorial`] and
//! [`FractionalFactorial`] (with alias structure), [`plackett_burman`] for
//! screening, [`box_behnken`] and [`central_composite`] for response
//! surfaces, [`latin_hypercube`] for space filling, and [`SteepestPath`]
//! to move a design region along a fitted first-order model (the paper's
//! Table 5).
//!
//! The key design decision: designs are built from their published
//! constructions (Plackett & Burman 1946 generator rows, Box & Behnken 1960
//! blocks), never from a search, so that they are exactly the designs a
//! reader of the literature or a Design-Expert user knows, and the tests
//! check their defining properties (orthogonality, balance, pair structure,
//! rotatability, stratification) rather than their numbers.

mod box_behnken;
mod ccd;
mod design;
mod error;
mod factor;
mod factorial;
mod lhs;
mod plackett_burman;
mod steepest;

pub use box_behnken::box_behnken;
pub use ccd::{central_composite, rotatable_alpha, CcdKind};
pub use design::{coded_factors, Design};
pub use error::DoeError;
pub use factor::{letter, Factor};
pub use factorial::{full_factorial, word_name, FractionalFactorial};
pub use lhs::latin_hypercube;
pub use plackett_burman::plackett_burman;
pub use steepest::SteepestPath;
