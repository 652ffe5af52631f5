//! Hertz normal force with EDEM's restitution-based damping.

use serde::{Deserialize, Serialize};

use crate::context::ContactContext;
use crate::context::HistoryNeeds;
use crate::law::ContactLaw;

/// The normal part of EDEM's Hertz-Mindlin (no slip) model.
///
/// * elastic force `F = 4/3·E*·√R*·δ^{3/2}` for δ > 0;
/// * stiffness `S_n = 2E*√(R*δ)`, contact radius `a = √(R*δ)`;
/// * damping `F_d = −2√(5/6)·|β|·√(S_n·m*)·v_n`, `β = ln e/√(ln²e + π²)`.
///
/// Reference: EDEM Theory Reference Guide, "Hertz-Mindlin (no slip)";
/// Tsuji, Tanaka & Ishida (1992) for the δ^{1/4} form of the damping. The
/// damping reproduces the coefficient of restitution of a Hertzian impact
/// independent of the impact speed (see the test `restitution_recovered`).
///
/// The friction load it sets is the elastic force (damping excluded), so
/// that a fast-separating contact does not lose its friction abruptly.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct HertzNormal;

impl HertzNormal {
    /// Normal damping force for stiffness `s_n` (shared with cohesion laws
    /// that replace the elastic part).
    #[inline]
    pub fn damping(ctx: &ContactContext<'_>, s_n: f64) -> f64 {
        -ctx.pair.damping_factor * (s_n * ctx.geometry.m_eff).sqrt() * ctx.normal_velocity()
    }
}

impl ContactLaw for HertzNormal {
    fn history_needs(&self) -> HistoryNeeds {
        HistoryNeeds::NONE
    }

    #[inline]
    fn evaluate(&self, ctx: &mut ContactContext<'_>) {
        let delta = ctx.geometry.overlap;
        if delta <= 0.0 {
            return;
        }
        let e = ctx.pair.e_star;
        let a = (ctx.geometry.r_eff * delta).sqrt();
        let s_n = 2.0 * e * a;
        // 4/3 E* √R* δ^{3/2} = 4/3 E* a δ.
        let f = 4.0 / 3.0 * e * a * delta;
        let damping = Self::damping(ctx, s_n);
        let out = &mut ctx.forces;
        out.normal_elastic += f;
        out.normal_damping += damping;
        out.friction_load += f;
        out.normal_stiffness = s_n;
        out.contact_radius = a;
        out.interacting = true;
    }
}
