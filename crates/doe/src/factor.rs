//! Factors and the map between coded (−1 … +1) and actual units.

use serde::{Deserialize, Serialize};

use crate::error::DoeError;

/// A factor with its low and high levels in actual units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Factor {
    /// Name ("shear_modulus", or a letter).
    pub name: String,
    /// Actual value at coded −1.
    pub low: f64,
    /// Actual value at coded +1.
    pub high: f64,
    /// Unit of the actual values, for reports ("Pa", "J/m^2", "").
    #[serde(default)]
    pub unit: String,
}

impl Factor {
    /// A factor; fails when `low >= high` or either is not finite.
    pub fn new(name: &str, low: f64, high: f64) -> Result<Self, DoeError> {
        let f = Self { name: name.into(), low, high, unit: String::new() };
        f.validate()?;
        Ok(f)
    }

    /// Checks the range.
    pub fn validate(&self) -> Result<(), DoeError> {
        if !(self.low.is_finite() && self.high.is_finite() && self.low < self.high) {
            return Err(DoeError::BadRange { name: self.name.clone(), low: self.low, high: self.high });
        }
        Ok(())
    }

    /// Centre of the range.
    pub fn center(&self) -> f64 {
        0.5 * (self.low + self.high)
    }

    /// Half the range: one coded unit in actual units.
    pub fn half_range(&self) -> f64 {
        0.5 * (self.high - self.low)
    }

    /// Coded → actual.
    pub fn to_actual(&self, coded: f64) -> f64 {
        self.center() + coded * self.half_range()
    }

    /// Actual → coded.
    pub fn to_coded(&self, actual: f64) -> f64 {
        (actual - self.center()) / self.half_range()
    }
}

/// Default factor names: A, B, C, … (as Design-Expert and the paper).
pub fn letter(k: usize) -> String {
    let letters = b"ABCDEFGHIJKLMNOPQRSTUVWXYZ";
    if k < letters.len() {
        (letters[k] as char).to_string()
    } else {
        format!("X{}", k + 1)
    }
}
