//! Calibrating a model's free parameters to every observable at once.
//!
//! Method: Levenberg-Marquardt on the whitened residuals z = (simulated −
//! measured)/σ, parameters scaled to [0, 1] over their ranges and kept
//! inside them, the Jacobian by forward differences. Why this and not a
//! surrogate or a derivative-free search: the objective is a sum of
//! squares of a few smooth observables, so Gauss-Newton steps converge in
//! a handful of iterations; each iteration costs p + 1 simulation points,
//! batched so the engine runs them in parallel and caches them; and the
//! Jacobian it needs anyway is exactly what the identifiability report
//! (rank, condition number, covariance, correlations) and the score tests
//! of [`crate::diagnose`] are built from. The same seeds at every point
//! (common random numbers) keep the differences from drowning in
//! seed-to-seed scatter.
//!
//! On a chaotic simulator common random numbers do not hold (nearby points
//! decorrelate), χ² is rugged on the scale of a standard error, and the
//! accept-if-lower rule ends on a lucky point. So the fit ends with a few
//! rounds of Gauss-Newton on a local quadratic response surface fitted to
//! a designed set of points (`refine.rs`, [`FitOptions::refine_rounds`];
//! not on the closed-form surrogate, whose χ² is smooth and where the
//! surface's wider design would only add curvature bias):
//! the surrogate-with-trust-region option the issue names, used where it
//! pays. The reported Jacobian is then the surface's slopes.
//!
//! The weights σ are fixed at the starting point (measurement uncertainty
//! and the standard error of the replicate mean there), so every iteration
//! minimises the same function.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::compare::{chi2_p, Comparison};
use crate::effects::Registry;
use crate::error::DiscoveryError;
use crate::measurement::MeasurementSet;
use crate::model_spec::{ModelSpec, ParamSet};
use crate::refine::{refine, Residuals};
use crate::simulate::{predict, Prediction, Simulator};

/// Options of [`fit`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct FitOptions {
    /// Replicate seeds at every point. Default: 1, 2, 3.
    pub seeds: Vec<u64>,
    /// Most iterations. Default: 30.
    pub max_iterations: usize,
    /// Finite-difference step, as a fraction of each range. Default: 0.02.
    pub step: f64,
    /// Stop when χ² falls by less than this fraction. Default: 1e-6.
    pub tolerance: f64,
    /// Stop when χ² falls by less than this (χ² units: far below its own
    /// scatter √(2·dof), so further steps change nothing that matters and
    /// cost engine runs). Default: 1e-3.
    pub chi2_tolerance: f64,
    /// Stop after this many rejected steps in a row. Default: 6.
    pub max_rejections: usize,
    /// Also compute profile-likelihood intervals (see
    /// [`FittedParameter::profile_ci95`]): a few simulation points per
    /// parameter and side. Default: false.
    pub profile: bool,
    /// Rounds of response-surface refinement after Levenberg-Marquardt
    /// (`refine.rs`: 4p + 1 points a round, 13 for two parameters), for a
    /// chaotic simulator only ([`Simulator::chaotic`]); 0 turns it off.
    /// Default: 4.
    pub refine_rounds: usize,
    /// Least radius of the refinement's design, as a fraction of each
    /// range (wide against the simulation scatter; the design reaches twice
    /// it). Default: 0.1.
    pub refine_radius: f64,
}

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            seeds: vec![1, 2, 3],
            max_iterations: 30,
            step: 0.02,
            tolerance: 1e-6,
            chi2_tolerance: 1e-3,
            max_rejections: 6,
            profile: false,
            refine_rounds: 4,
            refine_radius: 0.1,
        }
    }
}

