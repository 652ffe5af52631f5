//! Per-material-pair constants, computed once and read in the hot loop.

use serde::{Deserialize, Serialize};

use crate::error::ContactError;
use crate::material::Material;
use crate::mixing::{effective_shear_modulus, effective_youngs_modulus};
use crate::pair::PairCoefficients;

/// Everything a contact law needs that depends only on the two materials.
///
/// Built by [`PairConstants::new`], which validates its inputs; the engine
/// keeps one per pair of material indices.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct PairConstants {
    /// Effective Young's modulus E* (Pa).
    pub e_star: f64,
    /// Effective shear modulus G* (Pa).
    pub g_star: f64,
    /// The coefficients as given.
    pub coefficients: PairCoefficients,
    /// Damping factor `2·√(5/6)·|β|` with `β = ln e/√(ln²e + π²)`; the
    /// damping coefficient of a spring of stiffness S is this times `√(S·m*)`.
    pub damping_factor: f64,
    /// `√(4πγ/E*)`, the JKR adhesion term of `δ(a)` (m^½).
    pub jkr_c: f64,
    /// `a_c / R*^{2/3}` of the JKR break-off (m^{1/3}), so that
    /// `a_c = jkr_ac_coef · R*^{2/3}`.
    pub jkr_ac_coef: f64,
}

impl PairConstants {
    /// Mixes two materials and validates the pair coefficients.
    pub fn new(a: &Material, b: &Material, c: &PairCoefficients) -> Result<Self, ContactError> {
        a.validate()?;
        b.validate()?;
        c.validate()?;
        let e_star = effective_youngs_modulus(a, b);
        let g_star = effective_shear_modulus(a, b);
        let gamma = c.surface_energy;
        let jkr_c = (4.0 * std::f64::consts::PI * gamma / e_star).sqrt();
        let jkr_ac_coef = (9.0 * std::f64::consts::PI * gamma / (2.0 * e_star)
            * (0.75 - std::f64::consts::FRAC_1_SQRT_2))
            .cbrt();
        Ok(Self {
            e_star,
            g_star,
            coefficients: *c,
            damping_factor: damping_factor(c.restitution),
            jkr_c,
            jkr_ac_coef,
        })
    }
}

/// EDEM's damping factor `2·√(5/6)·|β|`, `β = ln e/√(ln²e + π²)`.
///
/// For e = 1 it is zero (no damping).
pub fn damping_factor(restitution: f64) -> f64 {
    let ln_e = restitution.ln();
    let beta = ln_e / (ln_e * ln_e + std::f64::consts::PI * std::f64::consts::PI).sqrt();
    2.0 * (5.0f64 / 6.0).sqrt() * beta.abs()
}
