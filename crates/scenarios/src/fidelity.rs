//! The fidelity presets every scenario offers: the paper's set-up, the
//! calibration's `quick` one and a tiny `test` one for CI. Each scenario's
//! config says what a preset means for it (`CollapseConfig::preset`,
//! `ShearConfig::preset`, ...).

use serde::{Deserialize, Serialize};

/// Fidelity presets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Fidelity {
    /// The paper's box and 8 000 particles.
    Paper,
    /// A slice 50 mm (ten diameters) wide between real side walls that
    /// stands for the paper's 100 mm box (`represented_width`: the side
    /// walls' friction and rolling friction times 0.5), 4 000 particles,
    /// same box length and height, flow for at most 3.0 s, settled and at
    /// rest from 1e-9 J a particle: one geometry for every soil, the
    /// default for calibration (agreement with `paper` from cohesionless
    /// soil to 7.9 grain weights: `docs/explanations/collapse-fidelity.md`).
    Quick,
    /// A small periodic slice for CI.
    Test,
}