/// A fitted free parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct FittedParameter {
    /// Name.
    pub parameter: String,
    /// Fitted value.
    pub value: f64,
    /// Standard error (from the Jacobian, σ known).
    pub se: f64,
    /// 95 % confidence interval (value ± 1.96 se).
    pub ci95: (f64, f64),
    /// The allowed range.
    pub range: (f64, f64),
    /// Whether it ended on a bound of its range.
    pub at_bound: bool,
    /// 95 % profile-likelihood interval, when asked for: where χ², with the
    /// other free parameters re-fitted, rises 3.84 above its minimum; the
    /// range bound (or 6.5 se out) where it never does. Unlike `ci95` it follows a
    /// χ² that is not quadratic.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profile_ci95: Option<(f64, f64)>,
}

/// What the data can and cannot pin.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Identifiability {
    /// Singular values of the whitened Jacobian (per unit of each scaled
    /// parameter), largest first.
    pub singular_values: Vec<f64>,
    /// Numerical rank (singular values above 1e-6 of the largest).
    pub rank: usize,
    /// Largest over smallest singular value (∞ when rank-deficient).
    pub condition_number: f64,
    /// Parameter correlation matrix (rows in `free` order).
    pub correlations: Vec<Vec<f64>>,
    /// Plain warnings: unpinned parameters, confounded pairs, intervals
    /// the χ² scan contradicts.
    pub warnings: Vec<String>,
    /// The check of each linearised interval: χ² simulated at value ∓ 2 se
    /// (clamped to the range) minus the fitted χ². A quadratic χ² gives 4
    /// at both ends.
    pub interval_check: Vec<IntervalCheck>,
}

/// χ² rise at the ends of a ±2 se interval.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct IntervalCheck {
    /// The parameter.
    pub parameter: String,
    /// χ²(value − 2 se) − χ²(fit).
    pub below: f64,
    /// χ²(value + 2 se) − χ²(fit).
    pub above: f64,
    /// The rise the Jacobian predicts at both ends with the other free
    /// parameters held at the fit: 4 / (1 − R²), where R² is how much of
    /// this parameter's sensitivity the others explain (4 for one free
    /// parameter). A rise well below it means the χ² is flatter than its
    /// linearisation on that side and the interval too narrow.
    #[serde(default)]
    pub expected: f64,
}

/// The result of a fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct FitReport {
    /// The model with its free parameters at the fitted values.
    pub model: ModelSpec,
    /// Fitted free parameters.
    pub free: Vec<FittedParameter>,
    /// The comparison at the fitted point.
    pub comparison: Comparison,
    /// χ² at each accepted iterate (the start first), then at the
    /// response-surface estimate when it was refined (which may be higher:
    /// it is not chosen for being low).
    pub chi2_history: Vec<f64>,
    /// Iterations.
    pub iterations: usize,
    /// Simulation points evaluated.
    pub points_evaluated: usize,
    /// Identifiability at the fitted point.
    pub identifiability: Identifiability,
    /// Indices of the observations used (measurable at the start).
    pub used: Vec<usize>,
    /// Fixed weights σ of the used observations.
    pub sigma: Vec<f64>,
    /// Whitened Jacobian at the fit, `used.len()` rows × free columns, per
    /// unit of each parameter's scaled value.
    pub jacobian: Vec<Vec<f64>>,
    /// Whitened residuals z at the fit (used observations).
    pub z: Vec<f64>,
}

struct Problem<'a> {
    sim: &'a dyn Simulator,
    set: &'a MeasurementSet,
    base: ParamSet,
    names: Vec<String>,
    ranges: Vec<(f64, f64)>,
    measured: Vec<f64>,
    seeds: &'a [u64],
}

