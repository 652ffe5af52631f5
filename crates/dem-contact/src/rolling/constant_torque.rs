//! EDEM's constant directional torque rolling model.

use crate::context::ContactContext;

use super::rolling_velocity;

/// `τ_i = −μ_r·F_n·R_i·ω̂_r`, `τ_j = +μ_r·F_n·R_j·ω̂_r`.
///
/// The torque is capped so that it cannot reverse the relative rolling
/// velocity within one step: without the cap the model chatters about
/// ω_r = 0 with a torque that flips sign every step (Ai et al. 2011, §2.1).
pub(super) fn evaluate(ctx: &mut ContactContext<'_>) {
    let w_r = rolling_velocity(ctx);
    let speed = w_r.norm();
    let mu_f = ctx.pair.coefficients.rolling_friction * ctx.forces.friction_load.max(0.0);
    if speed == 0.0 || mu_f == 0.0 {
        return;
    }
    let g = &ctx.geometry;
    let dir = w_r / speed;
    // Change of |ω_r| per unit torque magnitude per second.
    let mut mobility = g.radius_i / g.inertia_i;
    let wall = !g.radius_j.is_finite();
    if !wall {
        mobility += g.radius_j / g.inertia_j;
    }
    let cap = speed / (mu_f * mobility * ctx.dt);
    let scale = mu_f * cap.min(1.0);
    ctx.forces.torque_i -= dir * (scale * g.radius_i);
    if !wall {
        ctx.forces.torque_j += dir * (scale * g.radius_j);
    }
}
