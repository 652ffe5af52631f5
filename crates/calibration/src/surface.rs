//! Stage 3 and 4: the Box-Behnken response surface and the solve for the
//! target.
//!
//! Box-Behnken over the selected factors (a face-centred central composite
//! when only two go on: Box-Behnken needs three). When no run stands, the
//! full quadratic is fitted by least squares, reduced by hierarchical
//! backward elimination and analysed as Design-Expert does (ANOVA, fit
//! statistics, the actual-unit equation). When some stand, the same model
//! is fitted by the censored-normal likelihood, reduced by likelihood-ratio
//! tests; the least-squares ANOVA through the 90.00 values is kept in the
//! report for comparison and marked as biased. When so many stand that the
//! censored fit cannot estimate the quadratic, the region is halved about
//! the mean coded position of the runs that formed heaps (inside the old
//! region; its centre when none did) and the design rerun (`max_shrinks`
//! times); with no halving left the heaps get a plane. The solve finds the
//! settings whose predicted angle is the target, nearest the centre first
//! (`rsm::hit_target_with`), or, when the surface does not reach it, takes
//! the design run nearest the target.

use std::collections::BTreeMap;

use rsm::{
    actual_equation, anova, backward_eliminate, censored_backward_eliminate, fit_statistics, hit_target_with,
    lr_tests, Anova, Coding, FitStatistics, LrTest, Model,
};
use serde::{Deserialize, Serialize};

use crate::config::{CalibrationConfig, FactorSpec};
use crate::error::CalibError;
use crate::record::{settings_of, DesignRuns, RunRecord};
use crate::run_spec::Scenario;
use crate::runner::Runner;
use crate::screening::measured;

/// A term of the fitted surface.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TermEstimate {
    /// Term name in coded letters (A = first surface factor).
    pub term: String,
    /// Coded coefficient.
    pub coefficient: f64,
    /// Standard error.
    pub std_error: f64,
    /// p value (t test for least squares, Wald z for the censored fit).
    pub p_value: f64,
}

/// The fitted surface.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SurfaceFit {
    /// "least squares" or "censored-normal likelihood".
    pub method: String,
    /// The reduced model's formula.
    pub formula: String,
    /// Terms removed by the reduction, with their p values.
    pub removed: Vec<(String, f64)>,
    /// The reduced model's terms.
    pub terms: Vec<TermEstimate>,
    /// Least squares: the ANOVA of the reduced model.
    pub anova: Option<Anova>,
    /// Least squares: fit statistics.
    pub statistics: Option<FitStatistics>,
    /// Censored: likelihood-ratio tests of the reduced model's terms.
    pub lr_tests: Option<Vec<LrTest>>,
    /// Censored: σ of the latent response.
    pub sigma: Option<f64>,
    /// Least squares: the equation in actual units (SI; ln of the value for
    /// a log-scale factor), term by term.
    pub actual_equation: Option<Vec<(String, f64)>>,
    /// Censored: the least-squares ANOVA through the 90° values, for
    /// comparison only (biased).
    pub biased_least_squares_anova: Option<Anova>,
    /// Prediction at each run used in the fit (latent for the censored
    /// fit), in the order of the runs.
    pub predicted: Vec<f64>,
}

/// One setting that hits the target.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OptimumCandidate {
    /// Coded levels in the surface region.
    pub coded: Vec<f64>,
    /// Actual values by factor name.
    pub settings: BTreeMap<String, f64>,
    /// Predicted angle (the run's simulated angle when `from_run`).
    pub predicted_deg: f64,
    /// Coded distance from the centre.
    pub distance_from_center: f64,
    /// The surface does not reach the target inside the region, and this is
    /// the design run nearest it, not a solution of the surface.
    #[serde(default)]
    pub from_run: bool,
}

/// The surface outcome.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SurfaceReport {
    /// Design kind.
    pub design: String,
    /// The factors as coded for the final design.
    pub factors: Vec<FactorSpec>,
    /// The runs of the final design.
    pub runs: Vec<RunRecord>,
    /// Runs of designs abandoned for saturation.
    pub abandoned_runs: Vec<RunRecord>,
    /// How many runs of the final design stood.
    pub censored: usize,
    /// The fit.
    pub fit: SurfaceFit,
    /// Settings that hit the target, nearest the centre first; the first
    /// is the optimum.
    pub solutions: Vec<OptimumCandidate>,
    /// Notes for a person.
    pub notes: Vec<String>,
}