impl Problem<'_> {
    fn params(&self, u: &[f64]) -> ParamSet {
        let mut p = self.base.clone();
        for (k, name) in self.names.iter().enumerate() {
            let (lo, hi) = self.ranges[k];
            p.insert(name.clone(), lo + u[k] * (hi - lo));
        }
        p
    }

    /// Simulates points. When a batch of several fails, each point alone,
    /// and a point the scenario refuses (a slice too narrow for the
    /// model's interaction range) comes back unmeasurable (NaN): a step or
    /// design point there is rejected or left out, not fatal. A single
    /// point's failure is an error.
    fn eval(&self, us: &[Vec<f64>], stage: &str) -> Result<Vec<Prediction>, DiscoveryError> {
        let pts: Vec<ParamSet> = us.iter().map(|u| self.params(u)).collect();
        match predict(self.sim, self.set, &pts, self.seeds, stage) {
            Err(e) if pts.len() > 1 => {
                let n = self.measured.len();
                let alone: Vec<Option<Prediction>> = pts
                    .iter()
                    .map(|p| {
                        predict(self.sim, self.set, std::slice::from_ref(p), self.seeds, stage)
                            .ok()
                            .map(|mut v| v.remove(0))
                    })
                    .collect();
                if alone.iter().all(Option::is_none) {
                    return Err(e);
                }
                Ok(alone
                    .into_iter()
                    .map(|q| {
                        q.unwrap_or(Prediction {
                            mean: vec![f64::NAN; n],
                            se: vec![0.0; n],
                            sd: vec![0.0; n],
                        })
                    })
                    .collect())
            }
            r => r,
        }
    }
}

/// Whitened residual of the used observations (NaN where a run could not
/// measure one).
fn whiten(pred: &Prediction, measured: &[f64], used: &[usize], sigma: &[f64]) -> DVector<f64> {
    DVector::from_iterator(used.len(), used.iter().zip(sigma).map(|(&k, s)| (pred.mean[k] - measured[k]) / s))
}

/// χ² of a whitened residual; infinite when an observation measurable at
/// the start is not measurable here, so that losing an observation never
/// looks like fitting it.
fn chi2_of(z: &DVector<f64>) -> f64 {
    if z.iter().all(|v| v.is_finite()) {
        z.norm_squared()
    } else {
        f64::INFINITY
    }
}

/// Forward-difference Jacobian columns from the base and stepped points
/// (0 where the stepped run could not measure an observation).
fn jacobian(base: &DVector<f64>, stepped: &[DVector<f64>], steps: &[f64]) -> DMatrix<f64> {
    let mut j = DMatrix::zeros(base.len(), stepped.len());
    for (c, (col, h)) in stepped.iter().zip(steps).enumerate() {
        for r in 0..base.len() {
            let d = (col[r] - base[r]) / *h;
            j[(r, c)] = if d.is_finite() { d } else { 0.0 };
        }
    }
    j
}

/// Points for a Jacobian around `u`: each coordinate stepped by `h`
/// inwards (backwards at the upper bound).
fn stepped_points(u: &[f64], h: f64) -> (Vec<Vec<f64>>, Vec<f64>) {
    let mut pts = Vec::new();
    let mut steps = Vec::new();
    for k in 0..u.len() {
        let mut v = u.to_vec();
        let s = if u[k] + h <= 1.0 { h } else { -h };
        v[k] += s;
        pts.push(v);
        steps.push(s);
    }
    (pts, steps)
}

