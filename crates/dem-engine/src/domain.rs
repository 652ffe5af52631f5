//! The simulation domain: its bounds and which axes are periodic.

use dem_contact::Vec3;
use serde::{Deserialize, Serialize};

use crate::error::EngineError;

/// An axis-aligned box. Particles that leave it across a non-periodic face
/// are removed (and counted); across a periodic face they re-enter on the
/// other side.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Domain {
    /// Lower corner (m).
    pub min: [f64; 3],
    /// Upper corner (m).
    pub max: [f64; 3],
    /// Periodic axes. Default: none.
    #[serde(default)]
    pub periodic: [bool; 3],
}

impl Default for Domain {
    fn default() -> Self {
        Self { min: [-1.0; 3], max: [1.0; 3], periodic: [false; 3] }
    }
}

impl Domain {
    /// Checks the bounds.
    pub fn validate(&self) -> Result<(), EngineError> {
        for k in 0..3 {
            if !(self.min[k].is_finite() && self.max[k].is_finite()) || self.min[k] >= self.max[k] {
                return Err(EngineError::config(
                    format!("domain.max[{k}]"),
                    format!("must be finite and above domain.min[{k}] = {}", self.min[k]),
                ));
            }
        }
        Ok(())
    }

    /// Edge length along axis k (m).
    #[inline]
    pub fn length(&self, k: usize) -> f64 {
        self.max[k] - self.min[k]
    }

    /// Whether any axis is periodic.
    #[inline]
    pub fn any_periodic(&self) -> bool {
        self.periodic.iter().any(|&p| p)
    }

    /// `a − b`, taking the nearest periodic image.
    #[inline]
    pub fn delta(&self, a: &Vec3, b: &Vec3) -> Vec3 {
        let mut d = a - b;
        if self.any_periodic() {
            for k in 0..3 {
                if self.periodic[k] {
                    let l = self.length(k);
                    if d[k] > 0.5 * l {
                        d[k] -= l;
                    } else if d[k] < -0.5 * l {
                        d[k] += l;
                    }
                }
            }
        }
        d
    }

    /// Wraps a position into the box along periodic axes.
    #[inline]
    pub fn wrap(&self, x: &mut Vec3) {
        for k in 0..3 {
            if self.periodic[k] {
                let l = self.length(k);
                if x[k] < self.min[k] {
                    x[k] += l;
                } else if x[k] >= self.max[k] {
                    x[k] -= l;
                }
            }
        }
    }

    /// Whether a position lies inside the box along its non-periodic axes.
    #[inline]
    pub fn contains(&self, x: &Vec3) -> bool {
        (0..3).all(|k| self.periodic[k] || (x[k] >= self.min[k] && x[k] <= self.max[k]))
    }
}
