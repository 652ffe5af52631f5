//! JKR cohesion as EDEM defines it (the paper's Eqs. 1-2).
//!
//! # Conventions
//!
//! γ is the *surface energy* (J/m²); the work of adhesion is `w = 2γ`. With
//! it, EDEM's law reads
//!
//! * `F(a) = 4E*a³/(3R*) − 4√(πγE*)·a^{3/2}` (positive repulsive),
//! * `δ(a) = a²/R* − √(4πγa/E*)`.
//!
//! Three numbers are called "the pull-off force" in the literature and they
//! differ:
//!
//! * `3πγR*` is the minimum of `F(a)` (the force needed to separate the pair
//!   under force control); LAMMPS's `jkr` uses this as `F_pulloff`
//!   ([`pull_off_force`]);
//! * `8/3·πγR*` is the attraction at zero overlap, `−F(δ = 0)`; the paper's
//!   Eq. 6 prints this value (without its sign);
//! * EDEM's manual prints `3/2·πγR*`. That is the classical JKR pull-off
//!   `3/2·π·w·R*` with the work of adhesion w written as γ; with EDEM's own
//!   law, where γ is the surface energy and `w = 2γ`, the minimum is
//!   `3/2·π·(2γ)·R* = 3πγR*`, twice the manual's number.
//!
//! The contact forms at δ = 0 on approach and is kept, attracting across a
//! gap, until δ falls below the break-off overlap `δ_c = δ(a_c) < 0`,
//! `a_c = [9πγR*²/(2E*)·(3/4 − 1/√2)]^{1/3}` (EDEM's definition); the
//! bonded state lives in [`crate::FLAG_JKR_BONDED`].
//!
//! # Solving a(δ)
//!
//! With `t = √a`, `δ(a)` becomes the depressed quartic
//! `t⁴ − R*c·t − R*δ = 0`, `c = √(4πγ/E*)`, solved in closed form by
//! Ferrari's method ([`contact_radius`]): one cube root, three square roots
//! (a trigonometric branch for deep gaps). The largest root is the stable
//! branch. The bench `jkr_contact_radius` measures it. The law itself
//! starts Newton's method from the previous step's radius, kept in the
//! contact history ([`contact_radius_near`]), and uses the closed form for
//! a new contact or near the end of the stable branch.
//!
//! # Damping and friction under cohesion
//!
//! Damping uses the JKR stiffness `S_n = 2E*a` in the Hertz-Mindlin damping
//! formula. The friction load is a choice ([`JkrFrictionLoad`]): EDEM limits
//! friction with the repulsive (Hertzian) part of the force,
//! `4E*a³/(3R*)`; LAMMPS (after Thornton 1991) uses `|F + 2·3πγR*|`, which
//! stays positive in tension. The default follows EDEM, since the paper's
//! calibration was made with it.

use serde::{Deserialize, Serialize};

use crate::constants::PairConstants;
use crate::context::HistoryNeeds;
use crate::context::{ContactContext, FLAG_JKR_BONDED};
use crate::hertz::HertzNormal;
use crate::law::ContactLaw;

/// Which normal load limits friction under cohesion.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum JkrFrictionLoad {
    /// EDEM: the repulsive part `4E*a³/(3R*)`. The default.
    #[default]
    RepulsivePart,
    /// LAMMPS / Thornton (1991): `|F_JKR + 2·F_pulloff|`, `F_pulloff = 3πγR*`.
    PullOffShifted,
}

/// JKR cohesion: replaces the Hertz elastic normal force while bonded.
///
/// Put it directly after [`HertzNormal`] in a stack: while bonded it
/// *replaces* the normal force, stiffness, contact radius and friction load
/// that the Hertz law wrote. With γ = 0 it does nothing, so the stack is
/// exactly Hertz-Mindlin.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct Jkr {
    /// Normal load used for the friction limit. Default: `RepulsivePart`.
    pub friction_load: JkrFrictionLoad,
}

/// Pull-off force `3πγR*` (N): the magnitude of the minimum of `F(a)`.
pub fn pull_off_force(gamma: f64, r_eff: f64) -> f64 {
    3.0 * std::f64::consts::PI * gamma * r_eff
}

/// JKR force `F(a)` (N, positive repulsive) for contact radius `a`.
#[inline]
pub fn force_from_radius(pair: &PairConstants, r_eff: f64, a: f64) -> f64 {
    // 4√(πγE*) = 2E*c with c = √(4πγ/E*).
    let e = pair.e_star;
    4.0 * e * a * a * a / (3.0 * r_eff) - 2.0 * e * pair.jkr_c * a * a.sqrt()
}

/// Overlap `δ(a) = a²/R* − c·√a` (m).
#[inline]
pub fn overlap_from_radius(pair: &PairConstants, r_eff: f64, a: f64) -> f64 {
    a * a / r_eff - pair.jkr_c * a.sqrt()
}

/// Break-off contact radius `a_c` (m).
#[inline]
pub fn break_off_radius(pair: &PairConstants, r_eff: f64) -> f64 {
    pair.jkr_ac_coef * crate::cbrt(r_eff * r_eff)
}

/// Break-off overlap `δ_c = δ(a_c)` (m, negative when γ > 0).
#[inline]
pub fn break_off_overlap(pair: &PairConstants, r_eff: f64) -> f64 {
    overlap_from_radius(pair, r_eff, break_off_radius(pair, r_eff))
}

