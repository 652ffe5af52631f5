//! Stage 2b: where the path jumps from heaps to standing blocks, and
//! whether the target can be hit there.
//!
//! A cohesive collapse does not steepen smoothly into a standing block: the
//! heap branch tops out and then blocks stand. When the steepest heap of the
//! path of steepest ascent is below the target and the next point of the
//! path stands, the target lies in that jump, and a quadratic surface fitted
//! across it passes through the target where no simulation does. This stage
//! looks inside: `points` evenly spaced path coordinates strictly between
//! the steepest heap and the standing point after it, each run with `seeds`
//! replicate seeds (the censored response: some seeds stand, some heap).
//! Each point reports the fraction that stands, the heaps' angles and the
//! probability that a run lands within `within_deg` of the target (the
//! fraction of its seeds that do, with its 95 % Wilson interval). The
//! campaign's findings state where the jump lies, and whether any point
//! hits the target reproducibly.

use serde::{Deserialize, Serialize};

use crate::ascent::{path_values, selected_indices, AscentReport};
use crate::config::CalibrationConfig;
use crate::error::CalibError;
use crate::record::{model_at, run_spec, settings_of, RunRecord};
use crate::run_spec::Scenario;
use crate::runner::Runner;
use crate::screening::ScreeningReport;

/// One probed point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct JumpPoint {
    /// Path coordinate.
    pub t: f64,
    /// The runs, one a seed.
    pub runs: Vec<RunRecord>,
    /// The fraction that stood.
    pub stand_fraction: f64,
    /// The steepest heap (°; NaN when every run stood).
    pub steepest_heap_deg: f64,
    /// The fraction of runs within `within_deg` of the target.
    pub hit_fraction: f64,
    /// Its 95 % Wilson interval.
    pub hit_interval: (f64, f64),
}

/// What the probe found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct JumpReport {
    /// The path's steepest heap: its coordinate and angle (°).
    pub heap: (f64, f64),
    /// The coordinate of the standing point after it.
    pub stands_at: f64,
    /// The probed points, by t.
    pub points: Vec<JumpPoint>,
    /// The point with the highest hit fraction (`None` when none hit).
    pub best: Option<usize>,
    /// The target and the tolerance of a hit (°).
    pub target_deg: f64,
    /// See `target_deg`.
    pub within_deg: f64,
}

impl JumpReport {
    /// The finding in a sentence.
    pub fn finding(&self) -> String {
        let n: usize = self.points.iter().map(|p| p.runs.len()).sum();
        let stood: usize = self.points.iter().map(|p| p.runs.iter().filter(|r| r.stands).count()).sum();
        let top = self
            .points
            .iter()
            .map(|p| p.steepest_heap_deg)
            .filter(|a| a.is_finite())
            .fold(f64::NAN, f64::max);
        let (t, tol) = (self.target_deg, self.within_deg);
        match self.best {
            Some(i) => {
                let p = &self.points[i];
                format!(
                    "The target lies at a jump of the response along the path, between t = {:+.3} (a heap of \
                     {:.1}°) and t = {:+.3} (the block stands); inside it, at t = {:+.3}, {} of {} runs land \
                     within ±{tol}° of {t}° (probability {:.2}, 95 % interval {:.2}-{:.2}); {} of its runs stand.",
                    self.heap.0,
                    self.heap.1,
                    self.stands_at,
                    p.t,
                    p.runs.iter().filter(|r| hit(r, t, tol)).count(),
                    p.runs.len(),
                    p.hit_fraction,
                    p.hit_interval.0,
                    p.hit_interval.1,
                    p.runs.iter().filter(|r| r.stands).count()
                )
            }
            None => format!(
                "The target lies in a jump of the response: along the path the heaps top out at {:.1}° \
                 (t = {:+.3}) and at t = {:+.3} the block stands; {n} runs at {} points in between gave {stood} \
                 standing blocks and {}, none within ±{tol}° of {t}° (probability of a \
                 hit below {:.2}, the 95 % Wilson bound). A quadratic surface fitted across the jump can pass \
                 through {t}°; the simulations do not, so its optimum is not a calibrated model.",
                self.heap.1,
                self.heap.0,
                self.stands_at,
                self.points.len(),
                if top.is_nan() { "no heap".to_string() } else { format!("heaps of at most {top:.1}°") },
                wilson(0, n).1
            ),
        }
    }
    /// Where the calibration's optimum lies on the path, and the angle it
    /// stands for: the best point's coordinate and the mean of its hits,
    /// or, when no point hits, the path's steepest heap (coordinate and
    /// angle).
    pub fn optimum_point(&self) -> (f64, f64) {
        let Some(i) = self.best else { return self.heap };
        let p = &self.points[i];
        let hits: Vec<f64> =
            p.runs.iter().filter(|r| hit(r, self.target_deg, self.within_deg)).map(|r| r.angle_deg).collect();
        (p.t, hits.iter().sum::<f64>() / hits.len() as f64)
    }
}

fn hit(r: &RunRecord, target: f64, tol: f64) -> bool {
    !r.stands && (r.angle_deg - target).abs() <= tol
}

