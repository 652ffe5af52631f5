//! `cargo xtask`: the project's commands. Glue only; the logic lives in the
//! library crates. One module per command.

mod bench_bed;
mod bench_ceiling;
mod calibrate;
mod collapse;
mod compression;
mod discover_cmd;
mod fidelity;
mod paper_check;
mod repose_map;
mod schema;
mod shear;
mod verify_furrow;
mod wall_friction;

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
    /// The bed benchmark of bench/bed/README.md; prints one JSON object.
    BenchBed(bench_bed::BenchBed),
    /// What two threads reach here on perfectly parallel work (the
    /// machine's ceiling beside bench-bed's figure); prints one JSON object.
    BenchCeiling(bench_ceiling::BenchCeiling),
    /// Recompute every figure of the seed paper that its own tables determine.
    PaperCheck(paper_check::PaperCheck),
    /// Map the collapse's outcome against cohesion (the Bond number) at
    /// several moduli and rolling frictions, every angle definition.
    ReposeMap(repose_map::ReposeMap),
    /// Run the lateral-wall collapse once; prints its scalar observables.
    Collapse(collapse::Collapse),
    /// Run the direct shear test once; prints friction angle and cohesion.
    Shear(shear::Shear),
    /// Run the confined compression test once; prints loading and rebound strains.
    Compression(compression::Compression),
    /// Run the wall friction test once; prints the wall friction angle and adhesion.
    WallFriction(wall_friction::WallFriction),
    /// Simulate every experiment of a measurement set with a model and
    /// compare: residuals, z-scores, χ²/dof, plots.
    Compare(discover_cmd::ModelData),
    /// Fit a model's free parameters to every observable at once, with an
    /// identifiability report.
    Fit(discover_cmd::ModelData),
    /// At the fitted model, test each candidate effect the model lacks.
    Diagnose(discover_cmd::Diagnose),
    /// Stepwise selection of effects both ways (fit, drop what is no longer
    /// needed, diagnose, add the best candidate), then the rival forms and
    /// the experiments that would tell them apart.
    Discover(discover_cmd::DiscoverArgs),
    /// Simulate a measurement set from a truth model and add noise.
    Synth(discover_cmd::Synth),
    /// The JSON Schema of an input format (`--write`: all to schemas/ and
    /// the reference page; `--check`: fail when stale or a data file is invalid).
    Schema(schema::Schema),
}

fn main() -> anyhow::Result<()> {
    match Cli::parse().command {
        Command::Calibrate(args) => calibrate::run(args),
        Command::RunJob(args) => calibrate::run_one(args),
        Command::VerifyFurrow(args) => verify_furrow::run(args),
        Command::BenchBed(args) => bench_bed::run(args),
        Command::BenchCeiling(args) => bench_ceiling::run(args),
        Command::PaperCheck(args) => paper_check::run(args),
        Command::ReposeMap(args) => repose_map::run(args),
        Command::Collapse(args) => collapse::run(args),
        Command::Shear(args) => shear::run(args),
        Command::Compression(args) => compression::run(args),
        Command::WallFriction(args) => wall_friction::run(args),
        Command::Compare(args) => discover_cmd::compare(args),
        Command::Fit(args) => discover_cmd::fit(args),
        Command::Diagnose(args) => discover_cmd::diagnose(args),
        Command::Discover(args) => discover_cmd::discover(args),
        Command::Synth(args) => discover_cmd::synth(args),
        Command::Schema(args) => {
            let mut cli = <Cli as clap::CommandFactory>::command();
            schema::run(args, &schema::commands_page(&mut cli))
        }
    }
}
