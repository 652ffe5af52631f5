//! Plastic unloading of the Hertz contact: the "plasticity ratio" λ_p of
//! the elasto-plastic models (Walton & Braun 1986; EEPA, Morrissey 2013),
//! applied to the Hertzian force.
//!
//! Loading follows Hertz, `F = 4/3·E*·√R*·δ^{3/2}`, and records the largest
//! overlap δ_max. Below δ_max the contact unloads (and reloads) along
//!
//! `F_u(δ) = F(δ_max)·((δ − δ_p)/(δ_max − δ_p))^{3/2}`, `δ_p = λ_p·δ_max`,
//!
//! so a permanent indentation δ_p remains where the force vanishes. The
//! energy returned by an undamped impact is a fraction 1 − λ_p of the
//! energy stored, so the plastic restitution is `e = √(1 − λ_p)` (the test
//! `plastic_restitution_is_sqrt_one_minus_ratio`). The unloading stiffness
//! at δ_max is `S_n/(1 − λ_p)`: ratios above 0.8 need a smaller time step
//! and are rejected.
//!
//! The law applies the difference `F_u − F` to whatever normal force the
//! laws before it wrote, so it stacks after `HertzNormal` and `Jkr` (with
//! JKR the plasticity acts on the Hertzian part only). λ_p = 0 is exactly
//! Hertz.

use serde::{Deserialize, Serialize};

use crate::context::ContactContext;
use crate::context::HistoryNeeds;
use crate::error::ContactError;
use crate::law::ContactLaw;

/// Plastic unloading; off when `ratio` is 0.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct PlasticUnloading {
    /// Plasticity ratio λ_p = δ_p/δ_max in [0, 0.8]. Default: 0 (elastic).
    pub ratio: f64,
}

impl PlasticUnloading {
    /// Largest accepted ratio (the unloading stiffness is `S_n/(1 − λ_p)`).
    pub const MAX_RATIO: f64 = 0.8;

    /// Checks the parameter.
    pub fn validate(&self) -> Result<(), ContactError> {
        if !(0.0..=Self::MAX_RATIO).contains(&self.ratio) {
            return Err(ContactError::InvalidParameter {
                field: "plastic.ratio",
                value: self.ratio,
                reason: "must be in [0, 0.8]",
            });
        }
        Ok(())
    }
}

impl ContactLaw for PlasticUnloading {
    fn history_needs(&self) -> HistoryNeeds {
        HistoryNeeds { max_overlap: self.ratio > 0.0, ..HistoryNeeds::NONE }
    }

    #[inline]
    fn evaluate(&self, ctx: &mut ContactContext<'_>) {
        let delta = ctx.geometry.overlap;
        if self.ratio <= 0.0 || delta <= 0.0 {
            return;
        }
        let h = &mut *ctx.history;
        if delta >= h.max_overlap {
            h.max_overlap = delta;
            return;
        }
        let (e, r) = (ctx.pair.e_star, ctx.geometry.r_eff);
        let d_max = h.max_overlap;
        let d_p = self.ratio * d_max;
        let f_max = 4.0 / 3.0 * e * r.sqrt() * d_max * d_max.sqrt();
        let hertz = 4.0 / 3.0 * e * r.sqrt() * delta * delta.sqrt();
        let x = ((delta - d_p) / (d_max - d_p)).max(0.0);
        let f_u = f_max * x * x.sqrt();
        let out = &mut ctx.forces;
        out.normal_elastic += f_u - hertz;
        out.friction_load = (out.friction_load + f_u - hertz).max(0.0);
        // dF_u/dδ = 1.5·F_max·√x/(δ_max − δ_p).
        out.normal_stiffness = 1.5 * f_max * x.sqrt() / (d_max - d_p);
        out.interacting = true;
    }
}