/// Contact radius on the stable branch for overlap `delta` (m).
///
/// Closed form (Ferrari). Valid for `delta ≥ δ_min`, the minimum of `δ(a)`
/// (below every break-off overlap); below it returns the radius at `δ_min`.
/// With γ = 0 it is the Hertz radius `√(R*δ)`.
#[inline]
pub fn contact_radius(pair: &PairConstants, r_eff: f64, delta: f64) -> f64 {
    let c = pair.jkr_c;
    if c == 0.0 {
        return (r_eff * delta.max(0.0)).sqrt();
    }
    let rc = r_eff * c;
    // Resolvent cubic m³ + P·m + Q = 0 of t⁴ − R*c·t − R*δ = 0.
    let p = r_eff * delta;
    let q = -rc * rc / 8.0;
    let disc = q * q / 4.0 + p * p * p / 27.0;
    let m = if disc >= 0.0 {
        let u = crate::cbrt(-q / 2.0 + disc.sqrt());
        let v = -p / (3.0 * u);
        if p >= 0.0 {
            // m = u + v without cancellation: (u³ + v³)/(u² − uv + v²).
            -q / (u * u + p / 3.0 + v * v)
        } else {
            u + v
        }
    } else {
        // Three real roots (p < 0): the largest one.
        let r = (-p / 3.0).sqrt();
        let cos_arg = (-q / 2.0 / (r * r * r)).clamp(-1.0, 1.0);
        2.0 * r * (cos_arg.acos() / 3.0).cos()
    };
    let s = (2.0 * m).sqrt();
    let t = 0.5 * (s + (2.0 * rc / s - s * s).max(0.0).sqrt());
    t * t
}

/// Newton steps [`contact_radius_near`] takes before it gives up on its
/// guess: 4.
pub const NEWTON_STEPS: usize = 4;

/// The stable-branch contact radius for `delta`, started from `guess` (the
/// contact radius of the previous step, m; 0 for none), and its square root.
///
/// Newton's method on the quartic `g(t) = t⁴ − R*c·t − R*δ` in `t = √a`:
/// `g` is convex, so from any start on the stable branch (`g′ > 0`) the
/// iterates stay on it and converge quadratically. It stops once a step
/// moved `t` by less than 10⁻⁸ of itself (the next error is then below
/// rounding). A contact's radius changes little from one step to the next,
/// so one or two steps replace the closed form's chain of a cube root, three
/// square roots and five divisions. It falls back on [`contact_radius`]
/// without a guess, near the minimum of `δ(a)` (where `g′ → 0`: the guess's
/// `t³` below `R*c/2`, twice the minimum's) and when [`NEWTON_STEPS`] do
/// not converge. Either way the result agrees with the closed form to a few
/// units in the last place (tested).
#[inline]
pub fn contact_radius_near(pair: &PairConstants, r_eff: f64, delta: f64, guess: f64) -> (f64, f64) {
    let c = pair.jkr_c;
    let rc = r_eff * c;
    if c != 0.0 && guess > 0.0 {
        let rd = r_eff * delta;
        let mut t = guess.sqrt();
        for _ in 0..NEWTON_STEPS {
            let t3 = t * t * t;
            if 2.0 * t3 < rc {
                break;
            }
            let step = (t3 * t - rc * t - rd) / (4.0 * t3 - rc);
            t -= step;
            if step.abs() <= 1e-8 * t {
                return (t * t, t);
            }
        }
    }
    let a = contact_radius(pair, r_eff, delta);
    (a, a.sqrt())
}

impl ContactLaw for Jkr {
    fn history_needs(&self) -> HistoryNeeds {
        HistoryNeeds::NONE
    }

    fn max_gap(&self, pair: &PairConstants, r_eff: f64) -> f64 {
        if pair.jkr_c == 0.0 {
            0.0
        } else {
            (-break_off_overlap(pair, r_eff)).max(0.0)
        }
    }

    #[inline]
    fn evaluate(&self, ctx: &mut ContactContext<'_>) {
        if ctx.pair.jkr_c == 0.0 {
            return;
        }
        let delta = ctx.geometry.overlap;
        let r = ctx.geometry.r_eff;
        let bonded = if delta >= 0.0 {
            true
        } else {
            ctx.history.flags & FLAG_JKR_BONDED != 0 && delta >= break_off_overlap(ctx.pair, r)
        };
        if !bonded {
            ctx.history.flags &= !FLAG_JKR_BONDED;
            return;
        }
        ctx.history.flags |= FLAG_JKR_BONDED;
        let (a, sqrt_a) = contact_radius_near(ctx.pair, r, delta, ctx.history.contact_radius);
        let e = ctx.pair.e_star;
        let repulsive = 4.0 * e * a * a * a / (3.0 * r);
        let f = repulsive - 2.0 * e * ctx.pair.jkr_c * a * sqrt_a;
        let s_n = 2.0 * e * a;
        let damping = HertzNormal::damping(ctx, s_n);
        let load = match self.friction_load {
            JkrFrictionLoad::RepulsivePart => repulsive,
            JkrFrictionLoad::PullOffShifted => {
                (f + 2.0 * pull_off_force(ctx.pair.coefficients.surface_energy, r)).abs()
            }
        };
        let out = &mut ctx.forces;
        // Replace whatever a Hertz law before us wrote.
        out.normal_elastic = f;
        out.normal_damping = damping;
        out.friction_load = load;
        out.normal_stiffness = s_n;
        out.contact_radius = a;
        out.interacting = true;
    }
}
