//! A design as data: factors, coded runs, run order. Serde, so a campaign
//! can write it once and resume from it.

use serde::{Deserialize, Serialize};

use crate::error::DoeError;
use crate::factor::Factor;
use seeded_rng::Rng;

/// A design of experiments in coded units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Design {
    /// What built it ("plackett-burman 12", "box-behnken 4").
    pub kind: String,
    /// The factors, one per column.
    pub factors: Vec<Factor>,
    /// Runs in standard order, coded levels, one row per run.
    pub runs: Vec<Vec<f64>>,
    /// Execution order: `order[k]` is the standard-order index of the k-th
    /// run to execute. Identity until [`Design::randomize`].
    pub order: Vec<usize>,
}

impl Design {
    /// A design from coded runs; `factors` names the columns.
    pub fn new(kind: &str, factors: Vec<Factor>, runs: Vec<Vec<f64>>) -> Result<Self, DoeError> {
        for f in &factors {
            f.validate()?;
        }
        if let Some(r) = runs.iter().find(|r| r.len() != factors.len()) {
            return Err(DoeError::Mismatch(format!(
                "a run has {} levels for {} factors",
                r.len(),
                factors.len()
            )));
        }
        let order = (0..runs.len()).collect();
        Ok(Self { kind: kind.into(), factors, runs, order })
    }

    /// Number of runs.
    pub fn len(&self) -> usize {
        self.runs.len()
    }

    /// Whether there are no runs.
    pub fn is_empty(&self) -> bool {
        self.runs.is_empty()
    }

    /// Number of factors.
    pub fn factor_count(&self) -> usize {
        self.factors.len()
    }

    /// Run `i` (standard order) in actual units.
    pub fn actual(&self, i: usize) -> Vec<f64> {
        self.runs[i].iter().zip(&self.factors).map(|(c, f)| f.to_actual(*c)).collect()
    }

    /// Column `j` in coded units.
    pub fn column(&self, j: usize) -> Vec<f64> {
        self.runs.iter().map(|r| r[j]).collect()
    }

    /// Appends `n` centre points (all factors at 0).
    pub fn with_center_points(mut self, n: usize) -> Self {
        let k = self.factors.len();
        for _ in 0..n {
            self.runs.push(vec![0.0; k]);
            self.order.push(self.order.len());
        }
        self
    }

    /// Randomises the execution order with a seed (standard order kept).
    pub fn randomize(&mut self, seed: u64) {
        self.order = Rng::new(seed).permutation(self.runs.len());
    }

    /// Replaces the factors (same count), e.g. to give real names and
    /// ranges to a design built with letters.
    pub fn with_factors(mut self, factors: Vec<Factor>) -> Result<Self, DoeError> {
        if factors.len() != self.factors.len() {
            return Err(DoeError::Mismatch(format!(
                "{} factors given for a design of {}",
                factors.len(),
                self.factors.len()
            )));
        }
        for f in &factors {
            f.validate()?;
        }
        self.factors = factors;
        Ok(self)
    }
}

/// Coded factors named A, B, C, … with range −1 … +1.
pub fn coded_factors(k: usize) -> Vec<Factor> {
    (0..k)
        .map(|i| Factor { name: crate::factor::letter(i), low: -1.0, high: 1.0, unit: String::new() })
        .collect()
}
