//! Arguments shared by the commands: `--fidelity` and `--model`.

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

/// Reads a soil model JSON (`scenarios::SoilModel`), or the paper's
/// optimum without a file.
pub fn load_model(path: Option<&std::path::Path>) -> anyhow::Result<scenarios::SoilModel> {
    use anyhow::Context;
    match path {
        Some(p) => {
            let text = std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
            serde_json::from_str(&text).with_context(|| format!("{}: not a soil model", p.display()))
        }
        None => Ok(scenarios::SoilModel::default()),
    }
}
