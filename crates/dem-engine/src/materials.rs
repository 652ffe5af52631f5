//! The material table: materials and their pair coefficients, mixed once.

use dem_contact::{ContactLaw, Material, PairCoefficients, PairConstants};
use serde::{Deserialize, Serialize};

use crate::error::EngineError;

/// Materials and the coefficients of every pair of them.
///
/// Pair coefficients are symmetric; unset pairs use
/// [`MaterialTable::default_pair`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MaterialTable {
    /// The materials, indexed by particle and wall material ids.
    pub materials: Vec<Material>,
    /// Coefficients for pairs not set explicitly. Default: `PairCoefficients::default()`.
    pub default_pair: PairCoefficients,
    /// Explicit pair coefficients `(a, b, coefficients)`.
    pub pairs: Vec<(u16, u16, PairCoefficients)>,
}

impl MaterialTable {
    /// A table with one material and default coefficients.
    pub fn single(material: Material, pair: PairCoefficients) -> Self {
        Self { materials: vec![material], default_pair: pair, pairs: vec![] }
    }

    /// Adds a material and returns its index.
    pub fn add(&mut self, m: Material) -> u16 {
        self.materials.push(m);
        (self.materials.len() - 1) as u16
    }

    /// Sets the coefficients of pair (a, b), both orders.
    pub fn set_pair(&mut self, a: u16, b: u16, c: PairCoefficients) {
        self.pairs.retain(|&(x, y, _)| !((x == a && y == b) || (x == b && y == a)));
        self.pairs.push((a, b, c));
    }

    /// The coefficients of pair (a, b).
    pub fn pair(&self, a: u16, b: u16) -> PairCoefficients {
        self.pairs
            .iter()
            .rev()
            .find(|&&(x, y, _)| (x == a && y == b) || (x == b && y == a))
            .map(|p| p.2)
            .unwrap_or(self.default_pair)
    }

    /// Mixes every pair into a dense matrix of constants.
    pub fn build(&self) -> Result<PairMatrix, EngineError> {
        let n = self.materials.len();
        if n == 0 {
            return Err(EngineError::config("materials", "at least one material is needed"));
        }
        let mut constants = Vec::with_capacity(n * n);
        for a in 0..n {
            for b in 0..n {
                let c = self.pair(a as u16, b as u16);
                let pc = PairConstants::new(&self.materials[a], &self.materials[b], &c).map_err(|e| {
                    EngineError::config(format!("materials[{a}]-materials[{b}]"), e.to_string())
                })?;
                constants.push(pc);
            }
        }
        Ok(PairMatrix { n, constants, gap: vec![0.0; n * n] })
    }
}

/// Dense matrix of [`PairConstants`] plus each pair's largest interaction gap.
#[derive(Debug, Clone, PartialEq)]
pub struct PairMatrix {
    n: usize,
    constants: Vec<PairConstants>,
    gap: Vec<f64>,
}

impl PairMatrix {
    /// Constants of pair (a, b).
    #[inline]
    pub fn get(&self, a: u16, b: u16) -> &PairConstants {
        &self.constants[a as usize * self.n + b as usize]
    }

    /// Largest gap at which pair (a, b) interacts (m), for the largest R*.
    #[inline]
    pub fn gap(&self, a: u16, b: u16) -> f64 {
        self.gap[a as usize * self.n + b as usize]
    }

    /// Number of materials.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether there are no materials.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Largest gap over every pair.
    pub fn max_gap(&self) -> f64 {
        self.gap.iter().copied().fold(0.0, f64::max)
    }

    /// Asks the law for its gap at effective radius `r_eff_max` (the largest
    /// R*: a wall and the largest particle).
    pub(crate) fn set_gaps<L: ContactLaw>(&mut self, law: &L, r_eff_max: f64) {
        for k in 0..self.constants.len() {
            self.gap[k] = law.max_gap(&self.constants[k], r_eff_max).max(0.0);
        }
    }
}
