//! Typed errors of design construction.

use thiserror::Error;

/// What can go wrong building or using a design.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DoeError {
    /// A factor's range is empty or inverted, or not finite.
    #[error("factor {name}: low = {low} must be below high = {high}")]
    BadRange {
        /// Factor name.
        name: String,
        /// Low level.
        low: f64,
        /// High level.
        high: f64,
    },
    /// A design of this size or kind does not exist here.
    #[error("{0}")]
    Unsupported(String),
    /// A generator string could not be parsed.
    #[error("generator {generator:?}: {reason}")]
    BadGenerator {
        /// The generator as given.
        generator: String,
        /// What is wrong.
        reason: String,
    },
    /// Inputs do not agree in size.
    #[error("{0}")]
    Mismatch(String),
}
