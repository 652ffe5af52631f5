//! Add the missing effects, drop the ones the data no longer need, and
//! say which other explanations fit as well: stepwise selection both ways.
//!
//! Each round fits the model. Then every effect the search added is
//! tested for removal (`removal.rs`: likelihood ratio at the refit without
//! it, Holm over the family); the one the data need least is dropped, and
//! the round ends. Otherwise the candidates the model lacks are scored
//! (`diagnose`) and the best significant, confirmed one is added, free,
//! starting at its estimate. Never a cycle: an effect removed from a form
//! comes back to that same form only on new evidence, which here means
//! never (the data are fixed): it may return once the other effects have
//! changed. When nothing is to add, the rival search (`rivals.rs`) swaps
//! each added effect for each candidate and removes it; a form of lower
//! AIC found there is adopted and the rounds go on from it; otherwise the
//! search ends with the forms within the evidence margin listed as
//! rivals, each effect's presence in σ, and, where rivals remain, the
//! experiments that would tell them apart (`propose.rs`).
//!
//! The starting model's effects are the user's model form: kept, never
//! tested for removal nor swapped (their presence is reported).
//!
//! A starting model without free parameters is evaluated as it is in the
//! first round. When the diagnosis finds that the fit stopped short of its
//! minimum (a confirming refit lowered χ² with its effect at about zero:
//! [`Diagnosis::restart`]), the round is refitted from that better point
//! before anything is added, at most [`DiscoverOptions::restarts`] times
//! in a row.

use std::collections::BTreeSet;

use serde::{Deserialize, Serialize};

use crate::diagnose::{diagnose, DiagnoseOptions, Diagnosis};
use crate::effects::Registry;
use crate::error::DiscoveryError;
use crate::fit::{evaluate, fit, FitOptions, FitReport};
use crate::fit_book::{describe, FitBook};
use crate::measurement::MeasurementSet;
use crate::model_spec::ModelSpec;
use crate::propose::{propose, Proposal, ProposeOptions};
use crate::removal::{least_needed, removal_tests, RemovalTest};
use crate::rivals::{search_rivals, RivalReport, SearchRule};
use crate::simulate::Simulator;

/// Options of [`discover`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct DiscoverOptions {
    /// Fit options (seeds, iterations).
    pub fit: FitOptions,
    /// Test options (level, candidates); the removal tests use its level.
    pub diagnose: DiagnoseOptions,
    /// Most effects to add. Default (0): as many as there are candidates.
    pub max_added: usize,
    /// Most refits from a diagnosis's better start in a row, before an
    /// effect is added or the loop stops. Default: 1.
    pub restarts: usize,
    /// Search for rival forms at the end. Default: true.
    pub rivals: bool,
    /// The evidence margin for rivals, in AIC units (`rivals.rs`).
    /// Default: 2.
    pub rival_margin: f64,
    /// The rival screen's slack in AIC units (`rivals.rs`): a swap whose
    /// first-order ΔAIC exceeds the margin by more than this (or than the
    /// first-order error on the effect it replaces, if larger) is not
    /// refitted. `None`: every swap is refitted. Default: 4.
    pub rival_screen: Option<f64>,
    /// The coarse fit of a swap that passed the screen: at most this many
    /// Levenberg-Marquardt iterations and no response-surface refinement
    /// (`rivals.rs`). Only a swap whose coarse ΔAIC lies within the margin
    /// plus the screen's tolerance is then fitted in full, from the coarse
    /// fit's point; the others are reported as rejected on the coarse fit.
    /// `None`: every swap that passes the screen is fitted in full.
    /// Default: 6.
    pub rival_coarse_iterations: Option<usize>,
    /// The experiments proposed where rivals remain.
    pub propose: ProposeOptions,
}

