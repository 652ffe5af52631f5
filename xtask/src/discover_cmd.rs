//! `cargo xtask compare | fit | diagnose | discover | synth`: the
//! comparison and diagnosis layer (crate `discovery`) on the command line.

use std::path::{Path, PathBuf};

use anyhow::Context;
use calibration::{Cache, Runner};
use clap::{Args, ValueEnum};
use discovery::synth::Plan;
use discovery::{
    report, ClosedForm, DiagnoseOptions, DiscoverOptions, Engine, FitOptions, MeasurementSet, ModelSpec,
    Noise, ProposeOptions, Registry, Simulator,
};

use crate::calibrate::Bar;
use crate::fidelity::Level;

/// What simulates the experiments.
#[derive(Clone, Copy, ValueEnum)]
pub enum SimulatorKind {
    /// The DEM engine (cached runs).
    Engine,
    /// The closed-form surrogate: milliseconds, for learning the workflow
    /// and testing the statistics; not a soil model.
    ClosedForm,
}

/// Arguments every command shares.
#[derive(Args)]
pub struct Common {
    /// Simulator.
    #[arg(long, value_enum, default_value_t = SimulatorKind::Engine)]
    simulator: SimulatorKind,
    /// Fidelity of the engine's scenarios.
    #[arg(long, value_enum, default_value_t = Level::Quick)]
    fidelity: Level,
    /// Replicate seeds per point (1..=N).
    #[arg(long, default_value_t = 3)]
    seeds: u64,
    /// Simulations run at a time.
    #[arg(long, default_value_t = 2)]
    jobs: usize,
    /// Run cache directory.
    #[arg(long, default_value = "target/run-cache")]
    cache: PathBuf,
    /// Finite-difference step of the fit, as a fraction of each range
    /// (engine runs are chaotic: a step small against their scatter makes
    /// the Jacobian noisy and the intervals too narrow).
    #[arg(long, default_value_t = 0.02)]
    fd_step: f64,
    /// Also compute profile-likelihood intervals of the fitted parameters
    /// (10-20 more simulation points per parameter; fit, diagnose and
    /// discover; not for the likelihood-ratio refits of candidates;
    /// compare fits nothing and ignores it).
    #[arg(long)]
    profile: bool,
}

impl Common {
    fn fit_options(&self, seeds: &[u64]) -> FitOptions {
        FitOptions { seeds: seeds.to_vec(), step: self.fd_step, profile: self.profile, ..Default::default() }
    }
}

/// Arguments of `compare`, `fit` and `discover`.
#[derive(Args)]
pub struct ModelData {
    /// Model file (effects, parameters, free ranges).
    #[arg(long, default_value = "data/discovery/base_model.json")]
    model: PathBuf,
    /// Measurement set.
    #[arg(long, default_value = "data/measurements/paper.json")]
    data: PathBuf,
    /// Output directory.
    #[arg(long, default_value = "target/discovery")]
    out: PathBuf,
    /// Family-wise significance level of the candidate tests.
    #[arg(long, default_value_t = 0.05)]
    alpha: f64,
    #[command(flatten)]
    common: Common,
}

/// Arguments of `discover`.
#[derive(Args)]
pub struct DiscoverArgs {
    #[command(flatten)]
    inner: ModelData,
    /// Evidence margin for rival forms (AIC units): forms within it of the
    /// best are reported as not distinguishable.
    #[arg(long, default_value_t = 2.0)]
    rival_margin: f64,
    /// Skip the rival search (and so the proposals).
    #[arg(long)]
    no_rivals: bool,
    /// Slack of the rival screen (AIC units): a swap whose first-order
    /// ΔAIC exceeds the margin by more than this, or than the first-order
    /// error on the effect it replaces, is not refitted.
    #[arg(long, default_value_t = 4.0, conflicts_with = "refit_every_rival")]
    rival_screen: f64,
    /// Refit every swap of the rival search (no first-order screen) and fit
    /// each in full (no coarse fit first).
    #[arg(long)]
    refit_every_rival: bool,
    /// Iterations of a swap's coarse fit (Levenberg-Marquardt, no
    /// refinement): only a swap whose coarse ΔAIC lies within the margin
    /// plus the screen's tolerance is then fitted in full.
    #[arg(long, default_value_t = 6, conflicts_with = "refit_every_rival")]
    rival_coarse_iterations: usize,
    /// Relative uncertainty with which you would measure a proposed
    /// experiment (one standard deviation).
    #[arg(long, default_value_t = 0.03)]
    proposal_relative: f64,
    /// Uncertainty of a proposed angle measurement (deg).
    #[arg(long, default_value_t = 1.0)]
    proposal_angle_deg: f64,
    /// Candidate experiments to propose from (a plan file, as `synth`
    /// takes); default: the catalogue built from the measurement set.
    #[arg(long)]
    proposals: Option<PathBuf>,
    /// How many experiments to propose.
    #[arg(long, default_value_t = 3)]
    proposal_top: usize,
}

