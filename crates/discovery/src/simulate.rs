//! From a parameter set to simulated observations: the [`Simulator`] trait
//! (the engine through the cached [`calibration::Runner`], or the
//! [`ClosedForm`] surrogate) and [`Predictions`], the replicate mean and
//! scatter of every observation of a measurement set.

use calibration::{fidelity_name, CalibError, RunSpec, Runner, Scenario, UserEffectValue};
use scenarios::{
    CollapseConfig, CompressionConfig, Fidelity, FurrowConfig, Observables, ShearConfig, WallFrictionConfig,
};

use crate::closed_form::ClosedForm;
use crate::effects::Registry;
use crate::error::DiscoveryError;
use crate::measurement::{Experiment, MeasurementSet};
use crate::model_spec::{soil_model, ParamSet};
use scenarios::ScenarioKind;

/// Simulated values `[point][seed][observation]`, observations in
/// [`MeasurementSet::observations`] order (NaN where a run could not
/// measure one).
pub type Batch = Vec<Vec<Vec<f64>>>;

/// Something that simulates experiments.
pub trait Simulator: Sync {
    /// A name for reports ("engine, test fidelity").
    fn name(&self) -> String;

    /// Simulates every experiment of `set` at every point for every seed.
    /// `stage` labels the work for progress output.
    fn simulate(
        &self,
        set: &MeasurementSet,
        points: &[ParamSet],
        seeds: &[u64],
        stage: &str,
    ) -> Result<Batch, DiscoveryError>;

    /// Whether each point's simulated values carry scatter of their own:
    /// a chaotic simulation, in which nearby points decorrelate even with
    /// the same seeds, so that χ² is rugged on the scale of a standard
    /// error and [`crate::fit`] ends with response-surface refinement
    /// (`refine.rs`). Default: true. The closed-form surrogate says false:
    /// its scatter depends on the seed alone (common random numbers hold
    /// exactly) and its χ² is smooth.
    fn chaotic(&self) -> bool {
        true
    }
}

/// A simulator from a function of the parameters: the same observations
/// (in [`MeasurementSet::observations`] order) for every seed, so no
/// scatter and a smooth χ² (`chaotic` false). For closed forms written to
/// check the statistics, in tests and tutorials.
pub struct FnSimulator<F> {
    /// The name reports give it.
    pub name: String,
    /// The observations at a parameter set.
    pub f: F,
}

impl<F: Fn(&ParamSet) -> Vec<f64> + Sync> Simulator for FnSimulator<F> {
    fn name(&self) -> String {
        self.name.clone()
    }

    fn chaotic(&self) -> bool {
        false
    }

    fn simulate(
        &self,
        _: &MeasurementSet,
        points: &[ParamSet],
        seeds: &[u64],
        _: &str,
    ) -> Result<Batch, DiscoveryError> {
        Ok(points.iter().map(|p| vec![(self.f)(p); seeds.len()]).collect())
    }
}

impl Simulator for ClosedForm {
    fn name(&self) -> String {
        "closed-form surrogate (not the engine)".into()
    }

    fn chaotic(&self) -> bool {
        false
    }

    fn simulate(
        &self,
        set: &MeasurementSet,
        points: &[ParamSet],
        seeds: &[u64],
        _: &str,
    ) -> Result<Batch, DiscoveryError> {
        Ok(points
            .iter()
            .map(|p| {
                seeds
                    .iter()
                    .map(|&s| {
                        let mut v = Vec::new();
                        for e in &set.experiments {
                            for m in &e.observables {
                                v.extend(self.observe(p, e, m, s));
                            }
                        }
                        v
                    })
                    .collect()
            })
            .collect())
    }
}

/// The engine: each (point, experiment, seed) is a cached [`RunSpec`].
pub struct Engine<'a> {
    /// Runs and caches.
    pub runner: &'a Runner<'a>,
    /// Fidelity preset of every scenario.
    pub fidelity: Fidelity,
    /// Effects, for user effects' laws.
    pub registry: &'a Registry,
}

