//! `cargo xtask calibrate` and `cargo xtask run-job`: glue around
//! `calibration::calibrate`, with an indicatif progress bar.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context;
use calibration::{calibrate, run_job, write_report, Cache, CalibrationConfig, Progress, Runner};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};

use crate::fidelity::Level;

/// Arguments of `calibrate`.
#[derive(Args)]
pub struct Calibrate {
    /// Calibration config (JSON); default: the paper's values
    /// (data/calibration/paper.json holds the same).
    #[arg(long)]
    config: Option<PathBuf>,
    /// Fidelity of the collapse runs.
    #[arg(long, value_enum, default_value_t = Level::Quick)]
    fidelity: Level,
    /// Output directory for report.json, report.md and the plots.
    #[arg(long, default_value = "target/calibration")]
    out: PathBuf,
    #[command(flatten)]
    runs: CampaignArgs,
    /// Write missing runs of the next stage as job files here and stop
    /// (rerun after they ran, see docs/guides/batch.md).
    #[arg(long)]
    emit_jobs: Option<PathBuf>,
    /// Print the effective config as JSON and exit (a template to edit).
    #[arg(long)]
    print_config: bool,
}

/// How a campaign runs its simulations (`calibrate`, `repose-map`).
#[derive(Args)]
pub(crate) struct CampaignArgs {
    /// Simulations run at a time.
    #[arg(long, default_value_t = 2)]
    pub(crate) jobs: usize,
    /// Run cache directory (shared by every campaign).
    #[arg(long, default_value = "target/run-cache")]
    pub(crate) cache: PathBuf,
}

/// Arguments of `run-job`.
#[derive(Args)]
pub struct RunJob {
    /// The job file.
    file: PathBuf,
}

pub(crate) struct Bar {
    pub(crate) bar: ProgressBar,
}

impl Bar {
    /// A bar expecting `runs` runs (stages extend it).
    pub(crate) fn new(runs: u64) -> Self {
        let bar = ProgressBar::new(runs);
        bar.set_style(
            ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} runs, ETA {eta} — {msg}")
                .expect("template")
                .progress_chars("=> "),
        );
        Self { bar }
    }
}

impl Progress for Bar {
    fn stage(&self, name: &str, runs: usize) {
        let need = self.bar.position() + runs as u64;
        if need > self.bar.length().unwrap_or(0) {
            self.bar.set_length(need);
        }
        self.bar.set_message(name.to_string());
    }
    fn run_finished(&self, _cached: bool) {
        self.bar.inc(1);
    }
    fn message(&self, text: &str) {
        self.bar.println(format!("warning: {text}"));
    }
}

pub fn run(args: Calibrate) -> anyhow::Result<()> {
    let cfg = match &args.config {
        Some(p) => CalibrationConfig::load(p)?,
        None => CalibrationConfig::default(),
    };
    if args.print_config {
        println!("{}", serde_json::to_string_pretty(&cfg)?);
        return Ok(());
    }
    let t0 = Instant::now();
    // Expected runs: screening, path, a 4-factor Box-Behnken, verification.
    let estimate = cfg.screening.runs
        + cfg.screening.center_points
        + cfg.ascent.steps
        + 24
        + cfg.surface.center_points
        + cfg.verify.seeds;
    let progress = Bar::new(estimate as u64);
    let runner =
        Runner::new(Cache::open(&args.runs.cache)?, args.runs.jobs, &progress, args.emit_jobs.clone())?;
    let report = calibrate(&cfg, args.fidelity.preset(), &runner);
    progress.bar.finish_and_clear();
    let report = report?;
    let files = write_report(&report, &args.out)?;
    let stats = runner.stats();
    let seconds = t0.elapsed().as_secs_f64();
    let campaign = serde_json::json!({
        "wall_clock_seconds": seconds,
        "runs": stats,
        "cache_problems": runner.problems(),
        "jobs": args.runs.jobs,
    });
    std::fs::write(args.out.join("campaign.json"), serde_json::to_string_pretty(&campaign)?)
        .with_context(|| format!("writing {}", args.out.join("campaign.json").display()))?;
    let o = &report.optimum;
    println!(
        "calibrated ({} fidelity) in {seconds:.1} s: {} runs computed, {} from the cache",
        report.fidelity, stats.computed, stats.cached
    );
    for (k, v) in &o.settings {
        println!("  {k:<22} {v:.5e}");
    }
    println!(
        "  predicted {:.2}°, verified {:.2}° ± {:.2}° ({:.2} % from {}°)",
        o.predicted_deg,
        report.verification.mean_deg,
        report.verification.std_dev_deg,
        report.verification.deviation_from_target_percent,
        cfg.target_angle_deg
    );
    for f in &report.findings {
        println!("  ! {f}");
    }
    println!("report: {} ({} plots)", files.markdown.display(), files.plots.len());
    Ok(())
}

pub fn run_one(args: RunJob) -> anyhow::Result<()> {
    let computed = run_job(&args.file)?;
    println!("{}: {}", args.file.display(), if computed { "computed" } else { "already cached" });
    Ok(())
}
