//! Rolling resistance: EDEM's constant directional torque and the
//! elastic-plastic spring-dashpot (EPSD) model.
//!
//! Both act on the *rolling* part of the relative angular velocity,
//! `ω_r = ω_rel − (ω_rel·n)n`: spin about the normal (twisting) is not
//! rolling and is left free, as in LAMMPS's `rolling sds` and EPSD.

pub(crate) mod constant_torque;
mod epsd;

pub use epsd::{EpsdParams, EpsdStiffness};

use serde::{Deserialize, Serialize};

use crate::context::HistoryNeeds;
use crate::context::{ContactContext, Vec3};
use crate::law::ContactLaw;

/// Which rolling resistance model a contact uses.
///
/// The rolling friction coefficient μ_r comes from the pair coefficients.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(tag = "model", rename_all = "snake_case")]
pub enum RollingResistance {
    /// No rolling resistance.
    None,
    /// EDEM's "constant directional torque" (type A of Ai et al. 2011):
    /// `τ_i = −μ_r·F_n·R_i·ω̂_r`, each particle with its own lever arm. The
    /// default, as in EDEM's Hertz-Mindlin.
    #[default]
    ConstantTorque,
    /// Elastic-plastic spring-dashpot (EDEM's "type C", Ai et al. 2011).
    Epsd(EpsdParams),
}

/// The rolling part of the relative angular velocity.
#[inline]
pub(crate) fn rolling_velocity(ctx: &ContactContext<'_>) -> Vec3 {
    let n = ctx.geometry.normal;
    let w = ctx.kinematics.omega_rel;
    w - n * w.dot(&n)
}

impl ContactLaw for RollingResistance {
    fn history_needs(&self) -> HistoryNeeds {
        HistoryNeeds { rolling: matches!(self, RollingResistance::Epsd(_)), ..HistoryNeeds::NONE }
    }

    #[inline]
    fn evaluate(&self, ctx: &mut ContactContext<'_>) {
        if !ctx.forces.interacting {
            ctx.history.rolling = Vec3::zeros();
            return;
        }
        match self {
            RollingResistance::None => {}
            RollingResistance::ConstantTorque => constant_torque::evaluate(ctx),
            RollingResistance::Epsd(p) => epsd::evaluate(p, ctx),
        }
    }
}

impl RollingResistance {
    /// Checks the model's own parameters.
    pub fn validate(&self) -> Result<(), crate::ContactError> {
        match self {
            RollingResistance::Epsd(p) => p.validate(),
            _ => Ok(()),
        }
    }
}
