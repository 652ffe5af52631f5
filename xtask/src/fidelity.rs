//! Arguments shared by the commands: `--fidelity`, `--model`, and those of
//! a command that runs one scenario once (`RunArgs`).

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
    calibration::read_json(p).with_context(|| format!("{}: not a {what}", p.display()))
}

/// Reads a soil model JSON (`scenarios::SoilModel`), or the paper's
/// optimum without a file.
pub fn load_model(path: Option<&std::path::Path>) -> anyhow::Result<scenarios::SoilModel> {
    match path {
        Some(p) => load_json(p, "soil model"),
        None => Ok(scenarios::SoilModel::default()),
    }
}

/// The arguments of a command that runs one scenario once (`collapse`,
/// `shear`).
#[derive(clap::Args)]
pub struct RunArgs {
    /// Fidelity preset.
    #[arg(long, value_enum, default_value_t = Level::Quick)]
    pub fidelity: Level,
    /// Soil model as JSON (scenarios::SoilModel); default: the paper's optimum.
    #[arg(long)]
    pub model: Option<std::path::PathBuf>,
    /// Seed of the particle factory.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The scenario's set-up as JSON (scenarios::CollapseConfig or
    /// ShearConfig), replacing the preset; `--fidelity` then only names it
    /// in the output.
    #[arg(long)]
    pub config: Option<std::path::PathBuf>,
    /// Print the preset's config as JSON (a template for `--config`) and exit.
    #[arg(long)]
    pub print_config: bool,
    /// Print the soil model as JSON (`--model`'s, else the paper's optimum:
    /// a template for `--model`) and exit.
    #[arg(long)]
    pub print_model: bool,
    /// Also write every observable, profiles included, to this JSON file.
    #[arg(long)]
    pub out: Option<std::path::PathBuf>,
}

impl RunArgs {
    /// The set-up to run: `--config` read and checked by `validate`, or the
    /// preset; `None` when `--print-config` printed the preset instead.
    pub fn setup<T, E>(
        &self,
        what: &str,
        preset: fn(Fidelity) -> T,
        validate: fn(&T) -> Result<(), E>,
    ) -> anyhow::Result<Option<T>>
    where
        T: serde::Serialize + serde::de::DeserializeOwned,
        E: std::error::Error + Send + Sync + 'static,
    {
        use anyhow::Context;
        let f = self.fidelity.preset();
        if self.print_model {
            println!("{}", serde_json::to_string_pretty(&load_model(self.model.as_deref())?)?);
            return Ok(None);
        }
        if self.print_config {
            println!("{}", serde_json::to_string_pretty(&preset(f))?);
            return Ok(None);
        }
        Ok(Some(match &self.config {
            Some(p) => {
                let c: T = load_json(p, what)?;
                validate(&c).with_context(|| format!("{}", p.display()))?;
                c
            }
            None => preset(f),
        }))
    }

    /// Writes every observable to `--out`, if given.
    pub fn write_out(&self, obs: &scenarios::Observables) -> anyhow::Result<()> {
        use anyhow::Context;
        if let Some(path) = &self.out {
            std::fs::write(path, serde_json::to_string_pretty(obs)?)
                .with_context(|| format!("writing {}", path.display()))?;
        }
        Ok(())
    }
}
