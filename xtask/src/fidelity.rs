//! The `--fidelity` argument shared by the commands.

use clap::ValueEnum;
use scenarios::Fidelity;

/// Fidelity preset names on the command line.
#[derive(Clone, Copy, ValueEnum)]
pub enum Level {
    /// The paper's sizes and particle counts.
    Paper,
    /// The calibration default: same particles, smaller or periodic domain.
    Quick,
    /// Tiny, for CI.
    Test,
}

impl Level {
    /// The scenarios preset.
    pub fn preset(self) -> Fidelity {
        match self {
            Level::Paper => Fidelity::Paper,
            Level::Quick => Fidelity::Quick,
            Level::Test => Fidelity::Test,
        }
    }
}