/// Identifiability of a whitened Jacobian (columns per unit of the scaled
/// parameters; `widths` converts to parameter units), the standard errors
/// in parameter units and the covariance of the scaled parameters.
pub(crate) fn identifiability(
    j: &DMatrix<f64>,
    names: &[String],
    widths: &[f64],
) -> (Identifiability, Vec<f64>, DMatrix<f64>) {
    let p = j.ncols();
    let svd = j.clone().svd(true, true);
    let mut sv: Vec<f64> = svd.singular_values.iter().copied().collect();
    sv.sort_by(|a, b| b.total_cmp(a));
    let smax = sv.first().copied().unwrap_or(0.0);
    let rank = sv.iter().filter(|s| **s > 1e-6 * smax && **s > 0.0).count();
    let condition_number = if rank == p && p > 0 { smax / sv[p - 1] } else { f64::INFINITY };
    let jtj = j.transpose() * j;
    let cov = jtj.clone().pseudo_inverse(1e-12 * smax * smax).unwrap_or_else(|_| DMatrix::zeros(p, p));
    let se: Vec<f64> = (0..p).map(|k| cov[(k, k)].max(0.0).sqrt() * widths[k]).collect();
    let mut corr = vec![vec![0.0; p]; p];
    let mut warnings = Vec::new();
    for a in 0..p {
        for b in 0..p {
            let d = (cov[(a, a)] * cov[(b, b)]).sqrt();
            corr[a][b] = if d > 0.0 { cov[(a, b)] / d } else { f64::NAN };
        }
    }
    if rank < p {
        if let Some(v) = svd.v_t.as_ref() {
            // The row of Vᵀ with the smallest singular value: a direction
            // the data do not see.
            let (k, _) =
                svd.singular_values.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1)).expect("p > 0");
            let combo: Vec<String> = (0..p)
                .filter(|&c| v[(k, c)].abs() > 0.1)
                .map(|c| format!("{:+.2}·{}", v[(k, c)], names[c]))
                .collect();
            warnings.push(format!(
                "the data cannot pin {} parameter(s): rank {rank} of {p}; the combination {} is unconstrained",
                p - rank,
                combo.join(" ")
            ));
        }
    }
    for k in 0..p {
        let pinned = 1.96 * se[k] < 0.5 * widths[k];
        if !pinned {
            warnings.push(format!(
                "{} is not pinned by these data: its 95 % interval (±{:.3e}) is wider than half its range",
                names[k],
                1.96 * se[k]
            ));
        }
    }
    for a in 0..p {
        for b in (a + 1)..p {
            if corr[a][b].abs() > 0.95 {
                warnings.push(format!(
                    "{} and {} are confounded (correlation {:+.3}): the data fix a combination, not each",
                    names[a], names[b], corr[a][b]
                ));
            }
        }
    }
    (
        Identifiability {
            singular_values: sv,
            rank,
            condition_number,
            correlations: corr,
            warnings,
            interval_check: Vec::new(),
        },
        se,
        cov,
    )
}

/// A (low, high) interval in parameter units.
type Interval = (f64, f64);

/// Multiples of the linearised se at which each side of a profile is
/// sampled.
const PROFILE_STEPS: [f64; 5] = [1.0, 2.0, 3.0, 4.5, 6.5];

/// χ² rise that bounds a 95 % profile-likelihood interval (χ²₁ quantile).
const PROFILE_RISE: f64 = 3.841_458_820_694_124;

