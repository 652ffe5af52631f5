//! The experiment that tells rival model forms apart.
//!
//! For every candidate experiment (a scenario under stated conditions,
//! from the catalogue below or the user's list) each rival form's
//! prediction is simulated at its fitted parameters, with the slopes of
//! that prediction in each of its free parameters (forward differences,
//! the fit's step). If form A were true and the experiment measured with
//! the user's stated uncertainty σ_u, form B refitted to the old data and
//! the new would rise in χ² by the non-centrality
//!
//! λ(A→B) = min_δ ‖z_B + J_B δ‖² + ‖−d + J'_B δ‖² − min_δ ‖z_B + J_B δ‖²,
//!
//! where z_B and J_B are B's whitened residuals and Jacobian on the data
//! it was fitted to, d = (y_A − y_B)/σ the whitened difference of the
//! predictions on the new experiment (σ² = σ_u² + both simulations'
//! standard errors²) and J'_B B's whitened slopes there: the
//! T-optimality criterion of Atkinson and Fedorov (1975) for
//! discriminating two models, linearised so that the refit of the wrong
//! form can absorb what its parameters can mimic (without the refit, the
//! criterion of Box and Hill 1967 at fixed parameters, reported beside
//! it). The separation of a pair is √λ in σ, the smaller of its two
//! directions (the experiment must separate them whichever is true), and
//! a candidate's score is the smallest separation between the best form
//! and any rival. The top candidates are proposed.
//!
//! The catalogue, built from the measurement set's own conditions: the
//! collapse as the set reads it (periodic slice, a 25 mm walled box, a
//! 100 mm box); the direct shear, the wall friction test and confined
//! compression at the set's stresses (or 50-400 kPa when it has none), at
//! a quarter of them and at four times them; the furrow only when the set
//! has one (its conditions are the user's set-up, not ours to invent).

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::effects::Registry;
use crate::error::DiscoveryError;
use crate::fit::{FitOptions, FitReport};
use crate::fit_book::describe;
use crate::measurement::{Conditions, MeasurementSet};
use crate::model_spec::ParamSet;
use crate::simulate::{predict, Simulator};
use crate::synth::{Noise, Plan, PlannedExperiment, PlannedObservable};
use scenarios::ScenarioKind;

/// Options of the proposal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct ProposeOptions {
    /// The uncertainty with which the user would measure a proposed
    /// experiment. Default: [`Noise::default`] (3 %, 1° on angles, with
    /// its floors).
    pub uncertainty: Noise,
    /// Candidate experiments; empty: the catalogue built from the
    /// measurement set ([`catalogue`]). Default: empty.
    pub candidates: Vec<PlannedExperiment>,
    /// How many proposals to report. Default: 3.
    pub top: usize,
}

impl Default for ProposeOptions {
    fn default() -> Self {
        Self { uncertainty: Noise::default(), candidates: Vec::new(), top: 3 }
    }
}

/// How well one experiment separates two forms.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct PairSeparation {
    /// One form (effects joined by "+").
    pub a: String,
    /// The other.
    pub b: String,
    /// √λ with both refitted, the smaller direction (σ).
    pub sigma: f64,
    /// √λ at the fitted parameters, no refit (σ): an upper bound.
    pub fixed_sigma: f64,
}

/// A proposed experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Proposal {
    /// What to measure (a plan entry: `cargo xtask synth` takes it).
    pub experiment: PlannedExperiment,
    /// The smallest separation between the best form and a rival (σ).
    pub sigma: f64,
    /// Every pair's separation.
    pub pairs: Vec<PairSeparation>,
}

/// The forms' predictions on one experiment: mean, standard error and
/// the mean at each free parameter's step, per form.
struct Predicted {
    mean: Vec<f64>,
    se: Vec<f64>,
    stepped: Vec<Vec<f64>>,
    step: Vec<f64>,
}

