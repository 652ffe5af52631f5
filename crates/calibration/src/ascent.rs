//! Stage 2: the path of steepest ascent (the paper's Table 5 pattern).
//!
//! The selected factors move together along the screening gradient, in
//! coded units of the last screening region: at path coordinate t the
//! coded level of factor j is `t·b_j / max|b|`, t from −1 to +1 in
//! `steps` points (unselected factors held as `FactorSpec::held_value`
//! says). Each point's
//! relative error to the target is `|angle − target| / target` (a standing
//! block counts as 90°, as in the paper). When no two neighbouring points
//! bracket the target, the path is extended beyond the region (within the
//! physical domains) on the side the target lies; when the bracketing
//! step's upper end stands, or the bracket misses the target by more than
//! `refine_above_percent`, the step is bisected (`refinements` times).
//! The point of least error becomes the centre of the response surface,
//! its neighbours on the (refined) path its low and high levels.

use serde::{Deserialize, Serialize};

use crate::config::{CalibrationConfig, FactorSpec};
use crate::error::CalibError;
use crate::record::{model_at, run_spec, settings_of, RunRecord};
use crate::run_spec::Scenario;
use crate::runner::Runner;
use crate::screening::{measured, ScreeningReport};

/// One point of the path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct AscentPoint {
    /// Path coordinate t.
    pub t: f64,
    /// The run.
    pub run: RunRecord,
    /// Relative error to the target (%).
    pub relative_error_percent: f64,
}

/// The ascent outcome.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct AscentReport {
    /// Coded direction per selected factor (sums to a unit maximum).
    pub direction: Vec<f64>,
    /// Points, sorted by t.
    pub points: Vec<AscentPoint>,
    /// Index of the best point.
    pub best: usize,
    /// The response-surface factors: selected factors with the best point's
    /// neighbours as low and high levels.
    pub surface_factors: Vec<FactorSpec>,
    /// What happened, for a person.
    pub notes: Vec<String>,
}

/// The actual values of every factor of `region` at path coordinate `t`:
/// the selected factors (`sel`, indices into `region`) at coded level
/// `t·direction`, the others held (`FactorSpec::held_value`).
pub(crate) fn path_values(region: &[FactorSpec], sel: &[usize], direction: &[f64], t: f64) -> Vec<f64> {
    region
        .iter()
        .enumerate()
        .map(|(j, f)| match sel.iter().position(|&s| s == j) {
            Some(p) => f.actual(t * direction[p]),
            None => f.held_value(),
        })
        .collect()
}

/// The indices into the last screening region of the selected factors, in
/// the order of `screening.selected` (the order of the path's direction).
pub(crate) fn selected_indices(screening: &ScreeningReport) -> Vec<usize> {
    let region = &screening.rounds.last().expect("a screening round").factors;
    screening
        .selected
        .iter()
        .map(|n| region.iter().position(|f| &f.name == n).expect("selected factor exists"))
        .collect()
}

