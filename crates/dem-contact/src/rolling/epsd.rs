//! Elastic-plastic spring-dashpot rolling resistance (Ai et al. 2011).

use serde::{Deserialize, Serialize};

use crate::context::ContactContext;

use super::rolling_velocity;

/// How the rolling stiffness k_r is set.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum EpsdStiffness {
    /// `k_r = 2.25·S_n·μ_r²·R*²` (Wensrich & Katterfeld 2012; LIGGGHTS
    /// `epsd2`). The default.
    #[default]
    WensrichKatterfeld,
    /// `k_r = S_t·R*²` with `S_t = 8G*a` (Iwashita & Oda 1998, as used by
    /// Ai et al. 2011).
    IwashitaOda,
}

/// Parameters of the EPSD rolling model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct EpsdParams {
    /// Rolling stiffness rule. Default: `WensrichKatterfeld`.
    pub stiffness: EpsdStiffness,
    /// Rolling damping ratio η_r; the dashpot is `C_r = 2η_r√(I_r·k_r)`.
    /// Default: 0.3 (Ai et al. 2011).
    pub damping_ratio: f64,
    /// Factor f on the dashpot while the moment sits on its plastic limit.
    /// Default: 0 (Ai et al.'s choice: no damping at full mobilisation).
    pub plastic_damping_factor: f64,
}

impl Default for EpsdParams {
    fn default() -> Self {
        Self { stiffness: EpsdStiffness::WensrichKatterfeld, damping_ratio: 0.3, plastic_damping_factor: 0.0 }
    }
}

/// Spring moment `M_k ← M_k − k_r·ω_r·dt` (rotated with the contact),
/// limited to `M_m = μ_r·R*·F_n`, plus the dashpot `−C_r·ω_r`. The moment
/// acts on i; its opposite on j.
pub(super) fn evaluate(p: &EpsdParams, ctx: &mut ContactContext<'_>) {
    let g = ctx.geometry;
    let n = g.normal;
    let mu_r = ctx.pair.coefficients.rolling_friction;
    let r2 = g.r_eff * g.r_eff;
    let k_r = match p.stiffness {
        EpsdStiffness::WensrichKatterfeld => 2.25 * ctx.forces.normal_stiffness * mu_r * mu_r * r2,
        EpsdStiffness::IwashitaOda => 8.0 * ctx.pair.g_star * ctx.forces.contact_radius * r2,
    };
    let w_r = rolling_velocity(ctx);

    let mut m = ctx.history.rolling;
    let len2 = m.norm_squared();
    if len2 > 0.0 {
        m -= n * m.dot(&n);
        let new2 = m.norm_squared();
        if new2 > 0.0 {
            m *= (len2 / new2).sqrt();
        }
    }
    m -= w_r * (k_r * ctx.dt);
    let limit = mu_r * g.r_eff * ctx.forces.friction_load.max(0.0);
    let m2 = m.norm_squared();
    let plastic = m2 > limit * limit;
    if plastic {
        m *= if m2 > 0.0 { limit / m2.sqrt() } else { 0.0 };
    }

    let roll_inertia = |i: f64, mass: f64, r: f64| i + mass * r * r;
    let ii = roll_inertia(g.inertia_i, g.mass_i, g.radius_i);
    let i_r = if g.radius_j.is_finite() {
        let ij = roll_inertia(g.inertia_j, g.mass_j, g.radius_j);
        ii * ij / (ii + ij)
    } else {
        ii
    };
    let mut c_r = 2.0 * p.damping_ratio * (i_r * k_r).sqrt();
    if plastic {
        c_r *= p.plastic_damping_factor;
    }
    ctx.history.rolling = m;
    let torque = m - w_r * c_r;
    ctx.forces.torque_i += torque;
    ctx.forces.torque_j -= torque;
}

impl EpsdParams {
    /// Checks the fields; the error names the first bad one.
    pub fn validate(&self) -> Result<(), crate::ContactError> {
        crate::error::non_negative("damping_ratio", self.damping_ratio)?;
        let f = self.plastic_damping_factor;
        if !(0.0..=1.0).contains(&f) {
            return Err(crate::ContactError::InvalidParameter {
                field: "plastic_damping_factor",
                value: f,
                reason: "must lie in [0, 1]",
            });
        }
        Ok(())
    }
}