impl Default for DiscoverOptions {
    fn default() -> Self {
        Self {
            fit: FitOptions::default(),
            diagnose: DiagnoseOptions::default(),
            max_added: 0,
            restarts: 1,
            rivals: true,
            rival_margin: 2.0,
            rival_screen: Some(4.0),
            rival_coarse_iterations: Some(6),
            propose: ProposeOptions::default(),
        }
    }
}

/// One round: the model, its fit, the removal tests, and either the
/// effect removed or the diagnosis with the effect added.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct DiscoverStep {
    /// The model's effects this round.
    pub effects: Vec<String>,
    /// The fit.
    pub fit: FitReport,
    /// The removal test of each effect the search added.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub removal: Vec<RemovalTest>,
    /// The effect removed after this round, if any (then no diagnosis).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub removed: Option<String>,
    /// The tests of the candidates at the fitted point.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diagnosis: Option<Diagnosis>,
    /// The effect added after this round, if any.
    pub added: Option<String>,
    /// Whether the next round refits the same effects from the diagnosis's
    /// better start instead.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub restarted: bool,
    /// The rival form of lower AIC that the next round starts from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub adopted: Option<String>,
    /// Why, for people.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub why: String,
}

impl DiscoverStep {
    /// What the round found, for people: the diagnosis's sentence, or why
    /// an effect was removed or a rival adopted.
    pub fn summary(&self) -> String {
        match (&self.diagnosis, self.why.is_empty()) {
            (Some(d), true) => d.summary.clone(),
            (Some(d), false) => format!("{} {}.", d.summary, self.why),
            (None, _) => format!("{}.", self.why),
        }
    }
}

/// The whole search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct DiscoverReport {
    /// What simulated.
    pub simulator: String,
    /// Rounds in order.
    pub steps: Vec<DiscoverStep>,
    /// The final model, fitted.
    pub model: ModelSpec,
    /// Why it stopped.
    pub stopped: String,
    /// Each effect of the final model: the χ² rise when it is removed and
    /// that rise in σ.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub presence: Vec<RemovalTest>,
    /// The rival forms (when searched).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rivals: Option<RivalReport>,
    /// Experiments that would separate the rivals, best first.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub proposals: Vec<Proposal>,
}

impl DiscoverReport {
    /// χ²/dof per round.
    pub fn misfit_history(&self) -> Vec<f64> {
        self.steps.iter().map(|s| s.fit.comparison.chi2_per_dof).collect()
    }

    /// The effects the search added, removed and adopted, in order.
    pub fn moves(&self) -> Vec<String> {
        let mut v = Vec::new();
        for s in &self.steps {
            if let Some(e) = &s.added {
                v.push(format!("+{e}"));
            }
            if let Some(e) = &s.removed {
                v.push(format!("-{e}"));
            }
            if let Some(e) = &s.adopted {
                v.push(format!("={e}"));
            }
        }
        v
    }
}

