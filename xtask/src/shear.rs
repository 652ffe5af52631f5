//! `cargo xtask shear`: run the direct shear test once and print its
//! observables (friction angle, cohesion, peak stresses).

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use scenarios::{run_shear, ShearConfig};

use crate::fidelity::{load_json, load_model, Level};

/// Arguments of `shear`.
#[derive(Args)]
pub struct Shear {
    /// Fidelity preset.
    #[arg(long, value_enum, default_value_t = Level::Quick)]
    fidelity: Level,
    /// Soil model as JSON (scenarios::SoilModel); default: the paper's optimum.
    #[arg(long)]
    model: Option<PathBuf>,
    /// Seed of the particle factory.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Shear set-up as JSON (scenarios::ShearConfig), replacing the preset;
    /// `--fidelity` then only names it in the output.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Print the preset's config as JSON (a template for `--config`) and exit.
    #[arg(long)]
    print_config: bool,
    /// Also write every observable, profiles included (the shear curves),
    /// to this JSON file.
    #[arg(long)]
    out: Option<PathBuf>,
}

pub fn run(args: Shear) -> anyhow::Result<()> {
    let f = args.fidelity.preset();
    if args.print_config {
        println!("{}", serde_json::to_string_pretty(&ShearConfig::preset(f))?);
        return Ok(());
    }
    let model = load_model(args.model.as_deref())?;
    let cfg = match &args.config {
        Some(p) => {
            let c: ShearConfig = load_json(p, "shear config")?;
            c.validate().with_context(|| format!("{}", p.display()))?;
            c
        }
        None => ShearConfig::preset(f),
    };
    let t0 = std::time::Instant::now();
    let mut obs = run_shear(&model, &cfg, args.seed)?;
    obs.scalar("wall_clock_seconds", t0.elapsed().as_secs_f64(), "s");
    if let Some(path) = &args.out {
        std::fs::write(path, serde_json::to_string_pretty(&obs)?)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    println!("{}", serde_json::to_string(&obs.scalars)?);
    let peaks = &obs.profiles["peak_shear_stress"];
    for (s, t) in peaks.x.iter().zip(&peaks.y) {
        println!("  normal {:.0} kPa: peak shear {:.2} kPa", s / 1e3, t / 1e3);
    }
    Ok(())
}
