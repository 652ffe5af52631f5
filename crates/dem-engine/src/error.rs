//! Typed errors of the engine.

use thiserror::Error;

/// Everything that can go wrong building or running a simulation.
#[derive(Debug, Error)]
pub enum EngineError {
    /// A contact parameter is invalid.
    #[error(transparent)]
    Contact(#[from] dem_contact::ContactError),
    /// A configuration field is invalid.
    #[error("{field}: {reason}")]
    InvalidConfig {
        /// The field, as named in the config file.
        field: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The time step exceeds the stability limit.
    #[error(
        "time_step = {dt:e} s exceeds the stable limit {limit:e} s ({fraction} of the Rayleigh step \
         {rayleigh:e} s); lower it or set allow_unstable_time_step"
    )]
    UnstableTimeStep {
        /// The requested step.
        dt: f64,
        /// The limit it exceeds.
        limit: f64,
        /// The Rayleigh step.
        rayleigh: f64,
        /// The fraction used for the limit.
        fraction: f64,
    },
    /// Two particles overlap more than allowed when inserted.
    #[error("particles {a} and {b} overlap by {overlap:e} m ({ratio:.3} of the smaller radius), more than max_initial_overlap = {limit}")]
    InitialOverlap {
        /// Id of the first particle.
        a: u64,
        /// Id of the second particle.
        b: u64,
        /// The overlap (m).
        overlap: f64,
        /// Overlap over the smaller radius.
        ratio: f64,
        /// The allowed ratio.
        limit: f64,
    },
    /// A particle lies outside the domain.
    #[error("particle {id} at ({x}, {y}, {z}) lies outside the domain")]
    OutsideDomain {
        /// Particle id.
        id: u64,
        /// Position x (m).
        x: f64,
        /// Position y (m).
        y: f64,
        /// Position z (m).
        z: f64,
    },
    /// A particle lies beyond the plane of symmetry
    /// ([`crate::SymmetryPlane`]): particles live below it.
    #[error("particle {id} at {coordinate} m lies beyond the plane of symmetry at {plane} m (particles must stay below it)")]
    BeyondSymmetryPlane {
        /// Particle id.
        id: u64,
        /// Its coordinate along the plane's axis (m).
        coordinate: f64,
        /// The plane's position (m).
        plane: f64,
    },
    /// A state became NaN or infinite during a run.
    #[error("step {step}: particle {id} has a non-finite {quantity}")]
    NonFinite {
        /// Step number.
        step: u64,
        /// Particle id.
        id: u64,
        /// Which quantity (position, velocity, ...).
        quantity: &'static str,
    },
    /// An STL file could not be read.
    #[error("{path}: {reason}")]
    Stl {
        /// File name.
        path: String,
        /// What is wrong.
        reason: String,
    },
    /// Insertion could not place the requested particles.
    #[error("insertion placed {placed} of {requested} particles in the region after {attempts} attempts")]
    InsertionFailed {
        /// Particles placed.
        placed: usize,
        /// Particles requested.
        requested: usize,
        /// Attempts made.
        attempts: usize,
    },
    /// An I/O error (snapshots, checkpoints).
    #[error("{path}: {source}")]
    Io {
        /// File name.
        path: String,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A checkpoint file is corrupt or from another version.
    #[error("{path}: invalid checkpoint: {reason}")]
    Checkpoint {
        /// File name.
        path: String,
        /// What is wrong.
        reason: String,
    },
}

impl EngineError {
    /// Shorthand for [`EngineError::InvalidConfig`].
    pub fn config(field: impl Into<String>, reason: impl Into<String>) -> Self {
        EngineError::InvalidConfig { field: field.into(), reason: reason.into() }
    }
}
