//! The path of steepest ascent (or descent) from a first-order model.

use serde::{Deserialize, Serialize};

use crate::error::DoeError;
use crate::factor::Factor;

/// How to walk the path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SteepestPath {
    /// First-order coefficients in coded units, one per factor.
    pub coefficients: Vec<f64>,
    /// The factors (their half-ranges convert coded to actual steps).
    pub factors: Vec<Factor>,
    /// The factor whose step is given.
    pub reference: usize,
    /// The step of the reference factor, in its actual units (its sign is
    /// ignored: the direction comes from the model).
    pub reference_step: f64,
    /// Ascent (true) or descent.
    pub ascent: bool,
}

impl SteepestPath {
    /// The settings (actual units) of `steps` points along the path,
    /// starting from `origin` (actual units; the design centre when `None`)
    /// as point 0.
    ///
    /// In coded units the path moves each factor in proportion to its
    /// coefficient: `Δx_i = (b_i / |b_ref|)·Δx_ref`, with
    /// `Δx_ref = reference_step / half_range_ref`.
    pub fn points(&self, origin: Option<&[f64]>, steps: usize) -> Result<Vec<Vec<f64>>, DoeError> {
        let k = self.factors.len();
        if self.coefficients.len() != k || self.reference >= k {
            return Err(DoeError::Mismatch(format!(
                "{} coefficients, {} factors, reference {}",
                self.coefficients.len(),
                k,
                self.reference
            )));
        }
        let b_ref = self.coefficients[self.reference];
        if b_ref == 0.0 || !b_ref.is_finite() {
            return Err(DoeError::Mismatch(
                "the reference factor's coefficient is zero: no direction".into(),
            ));
        }
        let dx_ref = self.reference_step.abs() / self.factors[self.reference].half_range();
        let sign = if self.ascent { 1.0 } else { -1.0 };
        let start: Vec<f64> = match origin {
            Some(o) if o.len() == k => o.to_vec(),
            Some(o) => {
                return Err(DoeError::Mismatch(format!("origin has {} values for {k} factors", o.len())))
            }
            None => self.factors.iter().map(Factor::center).collect(),
        };
        let delta: Vec<f64> = (0..k)
            .map(|i| sign * self.coefficients[i] / b_ref.abs() * dx_ref * self.factors[i].half_range())
            .collect();
        Ok((0..steps).map(|s| (0..k).map(|i| start[i] + s as f64 * delta[i]).collect()).collect())
    }
}