/// Runs the path.
pub fn run_ascent(
    cfg: &CalibrationConfig,
    screening: &ScreeningReport,
    scenario: &Scenario,
    fidelity: &str,
    runner: &Runner,
) -> Result<AscentReport, CalibError> {
    let a = &cfg.ascent;
    let target = cfg.target_angle_deg;
    let region = &screening.rounds.last().expect("a screening round").factors;
    let sel = selected_indices(screening);
    let b: Vec<f64> = screening
        .selected
        .iter()
        .map(|n| screening.slopes.iter().find(|s| &s.name == n).map(|s| s.slope).unwrap_or(0.0))
        .collect();
    let bmax = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if bmax == 0.0 || !bmax.is_finite() {
        return Err(CalibError::Stuck(
            "the screening found no effect at all: no direction for the steepest ascent".into(),
        ));
    }
    let direction: Vec<f64> = b.iter().map(|v| v / bmax).collect();
    let values_at = |t: f64| path_values(region, &sel, &direction, t);
    // Whether moving further in t changes anything (all clamped otherwise).
    let clamped = |t: f64| -> bool {
        sel.iter().enumerate().all(|(p, &j)| {
            let v = region[j].actual(t * direction[p]);
            let (lo, hi) = region[j].parameter.domain();
            v <= lo || v >= hi || direction[p] == 0.0
        })
    };
    let mut notes = Vec::new();
    let mut points: Vec<AscentPoint> = Vec::new();
    let mut counter = 0usize;
    let mut dropped = Vec::new();
    let mut eval = |ts: &[f64], points: &mut Vec<AscentPoint>, stage: &str| -> Result<(), CalibError> {
        let specs: Vec<_> = ts
            .iter()
            .map(|&t| {
                counter += 1;
                run_spec(
                    format!("ascent #{counter} (t = {t:+.3})"),
                    scenario,
                    fidelity,
                    model_at(&cfg.base_model, region, &values_at(t)),
                    cfg.seed + 100 + counter as u64,
                )
            })
            .collect();
        let obs = runner.run(stage, &specs)?;
        for ((sp, o), &t) in specs.iter().zip(&obs).zip(ts) {
            let run = RunRecord::new(sp, vec![t], settings_of(region, &values_at(t)), o);
            if measured(std::slice::from_ref(&run), &mut dropped).is_empty() {
                continue;
            }
            let err = 100.0 * (run.angle_deg - target).abs() / target;
            points.push(AscentPoint { t, run, relative_error_percent: err });
        }
        points.sort_by(|p, q| p.t.total_cmp(&q.t));
        Ok(())
    };
    let n = a.steps;
    let ts: Vec<f64> = (0..n).map(|i| -1.0 + 2.0 * i as f64 / (n - 1) as f64).collect();
    let dt = 2.0 / (n - 1) as f64;
    eval(&ts, &mut points, "steepest ascent")?;
    if points.len() < 2 {
        return Err(CalibError::Stuck("fewer than two points of the path gave a measurable angle".into()));
    }
    let bracket = |points: &[AscentPoint]| {
        (0..points.len() - 1)
            .find(|&i| (points[i].run.angle_deg - target) * (points[i + 1].run.angle_deg - target) <= 0.0)
    };
    let mut extensions = 0;
    while bracket(&points).is_none() && extensions < a.max_extensions {
        let below = points.iter().all(|p| p.run.angle_deg < target);
        let t = if below { points.last().unwrap().t + dt } else { points[0].t - dt };
        if clamped(t) {
            notes.push(format!(
                "the path cannot go further (t = {t:+.2}): every factor is at its domain bound"
            ));
            break;
        }
        notes.push(format!(
            "target not bracketed: path extended to t = {t:+.2} ({} the region)",
            if below { "above" } else { "below" }
        ));
        eval(&[t], &mut points, "steepest ascent (extension)")?;
        extensions += 1;
    }
    for _ in 0..a.refinements {
        let Some(i) = bracket(&points) else { break };
        let (p, q) = (&points[i], &points[i + 1]);
        let miss = p.relative_error_percent.min(q.relative_error_percent);
        if !(p.run.stands || q.run.stands || miss > a.refine_above_percent) {
            break;
        }
        let t = 0.5 * (p.t + q.t);
        notes.push(format!(
            "bracket t = {:+.3}..{:+.3} ({:.1}° to {:.1}°) bisected at t = {t:+.3}",
            p.t, q.t, p.run.angle_deg, q.run.angle_deg
        ));
        eval(&[t], &mut points, "steepest ascent (refinement)")?;
    }
    let best = (0..points.len())
        .min_by(|&i, &j| points[i].relative_error_percent.total_cmp(&points[j].relative_error_percent))
        .expect("points");
    let tb = points[best].t;
    let lo_t = if best > 0 { points[best - 1].t } else { tb - (points[1].t - tb) };
    let hi_t = if best + 1 < points.len() { points[best + 1].t } else { tb + (tb - points[best - 1].t) };
    // Each factor's range: its values at the neighbours (on its coding
    // scale), at least 10 % of its screening half-range wide on each side,
    // inside the domain.
    let surface_factors: Vec<FactorSpec> = sel
        .iter()
        .enumerate()
        .map(|(p, &j)| {
            let f = &region[j];
            let (slo, shi) = f.scale_range();
            let c = f.to_scale(f.actual(tb * direction[p]));
            let (u, v) =
                (f.to_scale(f.actual(lo_t * direction[p])), f.to_scale(f.actual(hi_t * direction[p])));
            let half = (0.5 * (u - v).abs()).max(0.1 * 0.5 * (shi - slo));
            f.with_scale_range(c - half, c + half)
        })
        .collect();
    notes.extend(dropped);
    if points[best].run.stands {
        notes
            .push("the best point of the path stands: the target lies in a region of standing blocks".into());
    }
    Ok(AscentReport { direction, points, best, surface_factors, notes })
}