/// Runs the search from `model`.
pub fn discover(
    sim: &dyn Simulator,
    set: &MeasurementSet,
    model: &ModelSpec,
    registry: &Registry,
    opts: &DiscoverOptions,
) -> Result<DiscoverReport, DiscoveryError> {
    let candidates: Vec<String> = if opts.diagnose.candidates.is_empty() {
        registry.effects().into_iter().map(|e| e.name).collect()
    } else {
        opts.diagnose.candidates.clone()
    };
    let max_added = if opts.max_added == 0 { candidates.len() } else { opts.max_added };
    let max_rounds = 4 * candidates.len() + 4 + opts.restarts;
    let start: BTreeSet<String> = model.effect_set();
    let under_test = |m: &ModelSpec| -> Vec<String> {
        m.effects.iter().filter(|e| !start.contains(*e)).cloned().collect()
    };
    let mut book = FitBook::new(sim, set, registry, &opts.fit);
    if let Some(why) = book.too_small(model) {
        return Err(DiscoveryError::Refused(format!("the starting model: {why}")));
    }
    // (effect, the form it was removed to): never added back to that form.
    let mut removed_from: BTreeSet<(String, BTreeSet<String>)> = BTreeSet::new();
    // Forms whose rival search ended: never adopted again.
    let mut searched: BTreeSet<BTreeSet<String>> = BTreeSet::new();
    // Forms refitted from a sub-form's point.
    let mut refit_from_subform: BTreeSet<BTreeSet<String>> = BTreeSet::new();
    let mut current = model.clone();
    let mut steps: Vec<DiscoverStep> = Vec::new();
    let mut restarts = 0;
    let mut added_count = 0;
    let mut rivals = None;
    let mut last_fit;
    let stopped = loop {
        let f = if current.free.is_empty() {
            evaluate(sim, set, &current, registry, &opts.fit.seeds)?
        } else {
            fit(sim, set, &current, registry, &opts.fit)?
        };
        book.record(&f);
        last_fit = f.clone();
        current = f.model.clone();
        let mut step = DiscoverStep {
            effects: current.effects.clone(),
            fit: f,
            removal: Vec::new(),
            removed: None,
            diagnosis: None,
            added: None,
            restarted: false,
            adopted: None,
            why: String::new(),
        };
        if steps.len() >= max_rounds {
            steps.push(step);
            break format!("stopped after {max_rounds} rounds, the limit");
        }
        let tested = under_test(&current);
        if !tested.is_empty() {
            step.removal = removal_tests(&mut book, &step.fit, &tested, registry, opts.diagnose.alpha)?;
            // A fit with an effect worse than the fit without it stopped
            // short (the effect at its off value reproduces the form
            // without it): refit from that form's point, once per form.
            let dip = if sim.chaotic() { 3.84 } else { 1e-6 * step.fit.comparison.chi2.max(1.0) };
            let worst = step
                .removal
                .iter()
                .filter(|t| t.statistic < -dip)
                .min_by(|a, b| a.statistic.total_cmp(&b.statistic))
                .cloned();
            if let Some(t) = worst.filter(|_| refit_from_subform.insert(current.effect_set())) {
                let info = registry.effect(&t.effect).expect("tested effects are registered");
                let reduced = book.fit(&current.without_effect(&info)?)?;
                for (name, value) in reduced.model.parameters {
                    current.parameters.insert(name, value);
                }
                current.parameters.insert(info.parameter.clone(), 0.0f64.clamp(info.range.0, info.range.1));
                step.restarted = true;
                step.why = format!(
                    "the fit with {} (χ² {:.2}) is worse than the fit without it ({:.2}): refit from that point, \
                     {} off",
                    t.effect, t.chi2_with, t.chi2_without, t.effect
                );
                steps.push(step);
                continue;
            }
            if let Some(t) = least_needed(&step.removal).cloned() {
                let info = registry.effect(&t.effect).expect("tested effects are registered");
                let reduced = book.fit(&current.without_effect(&info)?)?;
                removed_from.insert((t.effect.clone(), reduced.model.effect_set()));
                step.why = format!(
                    "{} no longer needed: χ² {:.2} without it against {:.2} with it (Λ = {:.2}, Holm-adjusted p \
                     = {:.3}){}",
                    t.effect,
                    t.chi2_without,
                    t.chi2_with,
                    t.statistic,
                    t.p_adjusted,
                    match (t.value, t.se) {
                        (Some(v), Some(se)) => format!(", its parameter {v:.4} ± {se:.4}"),
                        _ => String::new(),
                    }
                );
                step.removed = Some(t.effect);
                current = reduced.model;
                restarts = 0;
                steps.push(step);
                continue;
            }
        }
        let d = diagnose(sim, set, &step.fit, registry, &opts.diagnose)?;
        if let Some(better) = d.restart.clone().filter(|_| restarts < opts.restarts) {
            for (name, value) in better {
                current.parameters.insert(name, value);
            }
            restarts += 1;
            step.restarted = true;
            step.diagnosis = Some(d);
            steps.push(step);
            continue;
        }
        restarts = 0;
        let form = current.effect_set();
        let pick = d
            .ranked
            .iter()
            .filter(|t| t.significant && t.refit_needs_effect != Some(false))
            .find(|t| !removed_from.contains(&(t.effect.name.clone(), form.clone())))
            .cloned();
        let refused = d.detected.is_some() && pick.as_ref().map(|t| &t.effect.name) != d.detected.as_ref();
        step.diagnosis = Some(d);
        if let Some(why) = pick.as_ref().and_then(|t| {
            current.with_effect(&t.effect, t.effect.probe).ok().and_then(|m| book.too_small(&m))
        }) {
            step.why =
                format!("{} is significant but cannot be added: {why}", pick.as_ref().unwrap().effect.name);
            steps.push(step);
            break format!("the data are too few to add another effect ({why})");
        }
        match pick {
            Some(t) if added_count < max_added => {
                let start = if t.estimate != 0.0 { t.estimate } else { t.effect.probe };
                current = current.with_effect(&t.effect, start)?;
                step.added = Some(t.effect.name.clone());
                if refused {
                    step.why =
                        "the best candidate was removed from this form before; the next is added".into();
                }
                added_count += 1;
                steps.push(step);
                continue;
            }
            Some(_) => {
                steps.push(step);
                break format!("stopped after adding {max_added} effect(s), the limit set");
            }
            None => {}
        }
        let reason = if refused {
            "the only significant candidates were removed from this form before (no new evidence)".to_string()
        } else if step.diagnosis.as_ref().is_some_and(|d| d.ranked.iter().any(|t| t.significant)) {
            "no candidate effect is confirmed (the significant ones' refits did not need them)".into()
        } else {
            "no candidate effect is significant any more".into()
        };
        let tested = under_test(&current);
        if !opts.rivals || tested.is_empty() {
            steps.push(step);
            break reason;
        }
        searched.insert(form.clone());
        let (report, better) = search_rivals(
            &mut book,
            &step.fit,
            &tested,
            &candidates,
            registry,
            &SearchRule {
                margin: opts.rival_margin,
                screen: opts.rival_screen.unwrap_or(f64::INFINITY),
                coarse: opts.rival_coarse_iterations,
            },
        )?;
        // A rival counts as better only beyond rounding: two forms that both
        // fit exactly tie, and the first found stays.
        let beyond = |b: &FitReport| {
            let aic = b.comparison.chi2 + 2.0 * b.free.len() as f64;
            aic < report.best.aic - 1e-6 * (1.0 + report.best.aic.abs())
        };
        match better.filter(|b| beyond(b) && !searched.contains(&b.model.effect_set())) {
            Some(b) => {
                step.adopted = Some(describe(&b.model.effects));
                step.why = format!(
                    "a rival form fits better: {} at AIC {:.2} against {:.2}",
                    describe(&b.model.effects),
                    b.comparison.chi2 + 2.0 * b.free.len() as f64,
                    report.best.aic
                );
                current = b.model;
                steps.push(step);
            }
            None => {
                rivals = Some(report);
                steps.push(step);
                break reason;
            }
        }
    };
    let all: Vec<String> = current.effects.clone();
    let presence = if all.is_empty() {
        Vec::new()
    } else {
        removal_tests(&mut book, &last_fit, &all, registry, opts.diagnose.alpha)?
    };
    let mut proposals = Vec::new();
    if let Some(r) = &rivals {
        if !r.rivals.is_empty() {
            let mut forms = vec![last_fit.clone()];
            for rv in &r.rivals {
                if let Some(f) = book.get(&rv.effects) {
                    forms.push(f.clone());
                }
            }
            proposals = propose(sim, set, &forms, registry, &opts.fit, &opts.propose)?;
        }
    }
    Ok(DiscoverReport { simulator: sim.name(), model: current, steps, stopped, presence, rivals, proposals })
}