/// Profile-likelihood intervals of every free parameter, in parameter
/// units, and the number of points simulated.
///
/// Along each parameter k, on each side, at [`PROFILE_STEPS`] times its
/// linearised se (clamped to the range), the other parameters are first
/// placed where the linearisation puts their optimum (their conditional
/// mean given k, from the covariance) and then moved by one Gauss-Newton
/// step with the fit's Jacobian; the lower of the two χ² is the profile
/// there. The interval ends where the profile first rises
/// [`PROFILE_RISE`] above the fit (linear interpolation between samples),
/// or at the farthest sample (the range bound, or 6.5 se out) when it
/// never does. Two batches of simulations
/// for all parameters and sides together.
fn profile_intervals(
    pb: &Problem<'_>,
    u: &[f64],
    j: &DMatrix<f64>,
    cov: &DMatrix<f64>,
    chi2: f64,
    used: &[usize],
    sigma: &[f64],
) -> Result<(Vec<Option<Interval>>, usize), DiscoveryError> {
    let p = u.len();
    let widths: Vec<f64> = pb.ranges.iter().map(|r| r.1 - r.0).collect();
    // (parameter, side, step) → the point on the linearised profile path.
    let mut keys = Vec::new();
    let mut first = Vec::new();
    for k in 0..p {
        let se_k = cov[(k, k)].max(0.0).sqrt();
        if !(se_k.is_finite() && se_k > 0.0) {
            continue;
        }
        for side in [-1.0, 1.0] {
            for c in PROFILE_STEPS {
                let mut v = u.to_vec();
                v[k] = (u[k] + side * c * se_k).clamp(0.0, 1.0);
                let dk = v[k] - u[k];
                for o in (0..p).filter(|&o| o != k) {
                    v[o] = (u[o] + cov[(o, k)] / cov[(k, k)] * dk).clamp(0.0, 1.0);
                }
                keys.push((k, side, c));
                first.push(v);
            }
        }
    }
    if first.is_empty() {
        return Ok((vec![None; p], 0));
    }
    let preds = pb.eval(&first, "fit: profile")?;
    let z1: Vec<DVector<f64>> = preds.iter().map(|q| whiten(q, &pb.measured, used, sigma)).collect();
    // One Gauss-Newton step in the other parameters, with the fit's Jacobian.
    let mut second = Vec::new();
    for ((k, _, _), (v, z)) in keys.iter().zip(first.iter().zip(&z1)) {
        let others: Vec<usize> = (0..p).filter(|o| o != k).collect();
        let mut w = v.clone();
        if !others.is_empty() && z.iter().all(|x| x.is_finite()) {
            let jo = j.select_columns(&others);
            let a = jo.transpose() * &jo;
            if let Some(d) = a.lu().solve(&(-(jo.transpose() * z))) {
                for (i, &o) in others.iter().enumerate() {
                    w[o] = (w[o] + d[i]).clamp(0.0, 1.0);
                }
            }
        }
        second.push(w);
    }
    let need: Vec<usize> = (0..second.len()).filter(|&i| second[i] != first[i]).collect();
    let batch: Vec<Vec<f64>> = need.iter().map(|&i| second[i].clone()).collect();
    let preds2 = if batch.is_empty() { Vec::new() } else { pb.eval(&batch, "fit: profile refit")? };
    let mut rise: Vec<f64> = z1.iter().map(|z| chi2_of(z) - chi2).collect();
    for (&i, q) in need.iter().zip(&preds2) {
        let r = chi2_of(&whiten(q, &pb.measured, used, sigma)) - chi2;
        if r.is_finite() && (rise[i].is_nan() || r < rise[i]) {
            rise[i] = r;
        }
    }
    let mut out = vec![None; p];
    for k in 0..p {
        let mut ends = [0.0; 2];
        let mut found = false;
        for (e, side) in [-1.0, 1.0].iter().enumerate() {
            let samples: Vec<(f64, f64)> = keys
                .iter()
                .zip(&first)
                .zip(&rise)
                .filter(|(((kk, sd, _), _), _)| *kk == k && sd == side)
                .map(|((_, v), r)| (v[k], *r))
                .collect();
            if samples.is_empty() {
                continue;
            }
            found = true;
            // Walk outwards from the fit (u[k], rise 0).
            let mut prev = (u[k], 0.0);
            // Never crossed: the farthest sample (the range bound, or
            // 6.5 se out), where the profile is still below the rise.
            let mut end = samples.last().map_or(u[k], |s| s.0);
            for &(x, r) in &samples {
                if r >= PROFILE_RISE {
                    let t = if r > prev.1 {
                        (PROFILE_RISE - prev.1.max(0.0)) / (r - prev.1.max(0.0))
                    } else {
                        1.0
                    };
                    end = prev.0 + t.clamp(0.0, 1.0) * (x - prev.0);
                    break;
                }
                prev = (x, r);
            }
            ends[e] = pb.ranges[k].0 + end * widths[k];
        }
        if found {
            out[k] = Some((ends[0], ends[1]));
        }
    }
    Ok((out, first.len() + batch.len()))
}

