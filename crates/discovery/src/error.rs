//! Typed errors of the comparison and diagnosis layer.

use thiserror::Error;

/// What can go wrong comparing, fitting or diagnosing.
#[derive(Debug, Error)]
pub enum DiscoveryError {
    /// A measurement or model file is invalid: the file, the place in it
    /// (experiment, observable or parameter) and the field.
    #[error("{file}: {place}: {reason}")]
    Invalid {
        /// The file ("(in memory)" for a value built in code).
        file: String,
        /// Where in the file: `experiment "collapse-1" / observable "angle_of_repose" / uncertainty`.
        place: String,
        /// What is wrong.
        reason: String,
    },
    /// A file could not be written.
    #[error("{path}: {reason}")]
    Io {
        /// The path.
        path: String,
        /// The OS error.
        reason: String,
    },
    /// Running or caching simulations failed.
    #[error(transparent)]
    Calib(#[from] calibration::CalibError),
    /// The request cannot be carried out (no free parameter to fit, a
    /// candidate already in the model): said, not crashed on.
    #[error("{0}")]
    Refused(String),
}

/// An [`DiscoveryError::Invalid`] error.
pub(crate) fn invalid<T>(
    file: &str,
    place: impl Into<String>,
    reason: impl Into<String>,
) -> Result<T, DiscoveryError> {
    Err(DiscoveryError::Invalid { file: file.into(), place: place.into(), reason: reason.into() })
}
