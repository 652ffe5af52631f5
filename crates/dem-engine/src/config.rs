//! Simulation parameters, with documented defaults.

use dem_contact::Vec3;
use serde::{Deserialize, Serialize};

use crate::contact::mirror::SymmetryPlane;
use crate::domain::Domain;
use crate::error::EngineError;
use crate::region::Region;

/// Everything that tunes a simulation but is not a particle, wall or law.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimConfig {
    /// The domain. Default: the cube [−1, 1]³ m, not periodic.
    pub domain: Domain,
    /// Gravity (m/s²). Default: (0, 0, −9.81).
    pub gravity: Vec3,
    /// Time step (s). Default: `None`, meaning `rayleigh_fraction` of the
    /// Rayleigh step of the smallest, softest particle.
    pub time_step: Option<f64>,
    /// Fraction of the Rayleigh step used when `time_step` is `None`.
    /// Default: 0.2 (EDEM's usual choice, and the paper's "20 %").
    pub rayleigh_fraction: f64,
    /// Largest fraction of the Rayleigh step a user's `time_step` may be.
    /// Default: 0.4 (the upper end of EDEM's recommended 20-40 %).
    pub stability_limit_fraction: f64,
    /// Accept a `time_step` above the stability limit. Default: false.
    pub allow_unstable_time_step: bool,
    /// Verlet skin (m). Default: `None`, meaning 0.2 × the largest
    /// particle diameter.
    pub skin: Option<f64>,
    /// Also re-sort particles by grid cell every this many neighbour-list
    /// rebuilds (0: only when needed). The engine re-sorts anyway when
    /// locality has decayed: when the pairs too far apart in index for the
    /// parallel loop are more than twice as many as after the last sort,
    /// plus 1 % of all pairs. A re-sort rebuild holds the old and the new
    /// neighbour list at once; an ordinary one rebuilds block by block.
    /// Default: 0.
    pub sort_every: u32,
    /// Smallest block of the parallel pair loop (particles; rounded up to
    /// a power of two). Blocks are otherwise as wide as 99.9 % of the
    /// pairs' index spans divided by a reach of 1, 2 or 4 (the smallest that
    /// gives 16 blocks), and the loop runs blocks in parallel, each after
    /// the lower-coloured blocks that share particles with it: a system of
    /// two blocks has no parallel pair loop. The block size fixes the order of floating-point sums, so it
    /// never depends on the thread count. Default: 128 (at 1024 a
    /// 2 000-particle collapse had two blocks and ran no faster on two
    /// threads than on one; at 128, 1.40× faster, and 1.5 % slower on one).
    pub min_block: usize,
    /// Largest initial overlap allowed, as a fraction of the smaller radius.
    /// Default: 0.05.
    pub max_initial_overlap: f64,
    /// Particles entering any of these regions are removed. Default: none.
    pub removal_regions: Vec<Region>,
    /// A plane of mirror symmetry: the particles are the half of a
    /// symmetric system below it, and touch the images of the particles
    /// near it ([`crate::MirrorPairs`]). Default: none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub symmetry: Option<SymmetryPlane>,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            domain: Domain::default(),
            gravity: Vec3::new(0.0, 0.0, -9.81),
            time_step: None,
            rayleigh_fraction: dem_contact::DEFAULT_RAYLEIGH_FRACTION,
            stability_limit_fraction: 0.4,
            allow_unstable_time_step: false,
            skin: None,
            sort_every: 0,
            min_block: 128,
            max_initial_overlap: 0.05,
            removal_regions: Vec::new(),
            symmetry: None,
        }
    }
}

impl SimConfig {
    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), EngineError> {
        self.domain.validate()?;
        if !(0..3).all(|k| self.gravity[k].is_finite()) {
            return Err(EngineError::config("gravity", "must be finite"));
        }
        if let Some(dt) = self.time_step {
            if !(dt.is_finite() && dt > 0.0) {
                return Err(EngineError::config("time_step", format!("{dt} must be > 0")));
            }
        }
        for (name, f) in [
            ("rayleigh_fraction", self.rayleigh_fraction),
            ("stability_limit_fraction", self.stability_limit_fraction),
        ] {
            if !(f > 0.0 && f <= 1.0) {
                return Err(EngineError::config(name, format!("{f} must lie in (0, 1]")));
            }
        }
        if let Some(s) = self.skin {
            if !(s.is_finite() && s >= 0.0) {
                return Err(EngineError::config("skin", format!("{s} must be >= 0")));
            }
        }
        if self.min_block == 0 {
            return Err(EngineError::config("min_block", "must be > 0"));
        }
        if self.max_initial_overlap.is_nan() || self.max_initial_overlap < 0.0 {
            return Err(EngineError::config("max_initial_overlap", "must be >= 0"));
        }
        for (k, r) in self.removal_regions.iter().enumerate() {
            r.validate(&format!("removal_regions[{k}]"))?;
        }
        if let Some(plane) = &self.symmetry {
            plane.validate(&self.domain)?;
        }
        Ok(())
    }
}