/// Fits the free parameters of `model` to every observable of `set`.
pub fn fit(
    sim: &dyn Simulator,
    set: &MeasurementSet,
    model: &ModelSpec,
    registry: &Registry,
    opts: &FitOptions,
) -> Result<FitReport, DiscoveryError> {
    if model.free.is_empty() {
        return Err(DiscoveryError::Refused(
            "the model has no free parameter: nothing to fit (list some under \"free\")".into(),
        ));
    }
    if opts.seeds.is_empty() {
        return Err(DiscoveryError::Refused("fit needs at least one seed".into()));
    }
    let obs = set.observations();
    let base = model.resolve(registry);
    let names: Vec<String> = model.free.iter().map(|f| f.parameter.clone()).collect();
    let ranges: Vec<(f64, f64)> = model.free.iter().map(|f| (f.low, f.high)).collect();
    let widths: Vec<f64> = ranges.iter().map(|r| r.1 - r.0).collect();
    let pb = Problem {
        sim,
        set,
        base: base.clone(),
        names: names.clone(),
        ranges: ranges.clone(),
        measured: obs.iter().map(|o| o.value).collect(),
        seeds: &opts.seeds,
    };
    let mut u: Vec<f64> =
        names.iter().zip(&ranges).map(|(n, (lo, hi))| ((base[n] - lo) / (hi - lo)).clamp(0.0, 1.0)).collect();
    let h = opts.step.clamp(1e-6, 0.5);

    // The start with its Jacobian, in one batch.
    let (pts, mut steps) = stepped_points(&u, h);
    let mut batch = vec![u.clone()];
    batch.extend(pts);
    let preds = pb.eval(&batch, "fit: start")?;
    let mut points_evaluated = batch.len();
    let start = &preds[0];
    let used: Vec<usize> = (0..obs.len()).filter(|&k| start.mean[k].is_finite()).collect();
    if used.is_empty() {
        return Err(DiscoveryError::Refused(
            "no observation could be simulated at the start: nothing to fit".into(),
        ));
    }
    let sigma: Vec<f64> =
        used.iter().map(|&k| (obs[k].uncertainty.powi(2) + start.se[k].powi(2)).sqrt()).collect();
    let mut z = whiten(start, &pb.measured, &used, &sigma);
    let mut j = jacobian(
        &z,
        &preds[1..].iter().map(|p| whiten(p, &pb.measured, &used, &sigma)).collect::<Vec<_>>(),
        &steps,
    );
    let mut best_pred = start.clone();
    let mut chi2 = chi2_of(&z);
    let mut history = vec![chi2];
    let mut lambda = 1e-2;
    let mut iterations = 0;
    let mut rejections = 0;
    while iterations < opts.max_iterations {
        iterations += 1;
        let jtj = j.transpose() * &j;
        let g = j.transpose() * &z;
        let mut a = jtj.clone();
        for k in 0..a.nrows() {
            a[(k, k)] += lambda * jtj[(k, k)].max(1e-12);
        }
        // A parameter on a bound that the gradient pushes outward stays
        // there for this step (the active set of a bounded Levenberg-
        // Marquardt): clamping its share of a joint step afterwards would
        // spoil the others' and stall the fit on the bound.
        let mut rhs = -&g;
        for k in 0..u.len() {
            if (u[k] <= 0.0 && g[k] > 0.0) || (u[k] >= 1.0 && g[k] < 0.0) {
                for m in 0..u.len() {
                    a[(k, m)] = 0.0;
                    a[(m, k)] = 0.0;
                }
                a[(k, k)] = 1.0;
                rhs[k] = 0.0;
            }
        }
        let Some(delta) = a.lu().solve(&rhs) else { break };
        let trial: Vec<f64> = u.iter().zip(delta.iter()).map(|(a, d)| (a + d).clamp(0.0, 1.0)).collect();
        let moved = trial.iter().zip(&u).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        if moved < 1e-9 {
            break;
        }
        // The trial point and its Jacobian points together: one batch.
        let (pts, trial_steps) = stepped_points(&trial, h);
        let mut batch = vec![trial.clone()];
        batch.extend(pts);
        let preds = pb.eval(&batch, &format!("fit: iteration {iterations}"))?;
        points_evaluated += batch.len();
        let zt = whiten(&preds[0], &pb.measured, &used, &sigma);
        let chi2_t = chi2_of(&zt);
        if chi2_t < chi2 {
            rejections = 0;
            let drop = chi2 - chi2_t;
            let gain = drop / chi2.max(1e-300);
            u = trial;
            z = zt;
            steps = trial_steps;
            j = jacobian(
                &z,
                &preds[1..].iter().map(|p| whiten(p, &pb.measured, &used, &sigma)).collect::<Vec<_>>(),
                &steps,
            );
            best_pred = preds[0].clone();
            chi2 = chi2_t;
            history.push(chi2);
            lambda = (lambda / 3.0).max(1e-9);
            if gain < opts.tolerance || drop < opts.chi2_tolerance {
                break;
            }
        } else {
            lambda *= 4.0;
            rejections += 1;
            if lambda > 1e8 || rejections >= opts.max_rejections {
                break;
            }
        }
    }
    // Then Gauss-Newton on a local response surface, which averages the
    // scatter that Levenberg-Marquardt's accept-if-lower rule selects on.
    if opts.refine_rounds > 0 && sim.chaotic() {
        let (_, se0, _) = identifiability(&j, &names, &widths);
        let se_scaled: Vec<f64> = se0.iter().zip(&widths).map(|(s, w)| s / w).collect();
        let mut eval = |pts: &[Vec<f64>], round: usize| -> Result<Vec<Residuals>, DiscoveryError> {
            let preds = pb.eval(pts, &format!("fit: refine round {round}"))?;
            Ok(preds
                .iter()
                .map(|q| {
                    let z = whiten(q, &pb.measured, &used, &sigma);
                    z.iter().all(|v| v.is_finite()).then_some(z)
                })
                .collect())
        };
        if let Some(r) =
            refine(&u, &se_scaled, opts.refine_radius.clamp(1e-6, 0.25), opts.refine_rounds, &mut eval)?
        {
            points_evaluated += r.points;
            let preds = pb.eval(std::slice::from_ref(&r.u), "fit: refined")?;
            points_evaluated += 1;
            let zr = whiten(&preds[0], &pb.measured, &used, &sigma);
            if zr.iter().all(|v| v.is_finite()) {
                u = r.u;
                z = zr;
                j = r.jacobian;
                best_pred = preds[0].clone();
                chi2 = chi2_of(&z);
                history.push(chi2);
            }
        }
    }
    let (mut ident, se_params, cov) = identifiability(&j, &names, &widths);
    // Check each linearised interval where it matters: simulate its ends.
    // On a chaotic simulator the forward-difference Jacobian can be
    // dominated by scatter and the χ² surface rugged; then the ends do not
    // rise by the 4 a quadratic χ² gives.
    let mut ends = Vec::new();
    for k in 0..names.len() {
        let d = 2.0 * se_params[k] / widths[k];
        for sign in [-1.0, 1.0] {
            let mut v = u.clone();
            v[k] = (u[k] + sign * d).clamp(0.0, 1.0);
            ends.push(v);
        }
    }
    let end_preds = pb.eval(&ends, "fit: interval check")?;
    points_evaluated += ends.len();
    for k in 0..names.len() {
        let rise = |i: usize| chi2_of(&whiten(&end_preds[2 * k + i], &pb.measured, &used, &sigma)) - chi2;
        let (below, above) = (rise(0), rise(1));
        let d = 2.0 * se_params[k] / widths[k];
        let expected = d * d * j.column(k).norm_squared();
        // An end clamped onto the fit (the parameter at a bound of its
        // range) says nothing about the curvature.
        let moved = |i: usize| (ends[2 * k + i][k] - u[k]).abs() > 1e-12;
        let informative: Vec<f64> =
            [(0, below), (1, above)].iter().filter(|(i, _)| moved(*i)).map(|(_, r)| *r).collect();
        let least = informative.iter().copied().fold(f64::INFINITY, f64::min);
        if least < 0.0 {
            ident.warnings.push(format!(
                "χ² is lower at {} ∓ 2 se than at the fit ({below:+.2}, {above:+.2}): the fit stopped short of the \
                 minimum on a rugged χ² (simulation scatter); its interval is not reliable",
                names[k]
            ));
        } else if least < 0.5 * expected {
            ident.warnings.push(format!(
                "χ² rises only {below:.2} / {above:.2} at {} ∓ 2 se, where the Jacobian predicts {expected:.2}: the χ² \
                 is flatter than its linearisation and the interval understates the uncertainty (on that side by a \
                 factor of about {:.1})",
                names[k],
                (expected / least.max(1e-12)).sqrt()
            ));
        }
        ident.interval_check.push(IntervalCheck { parameter: names[k].clone(), below, above, expected });
    }
    let profiles = if opts.profile {
        let (p, n) = profile_intervals(&pb, &u, &j, &cov, chi2, &used, &sigma)?;
        points_evaluated += n;
        p
    } else {
        vec![None; names.len()]
    };
    let mut fitted = model.clone();
    let params = pb.params(&u);
    let mut free = Vec::new();
    for (k, name) in names.iter().enumerate() {
        let v = params[name];
        fitted.parameters.insert(name.clone(), v);
        free.push(FittedParameter {
            parameter: name.clone(),
            value: v,
            se: se_params[k],
            ci95: (v - 1.96 * se_params[k], v + 1.96 * se_params[k]),
            range: ranges[k],
            at_bound: u[k] <= 0.0 || u[k] >= 1.0,
            profile_ci95: profiles[k],
        });
    }
    let mut comparison = Comparison::new(set, &best_pred, names.len(), sim.name(), &opts.seeds);
    // The fit's weights are fixed at the start; report the misfit it
    // minimised.
    comparison.chi2 = chi2;
    comparison.chi2_per_dof = if comparison.dof > 0 { chi2 / comparison.dof as f64 } else { f64::NAN };
    comparison.p_value = chi2_p(chi2, comparison.dof);
    Ok(FitReport {
        model: fitted,
        free,
        comparison,
        chi2_history: history,
        iterations,
        points_evaluated,
        identifiability: ident,
        used,
        sigma,
        jacobian: (0..j.nrows()).map(|r| j.row(r).iter().copied().collect()).collect(),
        z: z.iter().copied().collect(),
    })
}