/// The 95 % Wilson score interval of `k` successes in `n` trials.
pub fn wilson(k: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (z, nf) = (1.959_963_984_540_054, n as f64);
    let p = k as f64 / nf;
    let centre = (p + z * z / (2.0 * nf)) / (1.0 + z * z / nf);
    let half = z / (1.0 + z * z / nf) * (p * (1.0 - p) / nf + z * z / (4.0 * nf * nf)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// The jump bracket of the path: the steepest heap whose next point (in t)
/// stands, when that heap is below the target by more than the tolerance
/// and no heap of the path reaches it.
fn bracket(a: &AscentReport, target: f64, tol: f64) -> Option<(f64, f64, f64)> {
    let heaps = a.points.iter().filter(|p| !p.run.stands && p.run.angle_deg.is_finite());
    if heaps.clone().any(|p| p.run.angle_deg >= target - tol) {
        return None;
    }
    (0..a.points.len().saturating_sub(1))
        .filter(|&i| !a.points[i].run.stands && a.points[i + 1].run.stands)
        .max_by(|&i, &j| a.points[i].run.angle_deg.total_cmp(&a.points[j].run.angle_deg))
        .map(|i| (a.points[i].t, a.points[i].run.angle_deg, a.points[i + 1].t))
}

/// Runs the probe when the path shows a jump over the target; `None`
/// otherwise or when switched off.
pub fn probe_jump(
    cfg: &CalibrationConfig,
    screening: &ScreeningReport,
    ascent: &AscentReport,
    scenario: &Scenario,
    fidelity: &str,
    runner: &Runner,
) -> Result<Option<JumpReport>, CalibError> {
    let j = &cfg.jump;
    let target = cfg.target_angle_deg;
    if j.points == 0 || j.seeds == 0 {
        return Ok(None);
    }
    let Some((t_heap, a_heap, t_stand)) = bracket(ascent, target, j.within_deg) else { return Ok(None) };
    let region = &screening.rounds.last().expect("a screening round").factors;
    let sel = selected_indices(screening);
    let ts: Vec<f64> =
        (1..=j.points).map(|k| t_heap + (t_stand - t_heap) * k as f64 / (j.points + 1) as f64).collect();
    let mut specs = Vec::new();
    for (k, &t) in ts.iter().enumerate() {
        let model = model_at(&cfg.base_model, region, &path_values(region, &sel, &ascent.direction, t));
        for s in 0..j.seeds {
            let seed = cfg.seed + 500 + (k * j.seeds + s) as u64;
            specs.push(run_spec(
                format!("jump t = {t:+.3} seed {seed}"),
                scenario,
                fidelity,
                model.clone(),
                seed,
            ));
        }
    }
    let obs = runner.run("jump probe", &specs)?;
    let points: Vec<JumpPoint> = ts
        .iter()
        .enumerate()
        .map(|(k, &t)| {
            let values = path_values(region, &sel, &ascent.direction, t);
            let block = k * j.seeds..(k + 1) * j.seeds;
            let runs: Vec<RunRecord> = specs[block.clone()]
                .iter()
                .zip(&obs[block])
                .map(|(sp, o)| RunRecord::new(sp, vec![t], settings_of(region, &values), o))
                .collect();
            let n = runs.len();
            let hits = runs.iter().filter(|r| hit(r, target, j.within_deg)).count();
            JumpPoint {
                t,
                stand_fraction: runs.iter().filter(|r| r.stands).count() as f64 / n as f64,
                steepest_heap_deg: runs
                    .iter()
                    .filter(|r| !r.stands && r.angle_deg.is_finite())
                    .map(|r| r.angle_deg)
                    .fold(f64::NAN, f64::max),
                hit_fraction: hits as f64 / n as f64,
                hit_interval: wilson(hits, n),
                runs,
            }
        })
        .collect();
    let best = (0..points.len())
        .filter(|&i| points[i].hit_fraction > 0.0)
        .max_by(|&a, &b| points[a].hit_fraction.total_cmp(&points[b].hit_fraction).then(b.cmp(&a)));
    Ok(Some(JumpReport {
        heap: (t_heap, a_heap),
        stands_at: t_stand,
        points,
        best,
        target_deg: target,
        within_deg: j.within_deg,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(angle: f64, stands: bool) -> RunRecord {
        RunRecord::of_angle(angle, stands)
    }

    #[test]
    fn a_hit_inside_the_jump_is_reported_with_its_probability() {
        let runs = vec![run(52.0, false), run(0.0, true), run(40.0, false)];
        let p = JumpPoint {
            t: 0.5,
            stand_fraction: 1.0 / 3.0,
            steepest_heap_deg: 52.0,
            hit_fraction: 1.0 / 3.0,
            hit_interval: wilson(1, 3),
            runs,
        };
        let r = JumpReport {
            heap: (0.0, 34.0),
            stands_at: 1.0,
            points: vec![p],
            best: Some(0),
            target_deg: 53.0,
            within_deg: 2.0,
        };
        let f = r.finding();
        assert!(f.contains("at t = +0.500, 1 of 3 runs land within ±2° of 53°"), "{f}");
        assert!(f.contains("probability 0.33") && f.contains("1 of its runs stand"), "{f}");
        assert_eq!(r.optimum_point(), (0.5, 52.0), "the best point and the mean of its hits");
        let none = JumpReport { best: None, ..r };
        assert_eq!(none.optimum_point(), (0.0, 34.0), "no hit: the path's steepest heap");
    }

    #[test]
    fn wilson_matches_its_closed_form_values() {
        // 0 of 9: the upper bound z²/(n + z²) = 3.8415/12.8415.
        let (lo, hi) = wilson(0, 9);
        assert!(lo.abs() < 1e-15, "{lo}");
        assert!((hi - 3.841_458_820_694_124 / 12.841_458_820_694_124).abs() < 1e-12, "{hi}");
        // 5 of 10 is symmetric about 0.5: 0.2366-0.7634 (the textbook values).
        let (lo, hi) = wilson(5, 10);
        assert!((lo - 0.2366).abs() < 1e-4 && (hi - 0.7634).abs() < 1e-4, "{lo} {hi}");
    }
}
