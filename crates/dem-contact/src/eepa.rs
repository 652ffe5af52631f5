//! The Edinburgh Elasto-Plastic Adhesion model (EEPA): plastic loading,
//! stiffer unloading, and an adhesion whose pull-off grows with the largest
//! overlap a contact has seen (stress-history dependent cohesion).
//!
//! References: Morrissey (2013), PhD thesis, University of Edinburgh;
//! Thakur, Morrissey, Sun, Chen & Ooi (2014), "Micromechanical analysis of
//! cohesive granular materials using the discrete element method with an
//! adhesive elasto-plastic contact model", Granular Matter 16, 383-400.
//!
//! With overlap δ > 0, the largest overlap δ_max, the exponent n = 3/2 (the
//! Hertzian form, so that the loading branch is the Hertz force), the
//! loading stiffness `k1 = 4/3·E*·√R*` and the unloading stiffness
//! `k2 = k1/(1 − λ_p)` (λ_p the contact plasticity ratio), the elastic
//! normal force is
//!
//! - loading, `δ ≥ δ_max`: `F = f0 + k1·δ^n`;
//! - unloading and reloading: `F = f0 + k2·(δ^n − δ_p^n)`, with the plastic
//!   overlap `δ_p = δ_max·λ_p^{1/n}` where the two branches meet at δ_max
//!   (`k2·(δ_max^n − δ_p^n) = k1·δ_max^n`);
//! - adhesive, once the unloading branch falls below it:
//!   `F = f0 − k_adh·δ^X`.
//!
//! The adhesive branch's exponent X (`tensile_exponent`) and its stiffness
//! follow from the largest pull-off, `f_min = f0 − 3/2·π·Δγ·a_max` with
//! `a_max = √(R*·δ_max)` the contact radius at δ_max: the unloading branch
//! reaches f_min at `δ_min = (δ_p^n + (f_min − f0)/k2)^{1/n}` and
//! `k_adh = (f0 − f_min)/δ_min^X`. So the pull-off grows with the square root
//! of the largest overlap: a contact pressed harder sticks harder. f0 ≤ 0
//! is the constant pull-off that acts from first touch; the contact ends at
//! zero overlap. With λ_p = 0, Δγ = 0 and f0 = 0 the law is exactly Hertz.
//!
//! In the stack (`HertzMindlinJkr::eepa`) it replaces the Hertz elastic
//! force after the Hertz law has run, keeping EDEM's normal damping with the
//! branch's stiffness; the JKR law must be off for the pair (its surface
//! energy zero): Δγ here is EEPA's own.

use serde::{Deserialize, Serialize};

use crate::context::{ContactContext, HistoryNeeds};
use crate::error::ContactError;
use crate::law::ContactLaw;

/// The loading exponent n (Hertzian).
const N: f64 = 1.5;

/// EEPA's parameters; off (exactly Hertz) when all three of
/// `plasticity_ratio`, `surface_energy` and `constant_pull_off` are zero.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct Eepa {
    /// Contact plasticity ratio λ_p = 1 − k1/k2 in [0, 0.95]. Default: 0.
    pub plasticity_ratio: f64,
    /// Surface energy Δγ of the adhesion (J/m², ≥ 0). Default: 0.
    pub surface_energy: f64,
    /// Constant pull-off force f0 (N, ≤ 0). Default: 0.
    pub constant_pull_off: f64,
    /// Exponent X of the adhesive branch, in [1, 5]. Default: 1.5.
    pub tensile_exponent: f64,
}

impl Default for Eepa {
    fn default() -> Self {
        Self { plasticity_ratio: 0.0, surface_energy: 0.0, constant_pull_off: 0.0, tensile_exponent: 1.5 }
    }
}

/// The force on one branch and its stiffness dF/dδ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EepaForce {
    /// Elastic normal force (N, positive repulsive).
    pub force: f64,
    /// Its derivative with respect to the overlap (N/m, ≥ 0 on the
    /// repulsive branches, the adhesive branch's magnitude otherwise).
    pub stiffness: f64,
}

