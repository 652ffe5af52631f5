//! Typed errors for invalid contact parameters.

use thiserror::Error;

/// A parameter that failed validation.
///
/// `field` is the serde name of the offending field (for example
/// `shear_modulus` or `restitution`), so that a caller reading a file can
/// report "file: field: problem".
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ContactError {
    /// A value is outside its physical range, or not finite.
    #[error("{field} = {value}: {reason}")]
    InvalidParameter {
        /// The field name as it appears in a config file.
        field: &'static str,
        /// The rejected value.
        value: f64,
        /// What the value must satisfy.
        reason: &'static str,
    },
}

/// Checks `value` is finite and strictly positive.
pub(crate) fn positive(field: &'static str, value: f64) -> Result<(), ContactError> {
    if !value.is_finite() {
        return Err(ContactError::InvalidParameter { field, value, reason: "must be a finite number" });
    }
    if value <= 0.0 {
        return Err(ContactError::InvalidParameter { field, value, reason: "must be > 0" });
    }
    Ok(())
}

/// Checks `value` is finite and not negative.
pub(crate) fn non_negative(field: &'static str, value: f64) -> Result<(), ContactError> {
    if !value.is_finite() {
        return Err(ContactError::InvalidParameter { field, value, reason: "must be a finite number" });
    }
    if value < 0.0 {
        return Err(ContactError::InvalidParameter { field, value, reason: "must be >= 0" });
    }
    Ok(())
}
