//! `cargo xtask verify-furrow`: the soil-bin furrow with the calibrated
//! parameters against a furrow measurement file.

use std::path::PathBuf;

use calibration::{
    load_params, verify_furrow, write_furrow_report, Cache, FurrowMeasurement, Runner, Silent,
};
use clap::Args;

use crate::fidelity::Level;

/// Arguments of `verify-furrow`.
#[derive(Args)]
pub struct VerifyFurrow {
    /// Calibrated parameters: a calibration report.json or a soil model
    /// JSON; default: target/calibration/report.json if it exists, else the
    /// paper's optimum.
    #[arg(long)]
    params: Option<PathBuf>,
    /// Furrow measurement file.
    #[arg(long, default_value = "data/measurements/furrow_example.json")]
    measured: PathBuf,
    /// Fidelity of the furrow runs.
    #[arg(long, value_enum, default_value_t = Level::Quick)]
    fidelity: Level,
    /// Output directory.
    #[arg(long, default_value = "target/verify-furrow")]
    out: PathBuf,
    /// Seeds (replicate runs).
    #[arg(long, default_value_t = 1)]
    seeds: usize,
    /// Threads for the runs (one run uses them all; several seeds share them).
    #[arg(long, default_value_t = 2)]
    jobs: usize,
    /// Run cache directory.
    #[arg(long, default_value = "target/run-cache")]
    cache: PathBuf,
}

pub fn run(args: VerifyFurrow) -> anyhow::Result<()> {
    let default = PathBuf::from("target/calibration/report.json");
    let model = match (&args.params, default.exists()) {
        (Some(p), _) => load_params(p)?,
        (None, true) => load_params(&default)?,
        (None, false) => {
            eprintln!("no --params and no {}: using the paper's optimum", default.display());
            scenarios::SoilModel::default()
        }
    };
    let measured = FurrowMeasurement::load(&args.measured)?;
    if measured.example {
        eprintln!("note: {} is an EXAMPLE, not a measurement", args.measured.display());
    }
    let t0 = std::time::Instant::now();
    let runner = Runner::new(Cache::open(&args.cache)?, args.jobs, &Silent, None)?;
    let report = verify_furrow(&model, &measured, args.fidelity.preset(), args.seeds, &runner)?;
    let files = write_furrow_report(&report, &args.out)?;
    println!(
        "furrow ({} fidelity, {:.1} s): width error {:.2} %, depth error {:.2} %, comprehensive (Eq. 8) {:.2} %, draught {:.2} N",
        report.fidelity,
        t0.elapsed().as_secs_f64(),
        report.width_error_percent,
        report.depth_error_percent,
        report.comprehensive_error_percent,
        report.draught_force_n
    );
    for s in &report.stations {
        println!(
            "  x = {:.3} m: W {:.1} mm (measured {:.1}), D {:.1} mm (measured {:.1})",
            s.simulated_x_m,
            s.simulated_width_mm,
            s.measured.width_mm,
            s.simulated_depth_mm,
            s.measured.depth_mm
        );
    }
    println!("report: {}", files.markdown.display());
    Ok(())
}