/// Arguments of `diagnose`.
#[derive(Args)]
pub struct Diagnose {
    /// Model file.
    #[arg(long, default_value = "data/discovery/base_model.json")]
    model: PathBuf,
    /// Measurement set.
    #[arg(long, default_value = "data/measurements/paper.json")]
    data: PathBuf,
    /// Where the diagnosis JSON goes.
    #[arg(long, default_value = "target/discovery/diagnosis.json")]
    json: PathBuf,
    /// Family-wise significance level.
    #[arg(long, default_value_t = 0.05)]
    alpha: f64,
    #[command(flatten)]
    common: Common,
}

/// Arguments of `synth`.
#[derive(Args)]
pub struct Synth {
    /// The truth model (base plus hidden effects).
    #[arg(long)]
    truth: PathBuf,
    /// The experiments to simulate (a plan: names, scenarios, conditions,
    /// observables and stations).
    #[arg(long, default_value = "data/discovery/plan_example.json")]
    experiments: PathBuf,
    /// Noise seed (the truth's simulation seeds derive from it).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Relative measurement noise (one standard deviation).
    #[arg(long, default_value_t = 0.03)]
    noise: f64,
    /// Noise on angles (deg).
    #[arg(long, default_value_t = 1.0)]
    angle_noise: f64,
    /// Smallest noise on a stress (Pa): the load cell's resolution over the
    /// sample's area. The default, 200 Pa, suits a shear box at 100-400 kPa;
    /// tests at a few kPa need a finer one (`docs/guides/discover.md`).
    #[arg(long, default_value_t = 200.0)]
    stress_floor_pa: f64,
    /// Output measurement file.
    #[arg(long)]
    out: PathBuf,
    #[command(flatten)]
    common: Common,
}

/// Runs `f` with the chosen simulator.
fn with_simulator<T>(
    c: &Common,
    f: impl FnOnce(&dyn Simulator, &Registry, &[u64]) -> anyhow::Result<T>,
) -> anyhow::Result<T> {
    let registry = Registry::new();
    let seeds: Vec<u64> = (1..=c.seeds.max(1)).collect();
    match c.simulator {
        SimulatorKind::ClosedForm => f(&ClosedForm::default(), &registry, &seeds),
        SimulatorKind::Engine => {
            let progress = Bar::new(0);
            let runner = Runner::new(Cache::open(&c.cache)?, c.jobs, &progress, None)?;
            let engine = Engine { runner: &runner, fidelity: c.fidelity.preset(), registry: &registry };
            let out = f(&engine, &registry, &seeds);
            progress.bar.finish_and_clear();
            let s = runner.stats();
            eprintln!(
                "runs: {} computed, {} from the cache, {} corrupt entries recomputed",
                s.computed, s.cached, s.corrupt
            );
            out
        }
    }
}

fn load(model: &Path, data: &Path, registry: &Registry) -> anyhow::Result<(ModelSpec, MeasurementSet)> {
    let m = ModelSpec::load(model, registry)?;
    let d = MeasurementSet::load(data)?;
    Ok((m, d))
}

fn print_files(files: &[PathBuf]) {
    for f in files {
        println!("  {}", f.display());
    }
}

pub fn compare(a: ModelData) -> anyhow::Result<()> {
    with_simulator(&a.common, |sim, reg, seeds| {
        let (m, d) = load(&a.model, &a.data, reg)?;
        let c = discovery::compare(sim, &d, &m, reg, seeds)?;
        println!("{}", report::comparison_markdown(&c));
        print_files(&report::write_comparison(&d, &c, &a.out)?);
        Ok(())
    })
}

pub fn fit(a: ModelData) -> anyhow::Result<()> {
    with_simulator(&a.common, |sim, reg, seeds| {
        let (m, d) = load(&a.model, &a.data, reg)?;
        let f = discovery::fit(sim, &d, &m, reg, &a.common.fit_options(seeds))?;
        println!("{}", report::fit_markdown(&f));
        println!("{}", report::comparison_markdown(&f.comparison));
        print_files(&report::write_fit(&d, &f, &a.out)?);
        Ok(())
    })
}

