//! A pendular liquid bridge between two wet partners: an attraction that
//! acts in contact and across a gap up to the bridge's rupture distance.
//!
//! Force (Willett, Adams, Johnson & Seville 2000, their closed-form fit for
//! equal spheres, with the Derjaguin radius R = 2R* for unequal spheres and
//! for a sphere on a wall):
//!
//! `F = 2π R σ cos θ / (1 + 2.1 S⁺ + 10 S⁺²)`, `S⁺ = (S/2)·√(R/V)`,
//!
//! where S ≥ 0 is the gap, σ the liquid's surface tension, θ the contact
//! angle and V the bridge volume. In contact (S ≤ 0) the force is the
//! zero-gap value `2π R σ cos θ`. Rupture distance (Lian, Thornton &
//! Adams 1993): `S_c = (1 + θ/2)·V^{1/3}`.
//!
//! A bridge forms when the partners touch and survives until the gap
//! exceeds `S_c`: two dry spheres approaching each other feel nothing
//! (hysteresis kept in [`FLAG_BRIDGE`]). The bridge volume is given as a
//! ratio to the cube of the smaller radius, `V = v·min(r_i, r_j)³`, so one
//! value serves any size distribution. The bridge's viscous force is not
//! modelled. While bridged, the attraction adds to the friction load (the
//! liquid presses the partners together as a normal load would).

use serde::{Deserialize, Serialize};

use crate::constants::PairConstants;
use crate::context::HistoryNeeds;
use crate::context::{ContactContext, FLAG_BRIDGE};
use crate::error::{non_negative, ContactError};
use crate::law::ContactLaw;

/// A capillary (pendular) liquid bridge; off when `volume_ratio` is 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct CapillaryBridge {
    /// Bridge volume over the cube of the smaller radius, v = V / r³
    /// (dimensionless). Default: 0 (no bridge).
    pub volume_ratio: f64,
    /// Surface tension of the liquid (N/m). Default: 0.072 (water, 25 °C).
    pub surface_tension: f64,
    /// Contact angle θ (rad). Default: 0 (fully wetting).
    pub contact_angle: f64,
}

impl Default for CapillaryBridge {
    fn default() -> Self {
        Self { volume_ratio: 0.0, surface_tension: 0.072, contact_angle: 0.0 }
    }
}

impl CapillaryBridge {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), ContactError> {
        non_negative("capillary.volume_ratio", self.volume_ratio)?;
        non_negative("capillary.surface_tension", self.surface_tension)?;
        if !(0.0..std::f64::consts::FRAC_PI_2).contains(&self.contact_angle) {
            return Err(ContactError::InvalidParameter {
                field: "capillary.contact_angle",
                value: self.contact_angle,
                reason: "must be in [0, pi/2) rad",
            });
        }
        Ok(())
    }

    /// Whether the bridge acts at all.
    #[inline]
    pub fn is_on(&self) -> bool {
        self.volume_ratio > 0.0 && self.surface_tension > 0.0
    }

    /// Bridge volume V (m³) between partners of radii `r_i`, `r_j`.
    #[inline]
    pub fn volume(&self, r_i: f64, r_j: f64) -> f64 {
        let r = r_i.min(r_j);
        self.volume_ratio * r * r * r
    }

    /// Rupture distance S_c (m) of a bridge of volume `v`.
    #[inline]
    pub fn rupture_distance(&self, v: f64) -> f64 {
        (1.0 + 0.5 * self.contact_angle) * crate::cbrt(v)
    }

    /// Attractive force magnitude (N, ≥ 0) at gap `gap` (m; ≤ 0 in contact)
    /// for Derjaguin radius `r` and volume `v`; 0 beyond rupture.
    #[inline]
    pub fn force(&self, gap: f64, r: f64, v: f64) -> f64 {
        let f0 = 2.0 * std::f64::consts::PI * r * self.surface_tension * self.contact_angle.cos();
        if gap <= 0.0 {
            return f0;
        }
        if gap > self.rupture_distance(v) {
            return 0.0;
        }
        let s = 0.5 * gap * (r / v).sqrt();
        f0 / (1.0 + 2.1 * s + 10.0 * s * s)
    }
}

impl ContactLaw for CapillaryBridge {
    fn history_needs(&self) -> HistoryNeeds {
        HistoryNeeds::NONE
    }

    fn max_gap(&self, _pair: &PairConstants, r_eff: f64) -> f64 {
        if !self.is_on() {
            return 0.0;
        }
        // min(r_i, r_j) ≤ 2R* for spheres (equal spheres: equality) and
        // = R* on a wall, so this bounds every rupture distance.
        let r = 2.0 * r_eff;
        self.rupture_distance(self.volume_ratio * r * r * r)
    }

    #[inline]
    fn evaluate(&self, ctx: &mut ContactContext<'_>) {
        if !self.is_on() {
            return;
        }
        let g = &ctx.geometry;
        let gap = -g.overlap;
        if gap <= 0.0 {
            ctx.history.flags |= FLAG_BRIDGE;
        }
        if ctx.history.flags & FLAG_BRIDGE == 0 {
            return;
        }
        let v = self.volume(g.radius_i, g.radius_j);
        let f = self.force(gap, 2.0 * g.r_eff, v);
        if f == 0.0 {
            ctx.history.flags &= !FLAG_BRIDGE;
            return;
        }
        let out = &mut ctx.forces;
        out.normal_elastic -= f;
        if gap <= 0.0 {
            out.friction_load += f;
        }
        out.interacting = true;
    }
}
