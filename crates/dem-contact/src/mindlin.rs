//! Mindlin tangential spring with Coulomb friction (EDEM's "no slip").

use serde::{Deserialize, Serialize};

use crate::context::ContactContext;
use crate::context::HistoryNeeds;
use crate::law::ContactLaw;

/// Tangential force of EDEM's Hertz-Mindlin (no slip) model.
///
/// * stiffness `S_t = 8G*·a` (`a = √(R*δ)` for Hertz, the JKR contact radius
///   under cohesion), damping `−2√(5/6)·|β|·√(S_t·m*)·v_t`;
/// * the spring is *incremental*: its elastic force is kept in
///   [`crate::ContactHistory::tangential`] and changed by `−S_t·v_t·dt`
///   each step, after being rotated into the new tangent plane (magnitude
///   kept);
/// * when the contact radius shrinks the spring force is scaled by
///   `a_new/a_old` (LAMMPS's `mindlin/rescale`, after Thornton, Cummins &
///   Cleary 2013), so that unloading never releases more elastic energy
///   than loading stored (test `tangential_spring_never_creates_energy`);
/// * Coulomb limit (as LIGGGHTS): when the spring force exceeds
///   `μ_s·F_load` the contact slides: the spring is scaled back to the limit
///   and the viscous part is dropped; in stick, spring plus damping is capped
///   at the limit too, so `|F_t| ≤ μ_s·F_load` always holds.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct MindlinTangential;

impl ContactLaw for MindlinTangential {
    fn history_needs(&self) -> HistoryNeeds {
        HistoryNeeds::NONE
    }

    #[inline]
    fn evaluate(&self, ctx: &mut ContactContext<'_>) {
        let a = ctx.forces.contact_radius;
        if !ctx.forces.interacting || a <= 0.0 {
            ctx.history.tangential = Default::default();
            ctx.history.contact_radius = 0.0;
            return;
        }
        let n = ctx.geometry.normal;
        let v_t = ctx.tangential_velocity();

        // Rotate the stored spring into the current tangent plane.
        let mut spring = ctx.history.tangential;
        let old_len2 = spring.norm_squared();
        if old_len2 > 0.0 {
            spring -= n * spring.dot(&n);
            let new_len2 = spring.norm_squared();
            if new_len2 > 0.0 {
                spring *= (old_len2 / new_len2).sqrt();
            }
            let a_old = ctx.history.contact_radius;
            if a < a_old {
                spring *= a / a_old;
            }
        }

        let s_t = 8.0 * ctx.pair.g_star * a;
        spring -= v_t * (s_t * ctx.dt);
        let limit = ctx.pair.coefficients.static_friction * ctx.forces.friction_load.max(0.0);
        let s2 = spring.norm_squared();
        let force = if s2 > limit * limit {
            // Sliding: the spring sits on the Coulomb limit; no viscous part.
            spring *= limit / s2.sqrt();
            spring
        } else {
            let damping = -v_t * (ctx.pair.damping_factor * (s_t * ctx.geometry.m_eff).sqrt());
            let f = spring + damping;
            let f2 = f.norm_squared();
            if f2 > limit * limit {
                f * (limit / f2.sqrt())
            } else {
                f
            }
        };
        ctx.history.tangential = spring;
        ctx.history.contact_radius = a;
        ctx.forces.tangential += force;
    }
}
