//! `cargo xtask`: the project's commands. Glue only; the logic lives in the
//! library crates. One module per command.

mod bench_bed;
mod calibrate;
mod collapse;
mod fidelity;
mod paper_check;
mod shear;
mod verify_furrow;

use clap::{Parser, Subcommand};

/// Project commands.
#[derive(Parser)]
#[command(name = "xtask", about = "wet-soil-dem project commands")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Calibrate the soil model to the measured angle of repose: screening,
    /// steepest ascent, Box-Behnken, solve, verification.
    Calibrate(calibrate::Calibrate),
    /// Run the soil-bin furrow with calibrated parameters and compare it
    /// with a furrow measurement file.
    VerifyFurrow(verify_furrow::VerifyFurrow),
    /// Execute one job file written by `--emit-jobs` into its cache.
    RunJob(calibrate::RunJob),
    /// The bed benchmark of shared/bench/bed.md; prints one JSON object.
    BenchBed(bench_bed::BenchBed),
    /// Recompute every figure of the seed paper that its own tables determine.
    PaperCheck(paper_check::PaperCheck),
    /// Run the lateral-wall collapse once; prints its scalar observables.
    Collapse(collapse::Collapse),
    /// Run the direct shear test once; prints friction angle and cohesion.
    Shear(shear::Shear),
}

fn main() -> anyhow::Result<()> {
    match Cli::parse().command {
        Command::Calibrate(args) => calibrate::run(args),
        Command::RunJob(args) => calibrate::run_one(args),
        Command::VerifyFurrow(args) => verify_furrow::run(args),
        Command::BenchBed(args) => bench_bed::run(args),
        Command::PaperCheck(args) => paper_check::run(args),
        Command::Collapse(args) => collapse::run(args),
        Command::Shear(args) => shear::run(args),
    }
}