/// Ranks the candidate experiments by how well they separate `forms`
/// (the best first, then its rivals), each a fit to `set`.
pub fn propose(
    sim: &dyn Simulator,
    set: &MeasurementSet,
    forms: &[FitReport],
    registry: &Registry,
    fit_opts: &FitOptions,
    opts: &ProposeOptions,
) -> Result<Vec<Proposal>, DiscoveryError> {
    if forms.len() < 2 {
        return Ok(Vec::new());
    }
    let candidates = if opts.candidates.is_empty() { catalogue(set) } else { opts.candidates.clone() };
    let mut out = Vec::new();
    for e in candidates {
        let plan = Plan { experiments: vec![e.clone()] };
        plan.validate("(proposal candidates)")?;
        let skeleton = plan.skeleton();
        let mut points: Vec<ParamSet> = Vec::new();
        let mut steps: Vec<Vec<f64>> = Vec::new();
        for f in forms {
            let base = f.model.resolve(registry);
            points.push(base.clone());
            let mut s = Vec::new();
            for p in &f.model.free {
                let (lo, hi) = (p.low, p.high);
                let v = base[&p.parameter];
                let u = (v - lo) / (hi - lo);
                let h = if u + fit_opts.step <= 1.0 { fit_opts.step } else { -fit_opts.step };
                let mut q = base.clone();
                q.insert(p.parameter.clone(), lo + (u + h) * (hi - lo));
                points.push(q);
                s.push(h);
            }
            steps.push(s);
        }
        let stage = format!("propose: {}", e.name);
        let preds = predict(sim, &skeleton, &points, &fit_opts.seeds, &stage)?;
        let mut k = 0;
        let mut per_form = Vec::new();
        for s in steps {
            let base = &preds[k];
            let stepped = (0..s.len()).map(|j| preds[k + 1 + j].mean.clone()).collect();
            k += 1 + s.len();
            per_form.push(Predicted { mean: base.mean.clone(), se: base.se.clone(), stepped, step: s });
        }
        let units: Vec<String> = skeleton.observations().iter().map(|o| o.unit.clone()).collect();
        let names: Vec<String> = forms.iter().map(|f| describe(&f.model.effects)).collect();
        let mut pairs = Vec::new();
        for b in 1..forms.len() {
            let ab = separation(&per_form[0], &per_form[b], &forms[b], &units, &opts.uncertainty);
            let ba = separation(&per_form[b], &per_form[0], &forms[0], &units, &opts.uncertainty);
            pairs.push(PairSeparation {
                a: names[0].clone(),
                b: names[b].clone(),
                sigma: ab.0.min(ba.0).sqrt(),
                fixed_sigma: ab.1.min(ba.1).sqrt(),
            });
        }
        let sigma = pairs.iter().map(|p| p.sigma).fold(f64::INFINITY, f64::min);
        out.push(Proposal { experiment: e, sigma: if sigma.is_finite() { sigma } else { 0.0 }, pairs });
    }
    out.sort_by(|a, b| b.sigma.total_cmp(&a.sigma));
    out.truncate(opts.top);
    Ok(out)
}

/// λ(A→B) refitted and at fixed parameters: A is the truth, B is refitted.
fn separation(a: &Predicted, b: &Predicted, fb: &FitReport, units: &[String], noise: &Noise) -> (f64, f64) {
    let m = a.mean.len();
    let p = fb.model.free.len();
    let rows: Vec<usize> = (0..m).filter(|&i| a.mean[i].is_finite() && b.mean[i].is_finite()).collect();
    let sigma: Vec<f64> = rows
        .iter()
        .map(|&i| {
            let u = noise.sd(&units[i], a.mean[i]);
            (u * u + a.se[i] * a.se[i] + b.se[i] * b.se[i]).sqrt()
        })
        .collect();
    let d: Vec<f64> = rows.iter().zip(&sigma).map(|(&i, s)| (a.mean[i] - b.mean[i]) / s).collect();
    let fixed: f64 = d.iter().map(|x| x * x).sum();
    let n = fb.z.len();
    let jnew = DMatrix::from_fn(rows.len(), p, |r, k| {
        let i = rows[r];
        let v = (b.stepped[k][i] - b.mean[i]) / (sigma[r] * b.step[k]);
        if v.is_finite() {
            v
        } else {
            0.0
        }
    });
    let j =
        DMatrix::from_fn(n, p, |r, k| fb.jacobian.get(r).and_then(|row| row.get(k)).copied().unwrap_or(0.0));
    let z = DVector::from_vec(fb.z.clone());
    let stacked =
        DMatrix::from_fn(n + rows.len(), p, |r, k| if r < n { j[(r, k)] } else { jnew[(r - n, k)] });
    let rhs = DVector::from_fn(n + rows.len(), |r, _| if r < n { z[r] } else { -d[r - n] });
    let refit = min_residual(&stacked, &rhs) - min_residual(&j, &z);
    (refit.max(0.0), fixed)
}