impl Eepa {
    /// Largest accepted plasticity ratio (the unloading stiffness is
    /// `k1/(1 − λ_p)`: 20 times the loading one at 0.95).
    pub const MAX_RATIO: f64 = 0.95;

    /// Whether these are the defaults (off), for serde's
    /// `skip_serializing_if`: a stack without EEPA serializes as before.
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }

    /// Whether the law changes anything.
    pub fn is_on(&self) -> bool {
        self.plasticity_ratio > 0.0 || self.surface_energy > 0.0 || self.constant_pull_off < 0.0
    }

    /// Checks the parameters; the error names the field.
    pub fn validate(&self) -> Result<(), ContactError> {
        let bad = |field, value, reason| Err(ContactError::InvalidParameter { field, value, reason });
        if !(0.0..=Self::MAX_RATIO).contains(&self.plasticity_ratio) {
            return bad("eepa.plasticity_ratio", self.plasticity_ratio, "must be in [0, 0.95]");
        }
        if !(self.surface_energy.is_finite() && self.surface_energy >= 0.0) {
            return bad("eepa.surface_energy", self.surface_energy, "must be >= 0 J/m^2");
        }
        if !(self.constant_pull_off.is_finite() && self.constant_pull_off <= 0.0) {
            return bad("eepa.constant_pull_off", self.constant_pull_off, "must be <= 0 N (an attraction)");
        }
        if !(1.0..=5.0).contains(&self.tensile_exponent) {
            return bad("eepa.tensile_exponent", self.tensile_exponent, "must be in [1, 5]");
        }
        Ok(())
    }

    /// The elastic normal force at overlap `delta` > 0 after a largest
    /// overlap `delta_max` (≥ 0), for effective modulus `e_star` and radius
    /// `r_eff`; the module docs give the branches.
    pub fn force(&self, e_star: f64, r_eff: f64, delta: f64, delta_max: f64) -> EepaForce {
        let k1 = 4.0 / 3.0 * e_star * r_eff.sqrt();
        let f0 = self.constant_pull_off;
        if delta >= delta_max {
            return EepaForce { force: f0 + k1 * delta.powf(N), stiffness: N * k1 * delta.powf(N - 1.0) };
        }
        let k2 = k1 / (1.0 - self.plasticity_ratio);
        let dp_n = self.plasticity_ratio * delta_max.powf(N);
        let unload = k2 * (delta.powf(N) - dp_n);
        let f_min = f0 - 1.5 * std::f64::consts::PI * self.surface_energy * (r_eff * delta_max).sqrt();
        let dmin_n = dp_n + (f_min - f0) / k2;
        let x = self.tensile_exponent;
        // The branch below the unloading one, relative to f0: the adhesive
        // branch through (δ_min, f_min); none when the unloading branch
        // cannot reach f_min before δ = 0 (it may then pull to δ = 0, as
        // with λ_p = 0, where it never pulls); zero (no tension beyond f0)
        // without surface energy.
        let (below, below_stiffness) = if f_min >= f0 {
            (0.0, 0.0)
        } else if dmin_n > 0.0 {
            let k_adh = (f0 - f_min) / dmin_n.powf(x / N);
            (-k_adh * delta.powf(x), x * k_adh * delta.powf(x - 1.0))
        } else {
            (f64::NEG_INFINITY, 0.0)
        };
        if unload >= below {
            EepaForce { force: f0 + unload, stiffness: N * k2 * delta.powf(N - 1.0) }
        } else {
            EepaForce { force: f0 + below, stiffness: below_stiffness }
        }
    }
}

impl ContactLaw for Eepa {
    fn history_needs(&self) -> HistoryNeeds {
        HistoryNeeds { max_overlap: self.is_on(), ..HistoryNeeds::NONE }
    }

