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

/// Reads a JSON file as `T`; errors name the file and say it is not a `what`.
pub fn load_json<T: serde::de::DeserializeOwned>(p: &std::path::Path, what: &str) -> anyhow::Result<T> {
    use anyhow::Context;
    let text = std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
    serde_json::from_str(&text).with_context(|| format!("{}: not a {what}", p.display()))
}

/// Reads a soil model JSON (`scenarios::SoilModel`), or the paper's
/// optimum without a file.
pub fn load_model(path: Option<&std::path::Path>) -> anyhow::Result<scenarios::SoilModel> {
    match path {
        Some(p) => load_json(p, "soil model"),
        None => Ok(scenarios::SoilModel::default()),
    }
}