/// min_δ ‖b + A δ‖².
fn min_residual(a: &DMatrix<f64>, b: &DVector<f64>) -> f64 {
    if a.ncols() == 0 {
        return b.norm_squared();
    }
    let ata = a.transpose() * a;
    let tol = 1e-12 * ata.norm().max(1e-300);
    match ata.pseudo_inverse(tol) {
        Ok(inv) => {
            let delta = -(inv * a.transpose() * b);
            (b + a * delta).norm_squared()
        }
        Err(_) => b.norm_squared(),
    }
}

/// The built-in candidate experiments for `set` (see the module's docs).
pub fn catalogue(set: &MeasurementSet) -> Vec<PlannedExperiment> {
    let stresses = set
        .experiments
        .iter()
        .find_map(|e| e.conditions.normal_stresses_kpa.clone())
        .unwrap_or_else(|| vec![50.0, 100.0, 200.0, 400.0]);
    let angle_definition = set
        .experiments
        .iter()
        .filter(|e| e.scenario == ScenarioKind::Collapse)
        .find_map(|e| e.conditions.angle_definition.clone());
    let obs = |name: &str, x: Vec<f64>| PlannedObservable { name: name.into(), x };
    let mut out = Vec::new();
    let heap = vec![obs("angle_of_repose", Vec::new()), obs("runout_length", Vec::new())];
    for (name, width, walls) in [
        ("collapse", None, false),
        ("collapse-walled-25mm", Some(25.0), true),
        ("collapse-100mm", Some(100.0), false),
    ] {
        out.push(PlannedExperiment {
            name: format!("proposed-{name}"),
            scenario: ScenarioKind::Collapse,
            conditions: Conditions {
                box_width_mm: width,
                side_walls: walls,
                angle_definition: angle_definition.clone(),
                ..Conditions::default()
            },
            observables: heap.clone(),
        });
    }
    for scale in [0.25, 1.0, 4.0] {
        let s: Vec<f64> = stresses.iter().map(|v| v * scale).collect();
        let pa: Vec<f64> = s.iter().map(|v| v * 1e3).collect();
        let range = format!("{}-{}kPa", fmt(s[0]), fmt(s[s.len() - 1]));
        let cond = Conditions { normal_stresses_kpa: Some(s.clone()), ..Conditions::default() };
        for (kind, label, observables) in [
            (ScenarioKind::Shear, "shear", vec![obs("peak_shear_stress", pa.clone())]),
            (ScenarioKind::WallFriction, "wall-friction", vec![obs("wall_shear_stress", pa.clone())]),
            (
                ScenarioKind::Compression,
                "oedometer",
                vec![obs("rebound_strain", Vec::new()), obs("loading_strain", pa.clone())],
            ),
        ] {
            out.push(PlannedExperiment {
                name: format!("proposed-{label}-{range}"),
                scenario: kind,
                conditions: cond.clone(),
                observables,
            });
        }
    }
    if let Some(f) = set.experiments.iter().find(|e| e.scenario == ScenarioKind::Furrow) {
        out.push(PlannedExperiment {
            name: "proposed-furrow".into(),
            scenario: ScenarioKind::Furrow,
            conditions: f.conditions.clone(),
            observables: ["furrow_width_mean", "furrow_depth_mean", "draught_force_mean"]
                .iter()
                .map(|n| obs(n, Vec::new()))
                .collect(),
        });
    }
    out
}

fn fmt(v: f64) -> String {
    if v.fract() == 0.0 {
        format!("{v:.0}")
    } else {
        format!("{v}")
    }
}