impl Engine<'_> {
    /// The scenario config of an experiment at this fidelity, with the
    /// experiment's applied conditions.
    pub fn scenario(&self, e: &Experiment) -> Scenario {
        match e.scenario {
            ScenarioKind::Collapse => {
                let mut c = CollapseConfig::preset(self.fidelity);
                c.angle_definition = e.conditions.angle_definition();
                if let Some(width) = e.conditions.box_width_mm.map(|w| w * 1e-3) {
                    let slice = c.represented_width.is_some();
                    if e.conditions.side_walls || (slice && width <= c.box_width) {
                        // The box itself, between its real walls.
                        c.particles = (c.particles as f64 * width / c.box_width).round() as usize;
                        c.box_width = width;
                        c.periodic_width = false;
                        c.mirror_far_side = false;
                        c.represented_width = None;
                    } else if slice {
                        // The preset's walled slice, standing for this box.
                        c.represented_width = Some(width);
                    }
                }
                Scenario::Collapse(c)
            }
            ScenarioKind::Shear => {
                let mut c = ShearConfig::preset(self.fidelity);
                if let Some(s) = &e.conditions.normal_stresses_kpa {
                    c.normal_stresses = s.iter().map(|v| v * 1e3).collect();
                }
                Scenario::Shear(c)
            }
            ScenarioKind::Compression => {
                let mut c = CompressionConfig::preset(self.fidelity);
                if let Some(s) = &e.conditions.normal_stresses_kpa {
                    c = c.with_stresses(s.iter().map(|v| v * 1e3).collect());
                }
                Scenario::Compression(c)
            }
            ScenarioKind::WallFriction => {
                let mut c = WallFrictionConfig::preset(self.fidelity);
                if let Some(s) = &e.conditions.normal_stresses_kpa {
                    c.normal_stresses = s.iter().map(|v| v * 1e3).collect();
                }
                Scenario::WallFriction(c)
            }
            ScenarioKind::Furrow => {
                let mut c = FurrowConfig::preset(self.fidelity);
                if let Some(v) = e.conditions.opener_speed {
                    c.opener.speed = v;
                }
                if let Some(d) = e.conditions.furrow_depth_mm {
                    c.opener.depth = d * 1e-3;
                }
                Scenario::Furrow(c)
            }
        }
    }

    fn spec(&self, p: &ParamSet, e: &Experiment, seed: u64) -> RunSpec {
        let user = self
            .registry
            .user_effects()
            .map(|u| u.info())
            .filter_map(|i| {
                p.get(&i.parameter)
                    .filter(|v| **v != 0.0)
                    .map(|v| UserEffectValue { name: i.name, value: *v })
            })
            .collect();
        RunSpec {
            label: format!("{} seed {seed}", e.name),
            scenario: self.scenario(e),
            fidelity: fidelity_name(self.fidelity),
            model: soil_model(p),
            seed,
            user_effects: user,
        }
    }

    fn execute(&self, spec: &RunSpec) -> Result<Observables, CalibError> {
        let laws: Result<Vec<_>, CalibError> = spec
            .user_effects
            .iter()
            .map(|u| {
                self.registry.user(&u.name).map(|eff| eff.law(u.value)).ok_or_else(|| {
                    CalibError::Stuck(format!(
                        "run {}: user effect \"{}\" is not registered",
                        spec.label, u.name
                    ))
                })
            })
            .collect();
        let laws = laws?;
        spec.execute_with(&laws.iter().map(|l| l.as_ref()).collect::<Vec<_>>())
    }
}

