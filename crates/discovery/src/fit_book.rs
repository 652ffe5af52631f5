//! The fits of every model form a `discover` run has tried, by effect set,
//! so that the removal tests, the rival search and the presence intervals
//! never fit the same form twice (on the engine a fit is many runs; the
//! runs themselves are cached too, but the fitting is not free).
//!
//! Invariant: within one run a model form is identified by its set of
//! effects, because its free parameters follow from it (the starting
//! model's free parameters plus each added effect's own).

use std::collections::{BTreeMap, BTreeSet};

use crate::diagnose::{diagnose, DiagnoseOptions, Diagnosis};
use crate::effects::Registry;
use crate::error::DiscoveryError;
use crate::fit::{evaluate, fit, FitOptions, FitReport};
use crate::measurement::MeasurementSet;
use crate::model_spec::ModelSpec;
use crate::simulate::Simulator;

/// Fits by effect set.
pub(crate) struct FitBook<'a> {
    sim: &'a dyn Simulator,
    set: &'a MeasurementSet,
    registry: &'a Registry,
    opts: FitOptions,
    fits: BTreeMap<BTreeSet<String>, FitReport>,
    /// Simulation points the book's own fits evaluated.
    points: usize,
}

impl<'a> FitBook<'a> {
    /// An empty book; its fits use `opts` without profile intervals.
    pub fn new(
        sim: &'a dyn Simulator,
        set: &'a MeasurementSet,
        registry: &'a Registry,
        opts: &FitOptions,
    ) -> Self {
        Self {
            sim,
            set,
            registry,
            opts: FitOptions { profile: false, ..opts.clone() },
            fits: BTreeMap::new(),
            points: 0,
        }
    }

    /// Records a fit made elsewhere (a round's own), keeping the lower χ²
    /// of two fits of the same form.
    pub fn record(&mut self, f: &FitReport) {
        let key = f.model.effect_set();
        match self.fits.get(&key) {
            Some(old) if old.comparison.chi2 <= f.comparison.chi2 => {}
            _ => {
                self.fits.insert(key, f.clone());
            }
        }
    }

    /// The fit of `model`'s form: the book's, else fitted from `model`'s
    /// values (evaluated as it is when nothing is free).
    pub fn fit(&mut self, model: &ModelSpec) -> Result<FitReport, DiscoveryError> {
        let key = model.effect_set();
        if let Some(f) = self.fits.get(&key) {
            return Ok(f.clone());
        }
        let f = if model.free.is_empty() {
            evaluate(self.sim, self.set, model, self.registry, &self.opts.seeds)?
        } else {
            fit(self.sim, self.set, model, self.registry, &self.opts)?
        };
        self.points += f.points_evaluated;
        self.fits.insert(key, f.clone());
        Ok(f)
    }

    /// A coarse fit of `model`'s form from its own values: at most
    /// `iterations` Levenberg-Marquardt iterations and no response-surface
    /// refinement, and whether it is complete. It is complete when the
    /// iterations stopped before the cap and a full fit would not refine
    /// (a simulator that is not chaotic, or no refinement asked): it is
    /// then the full fit, and recorded as the form's. An incomplete one is
    /// not recorded (a poorer minimum must not stand for the form); its
    /// points are counted either way.
    pub fn coarse_fit(
        &mut self,
        model: &ModelSpec,
        iterations: usize,
    ) -> Result<(FitReport, bool), DiscoveryError> {
        if model.free.is_empty() || self.fits.contains_key(&model.effect_set()) {
            return Ok((self.fit(model)?, true));
        }
        let cap = iterations.min(self.opts.max_iterations);
        let opts = FitOptions { max_iterations: cap, refine_rounds: 0, ..self.opts.clone() };
        let f = fit(self.sim, self.set, model, self.registry, &opts)?;
        self.points += f.points_evaluated;
        let complete = f.iterations < cap && (!self.sim.chaotic() || self.opts.refine_rounds == 0);
        if complete {
            self.fits.insert(model.effect_set(), f.clone());
        }
        Ok((f, complete))
    }

    /// Fits `model` from its own values even when the book knows its form,
    /// and returns the better of the two fits. For a sub-form started
    /// from a larger form's fitted point: a curved χ² can hold an earlier
    /// fit of the same form in a poorer minimum.
    pub fn refit(&mut self, model: &ModelSpec) -> Result<FitReport, DiscoveryError> {
        let known = self.fits.contains_key(&model.effect_set());
        if !known || model.free.is_empty() {
            return self.fit(model);
        }
        let f = fit(self.sim, self.set, model, self.registry, &self.opts)?;
        self.points += f.points_evaluated;
        self.record(&f);
        Ok(self.fits[&model.effect_set()].clone())
    }

    /// The score tests of `candidates` at the fitted form `at` (no
    /// confirming refits): each candidate's first-order χ² after adding it.
    /// Costs one point per candidate and one for `at` itself.
    pub fn scores(&mut self, at: &FitReport, candidates: &[String]) -> Result<Diagnosis, DiscoveryError> {
        let opts = DiagnoseOptions { candidates: candidates.to_vec(), confirm_top: 0, ..Default::default() };
        let d = diagnose(self.sim, self.set, at, self.registry, &opts)?;
        self.points += 1 + d.ranked.len();
        Ok(d)
    }

    /// Simulation points evaluated by the book's own fits so far (each
    /// point is one run per seed per experiment).
    pub fn points(&self) -> usize {
        self.points
    }

    /// The fit of the form with these effects, if the book has one.
    pub fn get(&self, effects: &[String]) -> Option<&FitReport> {
        self.fits.get(&effects.iter().cloned().collect::<BTreeSet<String>>())
    }

    /// Why `model` cannot be fitted to these data, if it cannot: more free
    /// parameters than observations.
    pub fn too_small(&self, model: &ModelSpec) -> Option<String> {
        let n = self.set.observations().len();
        (model.free.len() > n).then(|| {
            format!(
                "{} has {} free parameters and the measurement set {} observations: it cannot be refitted",
                describe(&model.effects),
                model.free.len(),
                n
            )
        })
    }
}

/// A model form for people: its effects joined by "+", or "(base)".
pub(crate) fn describe(effects: &[String]) -> String {
    if effects.is_empty() {
        "(base)".into()
    } else {
        effects.join(" + ")
    }
}
