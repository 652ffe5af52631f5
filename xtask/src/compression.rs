//! `cargo xtask compression`: run the confined compression test once and
//! print its observables (loading strain per stage, rebound).

use scenarios::{run_compression, CompressionConfig};

use crate::fidelity::{load_model, RunArgs};

/// Arguments of `compression` (`--out` also writes the strain profile).
#[derive(clap::Args)]
pub struct Compression {
    #[command(flatten)]
    run: RunArgs,
}

pub fn run(args: Compression) -> anyhow::Result<()> {
    let a = args.run;
    let Some(cfg) = a.setup("compression config", CompressionConfig::preset, CompressionConfig::validate)?
    else {
        return Ok(());
    };
    let model = load_model(a.model.as_deref())?;
    let t0 = std::time::Instant::now();
    let mut obs = run_compression(&model, &cfg, a.seed)?;
    obs.scalar("wall_clock_seconds", t0.elapsed().as_secs_f64(), "s");
    a.write_out(&obs)?;
    println!("{}", serde_json::to_string(&obs.scalars)?);
    let strain = &obs.profiles["loading_strain"];
    for (s, e) in strain.x.iter().zip(&strain.y) {
        println!("  {:.1} kPa: strain {:.4} %", s / 1e3, 100.0 * e);
    }
    Ok(())
}
