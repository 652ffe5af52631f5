//! Typed errors of the calibration pipeline.

use thiserror::Error;

/// What can go wrong calibrating.
#[derive(Debug, Error)]
pub enum CalibError {
    /// A config or data file is invalid.
    #[error("{file}: {field}: {reason}")]
    Config {
        /// The file.
        file: String,
        /// The field.
        field: String,
        /// What is wrong.
        reason: String,
    },
    /// A file could not be read or written.
    #[error("{path}: {reason}")]
    Io {
        /// The path.
        path: String,
        /// The OS error.
        reason: String,
    },
    /// A simulation failed.
    #[error("run {label}: {source}")]
    Run {
        /// Which run.
        label: String,
        /// The scenario error.
        #[source]
        source: scenarios::ScenarioError,
    },
    /// Fitting failed.
    #[error(transparent)]
    Rsm(#[from] rsm::RsmError),
    /// A design could not be built.
    #[error(transparent)]
    Doe(#[from] doe::DoeError),
    /// Job files were written instead of running (batch mode).
    #[error("stage {stage}: {count} runs written as job files to {dir}; run each with `cargo xtask run-job FILE` (a Slurm array, see docs/guides/batch.md), then rerun this command")]
    JobsEmitted {
        /// The stage that needs them.
        stage: String,
        /// How many.
        count: usize,
        /// Where.
        dir: String,
    },
    /// The pipeline cannot go on.
    #[error("{0}")]
    Stuck(String),
}
