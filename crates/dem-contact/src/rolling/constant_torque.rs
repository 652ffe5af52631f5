//! EDEM's constant directional torque rolling model.

use crate::context::ContactContext;

use super::rolling_velocity;

/// Largest fraction of the relative rolling speed one contact may remove in
/// one step: 1/8.
pub const CAP_FRACTION: f64 = 0.125;

/// `τ_i = −μ_r·F_n·R_i·ω̂_r`, `τ_j = +μ_r·F_n·R_j·ω̂_r`.
///
/// Near rest the torque is capped so that one contact removes at most
/// [`CAP_FRACTION`] of the relative rolling speed per step. Without a cap
/// the model chatters about ω_r = 0 with a torque that flips sign every step
/// (Ai et al. 2011, §2.1). The cap is a fraction, not the whole speed,
/// because a particle has several contacts that each act on the same ω:
/// with k contacts removing a fraction f each, ω is multiplied by (1 − kf)
/// per step, which is stable for kf < 2. With f = 1/8 that holds up to 15
/// rolling contacts; with f = 1 two contacts already oscillate forever
/// (the regression test `two_rolling_contacts_do_not_chatter` in the engine).
/// The price: below `8·μ_r·F_n·R·dt/I` the resistance is viscous, so a
/// particle on a slope creeps instead of sticking, as model A does anyway.
#[inline]
pub(super) fn evaluate(ctx: &mut ContactContext<'_>) {
    let w_r = rolling_velocity(ctx);
    let speed2 = w_r.norm_squared();
    let mu_f = ctx.pair.coefficients.rolling_friction * ctx.forces.friction_load.max(0.0);
    if speed2 == 0.0 || mu_f == 0.0 {
        return;
    }
    let speed = speed2.sqrt();
    let g = &ctx.geometry;
    // Change of |ω_r| per unit torque magnitude per second: R/I summed over
    // the particles (a wall does not turn).
    let wall = !g.radius_j.is_finite();
    let mobility = if wall {
        g.radius_i / g.inertia_i
    } else {
        // R_i/I_i + R_j/I_j over one division.
        let (a, b) = (g.inertia_i * g.radius_j, g.inertia_j * g.radius_i);
        (a + b) / (g.inertia_i * g.inertia_j)
    };
    // |τ|/|ω_r| per unit lever arm: μ_r·F_n/|ω_r|, or the cap's
    // CAP_FRACTION/(mobility·dt) once that is smaller (one contact removes
    // at most CAP_FRACTION of |ω_r| a step). The torque is
    // −(that)·R_i·ω_r, so ω̂_r itself is never formed.
    let per_speed = (mu_f / speed).min(CAP_FRACTION / (mobility * ctx.dt));
    ctx.forces.torque_i -= w_r * (per_speed * g.radius_i);
    if !wall {
        ctx.forces.torque_j += w_r * (per_speed * g.radius_j);
    }
}
