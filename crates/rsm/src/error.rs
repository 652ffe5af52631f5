//! Typed errors of model building and fitting.

use thiserror::Error;

/// What can go wrong fitting a response surface.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RsmError {
    /// A formula could not be parsed.
    #[error("formula {formula:?}: {reason}")]
    Formula {
        /// The formula as given.
        formula: String,
        /// What is wrong.
        reason: String,
    },
    /// Fewer runs than model terms.
    #[error("{runs} runs cannot fit {terms} model terms")]
    TooFewRuns {
        /// Runs.
        runs: usize,
        /// Terms, intercept included.
        terms: usize,
    },
    /// A response is missing, NaN or infinite.
    #[error("response {index} is {value}: every response must be a finite number")]
    BadResponse {
        /// Run index.
        index: usize,
        /// The value.
        value: f64,
    },
    /// Sizes disagree.
    #[error("{0}")]
    Mismatch(String),
    /// Nothing left to estimate error from.
    #[error("no residual degrees of freedom: {0}")]
    NoResidual(String),
    /// A factor range is inverted.
    #[error("factor {name}: low = {low} must be below high = {high}")]
    BadRange {
        /// Factor name.
        name: String,
        /// Low.
        low: f64,
        /// High.
        high: f64,
    },
}