/// Linear interpolation of a profile at `x` (NaN outside it or at a gap).
fn interpolate(px: &[f64], py: &[f64], x: f64) -> f64 {
    let pts: Vec<(f64, f64)> =
        px.iter().zip(py).filter(|(a, b)| a.is_finite() && b.is_finite()).map(|(a, b)| (*a, *b)).collect();
    if let Some(k) = pts.windows(2).position(|w| w[0].0 <= x && x <= w[1].0) {
        let ((x0, y0), (x1, y1)) = (pts[k], pts[k + 1]);
        return if x1 > x0 { y0 + (y1 - y0) * (x - x0) / (x1 - x0) } else { y0 };
    }
    match pts.iter().find(|p| p.0 == x) {
        Some(p) => p.1,
        None => f64::NAN,
    }
}

/// The observations of experiment `e` in a run's observables.
pub fn extract(e: &Experiment, obs: &Observables) -> Vec<f64> {
    let mut v = Vec::new();
    for m in &e.observables {
        if m.x.is_empty() {
            v.push(obs.get(&m.name).unwrap_or(f64::NAN));
        } else {
            match obs.profiles.get(&m.name) {
                Some(p) => v.extend(m.x.iter().map(|&x| interpolate(&p.x, &p.y, x))),
                None => v.extend(m.x.iter().map(|_| f64::NAN)),
            }
        }
    }
    v
}

impl Simulator for Engine<'_> {
    fn name(&self) -> String {
        format!("engine, {} fidelity", fidelity_name(self.fidelity))
    }

    fn simulate(
        &self,
        set: &MeasurementSet,
        points: &[ParamSet],
        seeds: &[u64],
        stage: &str,
    ) -> Result<Batch, DiscoveryError> {
        // An experiment without observables (a recorded set-up) is not run.
        let measured: Vec<&Experiment> =
            set.experiments.iter().filter(|e| !e.observables.is_empty()).collect();
        let mut specs = Vec::new();
        for p in points {
            for &s in seeds {
                for e in &measured {
                    specs.push(self.spec(p, e, s));
                }
            }
        }
        let results = self.runner.run_with(stage, &specs, &|s| self.execute(s))?;
        let mut it = results.iter();
        let mut out = Vec::with_capacity(points.len());
        for _ in points {
            let mut per_seed = Vec::with_capacity(seeds.len());
            for _ in seeds {
                let mut v = Vec::new();
                for e in &measured {
                    v.extend(extract(e, it.next().expect("one result per spec")));
                }
                per_seed.push(v);
            }
            out.push(per_seed);
        }
        Ok(out)
    }
}

/// Replicate statistics of every observation at one point.
#[derive(Debug, Clone, PartialEq)]
pub struct Prediction {
    /// Mean over the seeds that measured it (NaN if none did).
    pub mean: Vec<f64>,
    /// Standard error of that mean (sample sd / √n; 0 with one seed).
    pub se: Vec<f64>,
    /// Sample standard deviation over seeds.
    pub sd: Vec<f64>,
}

impl Prediction {
    /// From `[seed][observation]` values.
    pub fn from_replicates(reps: &[Vec<f64>]) -> Self {
        let n_obs = reps.first().map_or(0, |r| r.len());
        let (mut mean, mut se, mut sd) = (vec![f64::NAN; n_obs], vec![0.0; n_obs], vec![0.0; n_obs]);
        for k in 0..n_obs {
            let vals: Vec<f64> = reps.iter().map(|r| r[k]).filter(|v| v.is_finite()).collect();
            if vals.is_empty() {
                continue;
            }
            let n = vals.len() as f64;
            let m = vals.iter().sum::<f64>() / n;
            mean[k] = m;
            if vals.len() > 1 {
                let s = (vals.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
                sd[k] = s;
                se[k] = s / n.sqrt();
            }
        }
        Self { mean, se, sd }
    }
}

/// Simulates `points` and summarises each over `seeds`.
pub fn predict(
    sim: &dyn Simulator,
    set: &MeasurementSet,
    points: &[ParamSet],
    seeds: &[u64],
    stage: &str,
) -> Result<Vec<Prediction>, DiscoveryError> {
    Ok(sim.simulate(set, points, seeds, stage)?.iter().map(|r| Prediction::from_replicates(r)).collect())
}
