//! The standard stack: Hertz-Mindlin (no slip) + JKR + rolling resistance.

use serde::{Deserialize, Serialize};

use crate::capillary::CapillaryBridge;
use crate::constants::PairConstants;
use crate::context::ContactContext;
use crate::context::HistoryNeeds;
use crate::eepa::Eepa;
use crate::hertz::HertzNormal;
use crate::jkr::Jkr;
use crate::law::ContactLaw;
use crate::mindlin::MindlinTangential;
use crate::plastic::PlasticUnloading;
use crate::rolling::RollingResistance;

/// EDEM's "Hertz-Mindlin with JKR Cohesion" plus a rolling model, as one
/// serde-configurable law.
///
/// It evaluates `(HertzNormal, Jkr, PlasticUnloading, CapillaryBridge,
/// MindlinTangential, RollingResistance)` in that order; plasticity and the
/// liquid bridge are off by default and cost one branch each when off. Cohesion is off for a material pair whose surface energy
/// is zero. Downstream crates extend it by stacking:
/// `(HertzMindlinJkr, MyEffect)` is itself a [`ContactLaw`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct HertzMindlinJkr {
    /// JKR options. Default: EDEM's friction load.
    pub jkr: Jkr,
    /// Rolling resistance. Default: EDEM's constant directional torque.
    pub rolling: RollingResistance,
    /// Plastic unloading of the normal force. Default: off (λ_p = 0).
    pub plastic: PlasticUnloading,
    /// Capillary liquid bridge. Default: off (no liquid).
    pub capillary: CapillaryBridge,
    /// The Edinburgh elasto-plastic adhesion model, replacing the Hertz
    /// elastic force (`eepa.rs`; the pair's JKR surface energy must then be
    /// zero, and plastic unloading off). Default: off (and then not
    /// written, so the cache keys of models without it are unchanged).
    #[serde(default, skip_serializing_if = "Eepa::is_default")]
    pub eepa: Eepa,
}

impl HertzMindlinJkr {
    /// Checks the model's own parameters.
    pub fn validate(&self) -> Result<(), crate::ContactError> {
        self.rolling.validate()?;
        self.plastic.validate()?;
        self.eepa.validate()?;
        if self.eepa.is_on() && self.plastic.ratio > 0.0 {
            return Err(crate::ContactError::InvalidParameter {
                field: "eepa",
                value: self.plastic.ratio,
                reason: "EEPA has its own plasticity: set plastic.ratio to 0",
            });
        }
        self.capillary.validate()
    }
}

impl ContactLaw for HertzMindlinJkr {
    fn history_needs(&self) -> HistoryNeeds {
        self.rolling.history_needs().union(self.plastic.history_needs()).union(self.eepa.history_needs())
    }

    fn max_gap(&self, pair: &PairConstants, r_eff: f64) -> f64 {
        self.jkr.max_gap(pair, r_eff).max(self.capillary.max_gap(pair, r_eff))
    }

    fn as_standard(&self) -> Option<&HertzMindlinJkr> {
        Some(self)
    }

    // Always inlined: it is the body of the engine's contact loop, and a
    // call per contact cost ~10 % of the bed benchmark (perf).
    #[inline(always)]
    fn evaluate(&self, ctx: &mut ContactContext<'_>) {
        // With cohesion the JKR law sets every output the Hertz law would
        // (in contact it replaces them; in a gap Hertz adds nothing), so
        // Hertz is skipped: the same bits, two square roots fewer.
        if ctx.pair.jkr_c == 0.0 {
            HertzNormal.evaluate(ctx);
        }
        self.jkr.evaluate(ctx);
        self.plastic.evaluate(ctx);
        self.eepa.evaluate(ctx);
        self.capillary.evaluate(ctx);
        MindlinTangential.evaluate(ctx);
        self.rolling.evaluate(ctx);
    }
}
