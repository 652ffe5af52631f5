//! `cargo xtask collapse`: run the lateral-wall collapse once and print its observables.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use scenarios::{run_collapse, CollapseConfig};

use crate::fidelity::{load_json, load_model, Level};

/// Arguments of `collapse`.
#[derive(Args)]
pub struct Collapse {
    /// Fidelity preset.
    #[arg(long, value_enum, default_value_t = Level::Quick)]
    fidelity: Level,
    /// Soil model as JSON (scenarios::SoilModel); default: the paper's optimum.
    #[arg(long)]
    model: Option<PathBuf>,
    /// Seed of the particle factory.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Collapse set-up as JSON (scenarios::CollapseConfig), replacing the
    /// preset; `--fidelity` then only names it in the output.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Print the preset's config as JSON (a template for `--config`) and exit.
    #[arg(long)]
    print_config: bool,
    /// Also write every observable, profiles included (the surface and the
    /// angle history), to this JSON file.
    #[arg(long)]
    out: Option<PathBuf>,
}

pub fn run(args: Collapse) -> anyhow::Result<()> {
    let f = args.fidelity.preset();
    if args.print_config {
        println!("{}", serde_json::to_string_pretty(&CollapseConfig::preset(f))?);
        return Ok(());
    }
    let model = load_model(args.model.as_deref())?;
    let t0 = std::time::Instant::now();
    let cfg = match &args.config {
        Some(p) => {
            let c: CollapseConfig = load_json(p, "collapse config")?;
            c.validate().with_context(|| format!("{}", p.display()))?;
            c
        }
        None => CollapseConfig::preset(f),
    };
    let mut obs = run_collapse(&model, &cfg, args.seed)?;
    obs.provenance.fidelity =
        if args.config.is_some() { "custom".into() } else { format!("{f:?}").to_lowercase() };
    obs.scalar("wall_clock_seconds", t0.elapsed().as_secs_f64(), "s");
    if let Some(path) = &args.out {
        std::fs::write(path, serde_json::to_string_pretty(&obs)?)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    obs.profiles.clear();
    println!("{}", serde_json::to_string(&obs.scalars)?);
    Ok(())
}
