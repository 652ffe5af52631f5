//! Stage 1: Plackett-Burman screening with saturated runs handled.
//!
//! Each round runs the design at the current levels. When more than
//! `max_censored_fraction` of the runs stand (90°), the region is
//! saturated: effects computed from it say little (Table 3 of the paper is
//! such a round: its censored fit has no maximum). The round then moves
//! real factors' ranges to their low-angle ends, the end the (biased, but
//! correctly signed) effect points away from, or the low end when the
//! effect is zero: the new range is centred on that end with a quarter of
//! the span, kept inside the parameter's physical domain. Which factors move:
//! all of them when every run stood (nothing is known), otherwise those
//! whose effect is at least a quarter of the largest. The analysis of the
//! last round uses, when some runs stand, the censored-normal likelihood
//! on the real factors (`rsm::censored_fit`), and the paper's dummy-error
//! screening otherwise; the report says which.

use rsm::{censored_fit, screen, Model, Screening};
use serde::{Deserialize, Serialize};

use crate::config::{CalibrationConfig, FactorSpec};
use crate::error::CalibError;
use crate::record::{DesignRuns, RunRecord};
use crate::run_spec::Scenario;
use crate::runner::Runner;

/// One screening round.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScreeningRound {
    /// The levels used.
    pub factors: Vec<FactorSpec>,
    /// The runs (design order, centre points last).
    pub runs: Vec<RunRecord>,
    /// How many stood.
    pub censored: usize,
    /// The paper's analysis of this round (effects from the raw values).
    pub effects: Screening,
    /// What was concluded.
    pub action: String,
}

/// The screening outcome.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScreeningReport {
    /// Every round, the last one analysed.
    pub rounds: Vec<ScreeningRound>,
    /// "dummy-factor error (no run stood)" or "censored-normal likelihood".
    pub method: String,
    /// Per real factor (last round's names): coded slope (half the effect),
    /// its standard error and p value by the method used.
    pub slopes: Vec<FactorSlope>,
    /// The factors that go on, largest effect first.
    pub selected: Vec<String>,
    /// Warnings for a person.
    pub notes: Vec<String>,
}

/// A real factor's screening estimate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FactorSlope {
    /// Factor name.
    pub name: String,
    /// Coded slope (degrees per coded unit).
    pub slope: f64,
    /// Its standard error (NaN when the method gives none).
    pub std_error: f64,
    /// p value.
    pub p_value: f64,
    /// Percent contribution (raw-value screening).
    pub contribution_percent: f64,
}

/// Runs the screening stage.
pub fn run_screening(
    cfg: &CalibrationConfig,
    scenario: &Scenario,
    fidelity: &str,
    runner: &Runner,
) -> Result<ScreeningReport, CalibError> {
    let s = &cfg.screening;
    let mut factors = cfg.factors.clone();
    let mut rounds = Vec::new();
    let mut notes = Vec::new();
    let design = doe::plackett_burman(s.runs, factors.len())?.with_center_points(s.center_points);
    loop {
        let r = rounds.len() + 1;
        let runs = DesignRuns {
            label: format!("screening r{r}"),
            coded: &design.runs,
            factors: &factors,
            base: &cfg.base_model,
            seed0: cfg.seed,
        }
        .run(scenario, fidelity, runner, &format!("screening round {r}"))?;
        let ok = measured(&runs, &mut notes);
        let censored = runs.iter().filter(|r| r.stands).count();
        let names: Vec<String> = factors.iter().map(|f| f.name.clone()).collect();
        let dummy: Vec<bool> = factors.iter().map(FactorSpec::is_dummy).collect();
        let x_ok: Vec<Vec<f64>> = ok.iter().map(|&i| design.runs[i].clone()).collect();
        let runs_ok: Vec<RunRecord> = ok.iter().map(|&i| runs[i].clone()).collect();
        let y: Vec<f64> = runs_ok.iter().map(|r| r.angle_deg).collect();
        let effects = screen(&names, &dummy, &x_ok, &y)?;
        let fraction = censored as f64 / runs.len() as f64;
        if fraction > s.max_censored_fraction && rounds.len() < s.max_contractions {
            let moved = contract(&factors, &effects);
            let action = format!(
                "{censored} of {} runs stood (90°): saturated beyond {:.0} %; moved to the low-angle end with \
                 a quarter of the span: {}",
                runs.len(),
                100.0 * s.max_censored_fraction,
                describe(&factors, &moved)
            );
            rounds.push(ScreeningRound { factors: factors.clone(), runs, censored, effects, action });
            factors = moved;
            continue;
        }
        if fraction > s.max_censored_fraction {
            notes.push(format!(
                "the region is still saturated after {} moves ({censored} of {} runs stand); screening goes on \
                 with what it has",
                s.max_contractions,
                runs.len()
            ));
        }
        let (method, slopes) = analyse(&factors, &x_ok, &runs_ok, &effects, &mut notes);
        let selected = select(&slopes, s.alpha, s.min_factors, s.max_factors, &mut notes);
        let action = format!(
            "{censored} of {} runs stood; analysed by {method}; selected {}",
            runs.len(),
            selected.join(", ")
        );
        rounds.push(ScreeningRound { factors: factors.clone(), runs, censored, effects, action });
        return Ok(ScreeningReport { rounds, method, slopes, selected, notes });
    }
}

