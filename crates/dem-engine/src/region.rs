//! An axis-aligned box of space: the removal regions of a run.

use dem_contact::Vec3;
use serde::{Deserialize, Serialize};

use crate::error::EngineError;

/// An axis-aligned region (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Region {
    /// Lower corner.
    pub min: [f64; 3],
    /// Upper corner.
    pub max: [f64; 3],
}

impl Region {
    /// Whether `x` lies inside.
    #[inline]
    pub fn contains(&self, x: &Vec3) -> bool {
        (0..3).all(|k| x[k] >= self.min[k] && x[k] <= self.max[k])
    }

    /// Checks that the corners are ordered; `field` names it in errors.
    pub fn validate(&self, field: &str) -> Result<(), EngineError> {
        for k in 0..3 {
            if !(self.min[k].is_finite() && self.max[k].is_finite() && self.min[k] < self.max[k]) {
                return Err(EngineError::config(format!("{field}.max[{k}]"), "must be finite and above min"));
            }
        }
        Ok(())
    }
}