pub fn diagnose(a: Diagnose) -> anyhow::Result<()> {
    with_simulator(&a.common, |sim, reg, seeds| {
        let (m, d) = load(&a.model, &a.data, reg)?;
        let base = if m.free.is_empty() {
            eprintln!("note: the model has no free parameter; testing it as it is, without a fit");
            discovery::fit::evaluate(sim, &d, &m, reg, seeds)?
        } else {
            discovery::fit(sim, &d, &m, reg, &a.common.fit_options(seeds))?
        };
        let opts =
            DiagnoseOptions { alpha: a.alpha, refit: a.common.fit_options(seeds), ..Default::default() };
        let diag = discovery::diagnose(sim, &d, &base, reg, &opts)?;
        println!("{}", report::diagnosis_markdown(&diag));
        report::write_json(&a.json, &diag)?;
        println!("  {}", a.json.display());
        Ok(())
    })
}

pub fn discover(args: DiscoverArgs) -> anyhow::Result<()> {
    let a = &args.inner;
    with_simulator(&a.common, |sim, reg, seeds| {
        let (m, d) = load(&a.model, &a.data, reg)?;
        let candidates = match &args.proposals {
            Some(p) => {
                let plan: Plan = calibration::read_json(p)?;
                plan.validate(&p.display().to_string())?;
                plan.experiments
            }
            None => Vec::new(),
        };
        let opts = DiscoverOptions {
            fit: a.common.fit_options(seeds),
            diagnose: DiagnoseOptions {
                alpha: a.alpha,
                refit: a.common.fit_options(seeds),
                ..Default::default()
            },
            rivals: !args.no_rivals,
            rival_margin: args.rival_margin,
            rival_screen: (!args.refit_every_rival).then_some(args.rival_screen),
            rival_coarse_iterations: (!args.refit_every_rival).then_some(args.rival_coarse_iterations),
            propose: ProposeOptions {
                uncertainty: Noise {
                    relative: args.proposal_relative,
                    angle_deg: args.proposal_angle_deg,
                    ..Noise::default()
                },
                candidates,
                top: args.proposal_top,
            },
            ..Default::default()
        };
        let r = discovery::discover(sim, &d, &m, reg, &opts)?;
        for (k, s) in r.steps.iter().enumerate() {
            let c = &s.fit.comparison;
            println!(
                "round {k}: effects [{}], χ²/dof = {:.2} (p = {:.2e}){}",
                s.effects.join(", "),
                c.chi2_per_dof,
                c.p_value,
                match (&s.added, &s.removed, &s.adopted, s.restarted) {
                    (Some(e), _, _, _) => format!(" → add {e}"),
                    (_, Some(e), _, _) => format!(" → remove {e}"),
                    (_, _, Some(f), _) => format!(" → adopt the rival {f}"),
                    (_, _, _, true) => " → refit from a better start".into(),
                    _ => String::new(),
                }
            );
            println!("  {}", s.summary());
        }
        println!("stopped: {}", r.stopped);
        for t in &r.presence {
            println!("presence of {}: χ² rises by {:.2} without it ({:.1}σ)", t.effect, t.statistic, t.sigma);
        }
        if let Some(rv) = &r.rivals {
            println!("{}", rv.conclusion);
        }
        for p in &r.proposals {
            println!(
                "proposed: {} ({}), separates the rivals by {:.1}σ",
                p.experiment.name,
                p.experiment.scenario.name(),
                p.sigma
            );
        }
        print_files(&report::write_discover(&d, &r, &a.out)?);
        Ok(())
    })
}

pub fn synth(a: Synth) -> anyhow::Result<()> {
    with_simulator(&a.common, |sim, reg, _| {
        let truth = ModelSpec::load(&a.truth, reg)?;
        let plan: Plan = calibration::read_json(&a.experiments)?;
        plan.validate(&a.experiments.display().to_string())?;
        anyhow::ensure!(
            a.stress_floor_pa.is_finite() && a.stress_floor_pa > 0.0,
            "--stress-floor-pa: {} must be > 0",
            a.stress_floor_pa
        );
        let noise = Noise {
            relative: a.noise,
            angle_deg: a.angle_noise,
            stress_pa: a.stress_floor_pa,
            ..Noise::default()
        };
        let set = discovery::synth(sim, &truth, &plan, a.seed, &noise, reg)?;
        report::write_json(&a.out, &set).with_context(|| format!("writing {}", a.out.display()))?;
        println!("wrote {} ({} observations)", a.out.display(), set.observations().len());
        Ok(())
    })
}