/// Indices of the runs with a measured angle; a note for each without
/// (the heap's slope held fewer than three stations: the run is reported
/// and left out of the analysis, as a missing observation).
pub(crate) fn measured(runs: &[RunRecord], notes: &mut Vec<String>) -> Vec<usize> {
    let mut ok = Vec::new();
    for (i, r) in runs.iter().enumerate() {
        if r.angle_deg.is_finite() {
            ok.push(i);
        } else {
            notes.push(format!(
                "run {} gave no measurable angle (fewer than three stations on the slope); left out of the analysis",
                r.label
            ));
        }
    }
    ok
}

fn describe(old: &[FactorSpec], new: &[FactorSpec]) -> String {
    old.iter()
        .zip(new)
        .filter(|(a, b)| !a.is_dummy() && a != b)
        .map(|(a, b)| {
            format!("{} [{:.4e}, {:.4e}] -> [{:.4e}, {:.4e}]", a.name, a.low, a.high, b.low, b.high)
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// Moves real factors' ranges to their low-angle ends (a quarter of the span):
/// every factor when no effect was seen at all (every run stood), else
/// those whose |effect| is at least a quarter of the largest.
fn contract(factors: &[FactorSpec], effects: &Screening) -> Vec<FactorSpec> {
    let largest = factors
        .iter()
        .zip(&effects.effects)
        .filter(|(f, _)| !f.is_dummy())
        .fold(0.0f64, |m, (_, e)| m.max(e.effect.abs()));
    factors
        .iter()
        .zip(&effects.effects)
        .map(|(f, e)| {
            if f.is_dummy() || (largest > 0.0 && e.effect.abs() < 0.25 * largest) {
                return f.clone();
            }
            let (lo, hi) = f.scale_range();
            let end = if e.effect < 0.0 { hi } else { lo };
            let eighth = 0.125 * (hi - lo);
            f.with_scale_range(end - eighth, end + eighth)
        })
        .collect()
}

fn analyse(
    factors: &[FactorSpec],
    coded: &[Vec<f64>],
    runs: &[RunRecord],
    effects: &Screening,
    notes: &mut Vec<String>,
) -> (String, Vec<FactorSlope>) {
    let real: Vec<usize> = (0..factors.len()).filter(|&j| !factors[j].is_dummy()).collect();
    let raw = |j: usize| {
        let e = &effects.effects[j];
        FactorSlope {
            name: factors[j].name.clone(),
            slope: e.effect / 2.0,
            std_error: (effects.error_ms / effects.runs as f64).sqrt(),
            p_value: e.p_value,
            contribution_percent: e.contribution_percent,
        }
    };
    let censored = runs.iter().filter(|r| r.stands).count();
    if censored == 0 {
        return (
            "dummy-factor error (no run stood): the paper's method".into(),
            real.iter().map(|&j| raw(j)).collect(),
        );
    }
    let x: Vec<Vec<f64>> = coded.iter().map(|c| real.iter().map(|&j| c[j]).collect()).collect();
    let y: Vec<f64> = runs.iter().map(|r| r.angle_deg).collect();
    match censored_fit(&Model::linear(real.len()), &x, &y, 90.0) {
        Ok(f) => (
            format!("censored-normal likelihood on the real factors ({censored} runs at 90° censored)"),
            real.iter()
                .enumerate()
                .map(|(t, &j)| FactorSlope {
                    slope: f.coefficients[t + 1],
                    std_error: f.std_errors[t + 1],
                    p_value: f.p_values[t + 1],
                    ..raw(j)
                })
                .collect(),
        ),
        Err(e) => {
            notes.push(format!(
                "the censored fit of the screening failed ({e}); the raw effects are used, and they are biased \
                 towards zero for factors that push runs to 90°"
            ));
            (
                format!("dummy-factor error on raw values, biased ({censored} runs at 90°)"),
                real.iter().map(|&j| raw(j)).collect(),
            )
        }
    }
}

fn select(
    slopes: &[FactorSlope],
    alpha: f64,
    min: usize,
    max: usize,
    notes: &mut Vec<String>,
) -> Vec<String> {
    let mut order: Vec<&FactorSlope> = slopes.iter().collect();
    order.sort_by(|a, b| b.slope.abs().total_cmp(&a.slope.abs()));
    let significant: Vec<&FactorSlope> = order.iter().copied().filter(|s| s.p_value < alpha).collect();
    let mut picked: Vec<String> = significant.iter().take(max).map(|s| s.name.clone()).collect();
    if significant.len() > max {
        notes.push(format!(
            "{} factors are significant at {alpha}; the {max} largest go on",
            significant.len()
        ));
    }
    for s in &order {
        if picked.len() >= min {
            break;
        }
        if !picked.contains(&s.name) {
            notes.push(format!(
                "{} is not significant (p = {:.3}) but goes on as one of the {min} largest effects",
                s.name, s.p_value
            ));
            picked.push(s.name.clone());
        }
    }
    picked
}
