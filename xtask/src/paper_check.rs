//! `cargo xtask paper-check`: recompute the seed paper's figures from its tables.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;

/// Arguments of `paper-check`.
#[derive(Args)]
pub struct PaperCheck {
    /// Directory with paper.json and the Table 6 CSV.
    #[arg(long, default_value = "data/paper")]
    data: PathBuf,
    /// Also write every check as JSON here.
    #[arg(long)]
    json: Option<PathBuf>,
}

pub fn run(args: PaperCheck) -> anyhow::Result<()> {
    let data = paper_check::load(&args.data).context("loading the paper's data")?;
    let checks = paper_check::run_checks(&data);
    print!("{}", paper_check::render(&checks));
    if let Some(path) = args.json {
        let text = serde_json::to_string_pretty(&checks)?;
        std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(())
}