    /// Replaces the Hertz elastic force the stack wrote before it with
    /// EEPA's, and damps with the branch's stiffness.
    #[inline]
    fn evaluate(&self, ctx: &mut ContactContext<'_>) {
        let delta = ctx.geometry.overlap;
        if !self.is_on() || delta <= 0.0 {
            return;
        }
        let (e, r) = (ctx.pair.e_star, ctx.geometry.r_eff);
        let d_max = ctx.history.max_overlap.max(delta);
        ctx.history.max_overlap = d_max;
        let hertz = 4.0 / 3.0 * e * r.sqrt() * delta * delta.sqrt();
        let f = self.force(e, r, delta, d_max);
        let s_hertz = 2.0 * e * (r * delta).sqrt();
        let damping_hertz = crate::hertz::HertzNormal::damping(ctx, s_hertz);
        let damping = crate::hertz::HertzNormal::damping(ctx, f.stiffness);
        let out = &mut ctx.forces;
        out.normal_elastic += f.force - hertz;
        out.normal_damping += damping - damping_hertz;
        // EDEM's friction load for an adhesive law: the repulsive part.
        out.friction_load = (out.friction_load + f.force.max(0.0) - hertz).max(0.0);
        out.normal_stiffness = f.stiffness;
        out.interacting = true;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const E: f64 = 5e6;
    const R: f64 = 1.25e-3;

    fn k1() -> f64 {
        4.0 / 3.0 * E * R.sqrt()
    }

    fn law(ratio: f64, gamma: f64, f0: f64) -> Eepa {
        Eepa { plasticity_ratio: ratio, surface_energy: gamma, constant_pull_off: f0, ..Eepa::default() }
    }

    #[test]
    fn off_it_is_the_hertz_force_on_every_branch() {
        let l = Eepa::default();
        assert!(!l.is_on());
        for (d, dmax) in [(1e-5, 1e-5), (2e-5, 1e-5), (0.5e-5, 1e-5)] {
            let f = l.force(E, R, d, dmax);
            let hertz = k1() * d * d.sqrt();
            assert!((f.force - hertz).abs() <= 1e-12 * hertz, "{d}: {} vs {hertz}", f.force);
        }
    }

    #[test]
    fn loading_is_plastic_hertz_and_unloading_meets_it_at_the_largest_overlap() {
        let l = law(0.6, 0.0, 0.0);
        let dmax = 2e-5;
        let load = l.force(E, R, dmax, dmax).force;
        assert!((load - k1() * dmax.powf(1.5)).abs() <= 1e-12 * load);
        let just_below = l.force(E, R, dmax * (1.0 - 1e-9), dmax).force;
        assert!((just_below - load).abs() < 1e-6 * load, "continuous at δ_max: {just_below} vs {load}");
        // The unloading branch is k2 = k1/(1 − λ_p) steep and reaches zero at
        // δ_p = δ_max·λ_p^{2/3}, where the contact no longer pushes.
        let dp = dmax * 0.6f64.powf(1.0 / 1.5);
        assert!(l.force(E, R, dp * 1.000001, dmax).force > 0.0);
        assert_eq!(l.force(E, R, dp * 0.999999, dmax).force, 0.0, "no tension without surface energy");
        let s = l.force(E, R, 0.9 * dmax, dmax).stiffness;
        let expect = 1.5 * k1() / 0.4 * (0.9 * dmax).sqrt();
        assert!((s - expect).abs() < 1e-9 * expect);
    }

    #[test]
    fn the_pull_off_grows_with_the_square_root_of_the_largest_overlap() {
        let (gamma, f0) = (1.5, -1e-4);
        let l = law(0.5, gamma, f0);
        let pull_off = |dmax: f64| {
            (1..4000)
                .map(|i| l.force(E, R, dmax * i as f64 / 4000.0, dmax).force)
                .fold(f64::INFINITY, f64::min)
        };
        for dmax in [1e-5, 4e-5] {
            let expect = f0 - 1.5 * std::f64::consts::PI * gamma * (R * dmax).sqrt();
            let got = pull_off(dmax);
            assert!((got - expect).abs() < 2e-3 * expect.abs(), "δ_max {dmax}: {got} vs {expect}");
        }
        let ratio = (pull_off(4e-5) - f0) / (pull_off(1e-5) - f0);
        assert!((ratio - 2.0).abs() < 5e-3, "four times the overlap, twice the adhesion: {ratio}");
        // The adhesive branch meets the unloading one at δ_min, and at
        // δ → 0 it returns to the constant pull-off.
        let dmax = 1e-5;
        let f_min = f0 - 1.5 * std::f64::consts::PI * gamma * (R * dmax).sqrt();
        let k2 = k1() / 0.5;
        let dmin = (0.5 * dmax.powf(1.5) + (f_min - f0) / k2).powf(1.0 / 1.5);
        let (a, b) = (
            l.force(E, R, dmin * (1.0 + 1e-10), dmax).force,
            l.force(E, R, dmin * (1.0 - 1e-10), dmax).force,
        );
        assert!(
            (a - f_min).abs() < 1e-6 * f_min.abs() && (b - f_min).abs() < 1e-6 * f_min.abs(),
            "{a} {b} {f_min}"
        );
        assert!((l.force(E, R, 1e-12, dmax).force - f0).abs() < 1e-6 * f0.abs());
    }

    #[test]
    fn the_energy_lost_in_a_cycle_is_the_area_between_the_branches() {
        let (ratio, dmax) = (0.4, 3e-5);
        let l = law(ratio, 0.0, 0.0);
        // Trapezoid rule over the loading and unloading paths.
        let n = 200_000;
        let h = dmax / n as f64;
        let work = |largest: f64| -> f64 {
            (0..n)
                .map(|i| {
                    let (a, b) = (i as f64 * h, (i + 1) as f64 * h);
                    let fa = if a > 0.0 { l.force(E, R, a, largest.max(a)).force } else { 0.0 };
                    0.5 * h * (fa + l.force(E, R, b, largest.max(b)).force)
                })
                .sum()
        };
        let (w_load, w_unload) = (work(0.0), work(dmax));
        let k2 = k1() / (1.0 - ratio);
        let dp = dmax * ratio.powf(1.0 / 1.5);
        let closed_load = k1() * dmax.powf(2.5) / 2.5;
        let closed_unload = k2 * ((dmax.powf(2.5) - dp.powf(2.5)) / 2.5 - dp.powf(1.5) * (dmax - dp));
        assert!((w_load - closed_load).abs() < 1e-6 * closed_load, "{w_load} {closed_load}");
        assert!((w_unload - closed_unload).abs() < 1e-5 * closed_unload, "{w_unload} {closed_unload}");
        assert!(w_load > w_unload, "a cycle dissipates");
    }

    #[test]
    fn bad_parameters_name_their_field() {
        let field = |l: Eepa| match l.validate() {
            Err(ContactError::InvalidParameter { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        assert_eq!(field(law(0.99, 0.0, 0.0)), "eepa.plasticity_ratio");
        assert_eq!(field(law(0.5, -1.0, 0.0)), "eepa.surface_energy");
        assert_eq!(field(law(0.5, 0.0, 1e-3)), "eepa.constant_pull_off");
        assert_eq!(field(Eepa { tensile_exponent: 0.5, ..law(0.5, 1.0, 0.0) }), "eepa.tensile_exponent");
        let both = crate::HertzMindlinJkr {
            eepa: law(0.5, 1.0, 0.0),
            plastic: crate::PlasticUnloading { ratio: 0.3 },
            ..Default::default()
        };
        assert!(both.validate().is_err(), "EEPA and plastic unloading are one or the other");
    }
}