/// A model with nothing to fit, evaluated as it is, in the shape of a fit
/// (no free parameters, no iterations): what `discover` and `diagnose`
/// start from when a model has no free parameter.
pub fn evaluate(
    sim: &dyn Simulator,
    set: &MeasurementSet,
    model: &ModelSpec,
    registry: &Registry,
    seeds: &[u64],
) -> Result<FitReport, DiscoveryError> {
    let c = crate::compare::compare(sim, set, model, registry, seeds)?;
    let used: Vec<usize> = (0..c.rows.len()).filter(|&k| c.rows[k].z.is_finite()).collect();
    if used.is_empty() {
        return Err(DiscoveryError::Refused("no observation could be simulated".into()));
    }
    Ok(FitReport {
        model: model.clone(),
        free: Vec::new(),
        chi2_history: vec![c.chi2],
        iterations: 0,
        points_evaluated: 1,
        identifiability: Identifiability {
            singular_values: Vec::new(),
            rank: 0,
            condition_number: f64::NAN,
            correlations: Vec::new(),
            warnings: Vec::new(),
            interval_check: Vec::new(),
        },
        sigma: used.iter().map(|&k| c.rows[k].sigma).collect(),
        z: used.iter().map(|&k| c.rows[k].z).collect(),
        jacobian: vec![Vec::new(); used.len()],
        used,
        comparison: c,
    })
}