/// Runs the response-surface stage and the solve.
pub fn run_surface(
    cfg: &CalibrationConfig,
    region: &[FactorSpec],
    fixed: &[(FactorSpec, f64)],
    scenario: &Scenario,
    fidelity: &str,
    runner: &Runner,
) -> Result<SurfaceReport, CalibError> {
    let k = region.len();
    let mut factors = region.to_vec();
    let mut notes = Vec::new();
    let mut abandoned = Vec::new();
    let mut shrinks = 0;
    let base = {
        let mut m = cfg.base_model.clone();
        for (f, v) in fixed {
            f.parameter.apply(&mut m, *v);
        }
        m
    };
    loop {
        let design = if k >= 3 {
            doe::box_behnken(k, cfg.surface.center_points)?
        } else {
            notes.push(
                "two factors: a face-centred central composite replaces Box-Behnken (which needs three)"
                    .into(),
            );
            doe::central_composite(k, doe::CcdKind::FaceCentred, cfg.surface.center_points)?
        };
        let runs = DesignRuns {
            label: format!("surface s{shrinks}"),
            coded: &design.runs,
            factors: &factors,
            base: &base,
            seed0: cfg.seed + 200 + 100 * shrinks as u64,
        }
        .run(scenario, fidelity, runner, &format!("response surface ({})", design.kind))?;
        let ok = measured(&runs, &mut notes);
        let censored = runs.iter().filter(|r| r.stands).count();
        let x: Vec<Vec<f64>> = ok.iter().map(|&i| design.runs[i].clone()).collect();
        let y: Vec<f64> = ok.iter().map(|&i| runs[i].angle_deg).collect();
        let mut fitted = fit_surface(cfg, &factors, &Model::quadratic(k), &x, &y, censored);
        if fitted.is_err() && shrinks >= cfg.surface.max_shrinks {
            // No shrink left: the heaps may still estimate a plane.
            if let Ok(mut f) = fit_surface(cfg, &factors, &Model::linear(k), &x, &y, censored) {
                notes.push(format!(
                    "{censored} of {} runs stood: too few heaps for the quadratic, so the surface is a plane \
                     (main effects only) fitted to what the heaps can estimate; treat its optimum as a direction, \
                     not a point",
                    runs.len()
                ));
                f.method = format!("{}, main effects only", f.method);
                fitted = Ok(f);
            }
        }
        match fitted {
            Ok(fit) => {
                let solutions = solve(cfg, &factors, &fit)?;
                if solutions.is_empty() {
                    notes.push(format!(
                        "the surface does not reach {}° inside the region: the design run nearest the target \
                         is reported instead",
                        cfg.target_angle_deg
                    ));
                }
                let solutions = if solutions.is_empty() { nearest_run(cfg, &runs) } else { solutions };
                return Ok(SurfaceReport {
                    design: design.kind,
                    factors,
                    runs,
                    abandoned_runs: abandoned,
                    censored,
                    fit,
                    solutions,
                    notes,
                });
            }
            Err(e) if shrinks < cfg.surface.max_shrinks => {
                // Halve the region about the mean coded position of the
                // runs that formed heaps (kept inside the old region): the
                // region moves away from the standing blocks. With no heap
                // at all, about its centre.
                let heaps: Vec<usize> = ok.iter().copied().filter(|&i| !runs[i].stands).collect();
                let centre: Vec<f64> = (0..k)
                    .map(|j| {
                        if heaps.is_empty() {
                            0.0
                        } else {
                            let m =
                                heaps.iter().map(|&i| design.runs[i][j]).sum::<f64>() / heaps.len() as f64;
                            m.clamp(-0.5, 0.5)
                        }
                    })
                    .collect();
                let shown: Vec<String> = centre.iter().map(|c| format!("{c:+.2}")).collect();
                notes.push(format!(
                    "{censored} of {} runs stood and the surface cannot be estimated ({e}): the region is halved \
                     about coded ({}), {}, and the design rerun",
                    runs.len(),
                    shown.join(", "),
                    if heaps.is_empty() {
                        "its centre: no run formed a heap".to_string()
                    } else {
                        format!("the mean position of the {} runs that formed heaps", heaps.len())
                    }
                ));
                factors = factors
                    .iter()
                    .zip(&centre)
                    .map(|(f, c)| {
                        let (lo, hi) = f.scale_range();
                        let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
                        let m = mid + c * half;
                        f.with_scale_range(m - 0.5 * half, m + 0.5 * half)
                    })
                    .collect();
                abandoned.extend(runs);
                shrinks += 1;
            }
            Err(e) => {
                return Err(CalibError::Stuck(format!(
                    "response surface: {censored} of {} runs stood and no surface can be estimated ({e})",
                    runs.len()
                )))
            }
        }
    }
}

fn fit_surface(
    cfg: &CalibrationConfig,
    factors: &[FactorSpec],
    full: &Model,
    x: &[Vec<f64>],
    y: &[f64],
    censored: usize,
) -> Result<SurfaceFit, CalibError> {
    let alpha = cfg.surface.alpha_out;
    if censored == 0 {
        let red = backward_eliminate(full, x, y, alpha)?;
        let f = red.fit;
        let an = anova(&f)?;
        // A log-scale factor's equation is in ln(value).
        let coding: Vec<Coding> = factors
            .iter()
            .map(|fs| {
                let (lo, hi) = fs.scale_range();
                Coding::from_range(&fs.name, lo, hi)
            })
            .collect::<Result<_, _>>()?;
        let eq = actual_equation(&f, &coding)?.into_iter().map(|(t, c)| (t.name(), c)).collect();
        return Ok(SurfaceFit {
            method: "least squares (no run stood)".into(),
            formula: f.model.formula(),
            removed: red.removed,
            terms: estimates(&f.model, &f.coefficients, &f.std_errors, &f.p_values),
            statistics: Some(fit_statistics(&f)),
            anova: Some(an),
            lr_tests: None,
            sigma: None,
            actual_equation: Some(eq),
            biased_least_squares_anova: None,
            predicted: f.fitted.clone(),
        });
    }
    let (f, removed) = censored_backward_eliminate(full, x, y, 90.0, alpha)?;
    let tests = lr_tests(&f)?;
    let biased = rsm::fit(&f.model, x, y).ok().and_then(|g| anova(&g).ok());
    Ok(SurfaceFit {
        method: format!("censored-normal likelihood ({censored} runs at 90° censored)"),
        formula: f.model.formula(),
        removed,
        terms: estimates(&f.model, &f.coefficients, &f.std_errors, &f.p_values),
        anova: None,
        statistics: None,
        lr_tests: Some(tests),
        sigma: Some(f.sigma),
        actual_equation: None,
        biased_least_squares_anova: biased,
        predicted: x.iter().map(|p| f.predict(p)).collect(),
    })
}

/// One [`TermEstimate`] per term of `model`.
fn estimates(model: &Model, b: &[f64], se: &[f64], p: &[f64]) -> Vec<TermEstimate> {
    model
        .terms
        .iter()
        .enumerate()
        .map(|(j, t)| TermEstimate { term: t.name(), coefficient: b[j], std_error: se[j], p_value: p[j] })
        .collect()
}

/// The prediction of a [`SurfaceFit`] over `k` coded factors, built once
/// (the formula parsed and the coefficients ordered) and then evaluated
/// as often as a solve or a contour plot needs.
pub fn predictor(fit: &SurfaceFit, k: usize) -> impl Fn(&[f64]) -> f64 {
    let model = Model::parse(&fit.formula, k).expect("our own formula parses");
    let b: Vec<f64> = model
        .terms
        .iter()
        .map(|t| fit.terms.iter().find(|e| e.term == t.name()).map(|e| e.coefficient).unwrap_or(0.0))
        .collect();
    move |x: &[f64]| model.predict(&b, x)
}

fn solve(
    cfg: &CalibrationConfig,
    factors: &[FactorSpec],
    fit: &SurfaceFit,
) -> Result<Vec<OptimumCandidate>, CalibError> {
    let k = factors.len();
    let f = predictor(fit, k);
    let sols = hit_target_with(&f, k, cfg.target_angle_deg, 0.0, 90.0, 24, 0.25)?;
    Ok(sols
        .into_iter()
        .map(|s| {
            let v: Vec<f64> = factors.iter().zip(&s.x).map(|(fs, c)| fs.actual(*c)).collect();
            OptimumCandidate {
                settings: settings_of(factors, &v),
                coded: s.x,
                predicted_deg: s.predicted,
                distance_from_center: s.distance_from_center,
                from_run: false,
            }
        })
        .collect())
}

fn nearest_run(cfg: &CalibrationConfig, runs: &[RunRecord]) -> Vec<OptimumCandidate> {
    runs.iter()
        .min_by(|a, b| {
            (a.angle_deg - cfg.target_angle_deg).abs().total_cmp(&(b.angle_deg - cfg.target_angle_deg).abs())
        })
        .map(|r| OptimumCandidate {
            coded: r.coded.clone(),
            settings: r.settings.clone(),
            predicted_deg: r.angle_deg,
            distance_from_center: r.coded.iter().map(|c| c * c).sum::<f64>().sqrt(),
            from_run: true,
        })
        .into_iter()
        .collect()
}
