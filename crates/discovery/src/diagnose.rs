//! Which physical effect does the model lack? A score (Lagrange
//! multiplier) test per candidate effect, at the fitted model.
//!
//! For candidate c with parameter φ (off at 0), the sensitivity of every
//! whitened observation to φ is a finite difference from 0 to the
//! candidate's probe value: s = (ŷ(φ = probe) − ŷ(0))/(σ·probe), with the
//! same seeds as the fit. The part of s that the already-free parameters
//! can produce is projected out, s⊥ = (I − J J⁺) s, because a refit would
//! absorb it. Under the null hypothesis (the model is right and the
//! residuals z are noise of unit variance), T = −s⊥ᵀz/‖s⊥‖ is standard
//! normal; a positive T means switching the effect on (φ > 0) lowers the
//! misfit. The one-sided p value is 1 − Φ(T) (two-sided for a parameter
//! that may be negative, the wall-friction offset), the misfit predicted
//! after adding the effect is χ² − T², and φ̂ = T/‖s⊥‖ estimates its size.
//! Several candidates are tested at once, so detection is decided by
//! Holm's step-down correction at the family-wise level α (5 % by
//! default): "no missing effect" is a statement at that level.
//!
//! The score test is a linearisation at the fitted base model: it detects
//! reliably, but when the misfit is large two candidates may both look
//! able to explain it. The significant candidates with the largest scores
//! (`confirm_top`, 3 by default) are therefore refitted with the effect
//! added, and ranked by the refitted χ² (the likelihood-ratio statistic
//! χ²_base − χ²_with is reported): detection by the score, the choice by
//! the likelihood ratio. A refit counts only when it needs the effect: its
//! parameter's 95 % interval must exclude the off value. A refit that lowers
//! χ² with the effect at about zero found a better point of the base model
//! (on a simulator's rugged χ² the base fit can stop short of its
//! minimum), not the effect; when it lowers χ² by more than 3.84, and below
//! every refit that needs its effect, its other parameters are returned as
//! [`Diagnosis::restart`], a better start for the base fit, whose scores are
//! then taken at the wrong point.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};
use statrs::distribution::{ContinuousCDF, Normal};

use crate::effects::{EffectInfo, Registry};
use crate::error::DiscoveryError;
use crate::fit::{fit, FitOptions, FitReport};
use crate::measurement::MeasurementSet;
use crate::model_spec::ParamSet;
use crate::simulate::{predict, Prediction, Simulator};

/// Options of [`diagnose`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct DiagnoseOptions {
    /// Family-wise significance level. Default: 0.05.
    pub alpha: f64,
    /// Candidates to test by name; empty: every registered effect the
    /// model lacks. Default: empty.
    pub candidates: Vec<String>,
    /// Significant candidates refitted to confirm the choice (0: rank by
    /// the score alone). Default: 3.
    pub confirm_top: usize,
    /// Options of the confirming refits (their seeds are the baseline's).
    /// Default: [`FitOptions::default`].
    pub refit: FitOptions,
}

impl Default for DiagnoseOptions {
    fn default() -> Self {
        Self { alpha: 0.05, candidates: Vec::new(), confirm_top: 3, refit: FitOptions::default() }
    }
}

/// The test of one candidate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct CandidateTest {
    /// The effect.
    pub effect: EffectInfo,
    /// Score statistic T (standard normal under the null).
    pub statistic: f64,
    /// Its p value (one- or two-sided, see `effect.two_sided`).
    pub p_value: f64,
    /// Holm-adjusted p value.
    pub p_adjusted: f64,
    /// Whether it is significant at the family-wise level.
    pub significant: bool,
    /// Estimated parameter value (linearised, clamped to the range).
    pub estimate: f64,
    /// χ² predicted after adding the effect and refitting.
    pub predicted_chi2: f64,
    /// ‖s⊥‖/‖s‖: how much of the effect the free parameters cannot mimic
    /// (0: fully confounded or invisible in these observables).
    pub distinct_fraction: f64,
    /// The observations that carry the evidence, strongest first:
    /// (label, z, share of the statistic).
    pub evidence: Vec<(String, f64, f64)>,
    /// χ² after refitting with the effect added (confirmed candidates).
    pub refit_chi2: Option<f64>,
    /// The effect's parameter in that refit.
    pub refit_value: Option<f64>,
    /// Whether that refit needs the effect: its parameter's 95 % interval
    /// excludes the off value (0). A refit that does not is not a
    /// confirmation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub refit_needs_effect: Option<bool>,
    /// Why the candidate could not be tested (its runs failed).
    pub error: Option<String>,
}

/// The outcome.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Diagnosis {
    /// χ² of the fitted model.
    pub chi2: f64,
    /// Its degrees of freedom.
    pub dof: usize,
    /// P(χ²_dof ≥ χ²).
    pub misfit_p_value: f64,
    /// The level used.
    pub alpha: f64,
    /// Candidates, most significant first.
    pub ranked: Vec<CandidateTest>,
    /// The best significant candidate, if any.
    pub detected: Option<String>,
    /// A sentence for a person.
    pub summary: String,
    /// Effects asked for that are already in the model (not tested).
    pub skipped: Vec<String>,
    /// A better start for the base model's free parameters: those of a
    /// confirming refit that lowered χ² by more than 3.84 below the base
    /// fit, and below every refit that needs its effect, with the effect's
    /// parameter indistinguishable from off (the base fit stopped short of
    /// its minimum). `None` when no refit did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub restart: Option<Vec<(String, f64)>>,
}

fn std_normal_sf(t: f64) -> f64 {
    Normal::new(0.0, 1.0).map_or(f64::NAN, |n| 1.0 - n.cdf(t))
}

/// Holm's step-down adjusted p values (same order as `p`).
pub fn holm(p: &[f64]) -> Vec<f64> {
    let m = p.len();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| p[a].total_cmp(&p[b]));
    let mut adj = vec![1.0; m];
    let mut running = 0.0f64;
    for (rank, &i) in order.iter().enumerate() {
        running = running.max(((m - rank) as f64 * p[i]).min(1.0));
        adj[i] = running;
    }
    adj
}

/// Tests every candidate effect that the fitted model `base` lacks (a
/// [`crate::fit()`] result, or [`crate::fit::evaluate`] for a model with
/// nothing to fit).
pub fn diagnose(
    sim: &dyn Simulator,
    set: &MeasurementSet,
    base: &FitReport,
    registry: &Registry,
    opts: &DiagnoseOptions,
) -> Result<Diagnosis, DiscoveryError> {
    let seeds = &base.comparison.seeds;
    let mut skipped = Vec::new();
    let mut candidates: Vec<EffectInfo> = Vec::new();
    let names: Vec<String> = if opts.candidates.is_empty() {
        registry.effects().into_iter().map(|e| e.name).collect()
    } else {
        opts.candidates.clone()
    };
    for name in names {
        let Some(e) = registry.effect(&name) else {
            return Err(DiscoveryError::Refused(format!("unknown candidate effect \"{name}\"")));
        };
        if base.model.effects.contains(&name) {
            if !opts.candidates.is_empty() {
                skipped.push(name);
            }
            continue;
        }
        // A candidate that replaces an effect of the model is not an
        // addition: the rival search weighs it as a swap.
        if e.conflict(&base.model.effects).is_some() {
            continue;
        }
        candidates.push(e);
    }
    let params = base.model.resolve(registry);
    let mut points: Vec<ParamSet> = vec![params.clone()];
    for c in &candidates {
        let mut p = params.clone();
        p.insert(c.parameter.clone(), c.probe);
        points.push(p);
    }
    // All points in one batch (parallel); if a run fails, each candidate
    // alone, so that one effect the scenario cannot simulate (a bridge
    // longer than a periodic slice allows) is reported, not fatal.
    let preds: Vec<Result<Prediction, String>> = match predict(sim, set, &points, seeds, "diagnose") {
        Ok(p) => p.into_iter().map(Ok).collect(),
        Err(_) => points
            .iter()
            .enumerate()
            .map(|(k, p)| {
                let stage = if k == 0 {
                    "diagnose: base".to_string()
                } else {
                    format!("diagnose: {}", candidates[k - 1].name)
                };
                predict(sim, set, std::slice::from_ref(p), seeds, &stage)
                    .map(|mut v| v.remove(0))
                    .map_err(|e| e.to_string())
            })
            .collect(),
    };
    let base_pred = match &preds[0] {
        Ok(p) => p.clone(),
        Err(e) => {
            return Err(DiscoveryError::Refused(format!(
                "the fitted model itself could not be simulated: {e}"
            )))
        }
    };
    let n = base.used.len();
    let z = DVector::from_vec(base.z.clone());
    let p_free = base.jacobian.first().map_or(0, |r| r.len());
    let j = DMatrix::from_fn(n, p_free, |r, c| base.jacobian[r][c]);
    // Projector onto the free parameters' span via the pseudo-inverse.
    let j_pinv = if p_free > 0 { j.clone().pseudo_inverse(1e-10).ok() } else { None };
    let labels: Vec<String> = base.used.iter().map(|&k| base.comparison.rows[k].label.clone()).collect();
    let chi2 = z.norm_squared();
    let mut tests = Vec::new();
    for (ci, c) in candidates.iter().enumerate() {
        let pc = match &preds[ci + 1] {
            Ok(p) => p,
            Err(e) => {
                tests.push(CandidateTest {
                    effect: c.clone(),
                    statistic: f64::NAN,
                    p_value: f64::NAN,
                    p_adjusted: f64::NAN,
                    significant: false,
                    estimate: f64::NAN,
                    predicted_chi2: f64::NAN,
                    distinct_fraction: f64::NAN,
                    evidence: Vec::new(),
                    refit_chi2: None,
                    refit_value: None,
                    refit_needs_effect: None,
                    error: Some(e.clone()),
                });
                continue;
            }
        };
        let s = DVector::from_iterator(
            n,
            base.used.iter().zip(&base.sigma).map(|(&k, sg)| {
                let d = (pc.mean[k] - base_pred.mean[k]) / (sg * c.probe);
                if d.is_finite() {
                    d
                } else {
                    0.0
                }
            }),
        );
        let s_perp = match &j_pinv {
            Some(pinv) => &s - &j * (pinv * &s),
            None => s.clone(),
        };
        let norm = s_perp.norm();
        let distinct = if s.norm() > 0.0 { norm / s.norm() } else { 0.0 };
        let (t, p, est, pred_chi2, evidence) = if norm > 1e-12 && distinct > 1e-6 {
            let t = -s_perp.dot(&z) / norm;
            let p = if c.two_sided { 2.0 * std_normal_sf(t.abs()) } else { std_normal_sf(t) };
            let helps = c.two_sided || t > 0.0;
            let est = (t / norm).clamp(c.range.0, c.range.1);
            let pred = if helps { (chi2 - t * t).max(0.0) } else { chi2 };
            let mut ev: Vec<(String, f64, f64)> =
                (0..n).map(|k| (labels[k].clone(), z[k], -s_perp[k] * z[k] / norm / t)).collect();
            ev.sort_by(|a, b| b.2.total_cmp(&a.2));
            ev.truncate(4);
            (t, p, est, pred, ev)
        } else {
            (0.0, 1.0, 0.0, chi2, Vec::new())
        };
        tests.push(CandidateTest {
            effect: c.clone(),
            statistic: t,
            p_value: p,
            p_adjusted: 1.0,
            significant: false,
            estimate: est,
            predicted_chi2: pred_chi2,
            distinct_fraction: distinct,
            evidence,
            refit_chi2: None,
            refit_value: None,
            refit_needs_effect: None,
            error: None,
        });
    }
    let adj = holm(&tests.iter().map(|t| t.p_value).collect::<Vec<_>>());
    for (t, a) in tests.iter_mut().zip(adj) {
        t.p_adjusted = a;
        t.significant = a < opts.alpha;
    }
    tests.sort_by(|a, b| {
        a.p_value.total_cmp(&b.p_value).then(b.statistic.abs().total_cmp(&a.statistic.abs()))
    });
    // Confirm the leading significant candidates by refitting with each.
    let confirm: Vec<usize> =
        (0..tests.len()).filter(|&k| tests[k].significant).take(opts.confirm_top).collect();
    let mut refits: Vec<Refit> = Vec::new();
    if confirm.len() > 1 {
        let refit_opts = FitOptions { seeds: seeds.clone(), profile: false, ..opts.refit.clone() };
        for &k in &confirm {
            let start = if tests[k].estimate != 0.0 { tests[k].estimate } else { tests[k].effect.probe };
            let m = base.model.with_effect(&tests[k].effect, start)?;
            let f = fit(sim, set, &m, registry, &refit_opts)?;
            let own = f.free.iter().find(|p| p.parameter == tests[k].effect.parameter);
            tests[k].refit_chi2 = Some(f.comparison.chi2);
            tests[k].refit_value = own.map(|p| p.value);
            let needed = own.is_some_and(|p| needs_effect(p.value, p.se));
            tests[k].refit_needs_effect = Some(needed);
            let others = f
                .free
                .iter()
                .filter(|p| p.parameter != tests[k].effect.parameter)
                .map(|p| (p.parameter.clone(), p.value))
                .collect();
            refits.push(Refit { chi2: f.comparison.chi2, needs_effect: needed, others });
        }
        // Confirmed candidates first, by refitted χ²; then those whose refit
        // did not need them; the rest keep their order.
        let key = |t: &CandidateTest| match t.refit_needs_effect {
            Some(true) => (0, t.refit_chi2.unwrap_or(f64::INFINITY)),
            Some(false) => (1, t.refit_chi2.unwrap_or(f64::INFINITY)),
            None => (2, f64::INFINITY),
        };
        tests.sort_by(|a, b| {
            let (ka, kb) = (key(a), key(b));
            ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1)).then(a.p_value.total_cmp(&b.p_value))
        });
    }
    let dof = base.comparison.dof;
    let misfit_p = crate::compare::chi2_p(chi2, dof);
    let detected = tests
        .iter()
        .find(|t| t.significant && t.refit_needs_effect != Some(false))
        .map(|t| t.effect.name.clone());
    let restart = better_start(chi2, &refits);
    let unneeded = tests.iter().any(|t| t.significant && t.refit_needs_effect == Some(false));
    let summary = match tests.iter().find(|t| Some(&t.effect.name) == detected.as_ref()) {
        Some(t) => summary(Some(t), chi2, dof, misfit_p, opts.alpha),
        None if unneeded => format!(
            "No missing effect confirmed: the significant candidates' refits left each effect's parameter \
             indistinguishable from off{}.",
            if restart.is_some() {
                ", and one lowered χ² by more than 3.84: the base fit had stopped short of its minimum; refit it \
                 from that point first"
            } else {
                ""
            }
        ),
        None => summary(None, chi2, dof, misfit_p, opts.alpha),
    };
    let summary = match &restart {
        Some(_) if detected.is_some() => format!(
            "{summary} But a refit without need of its effect fitted better still: the base fit stopped short of \
             its minimum; refit it from that point before adding anything."
        ),
        _ => summary,
    };
    Ok(Diagnosis {
        chi2,
        dof,
        misfit_p_value: misfit_p,
        alpha: opts.alpha,
        ranked: tests,
        detected,
        summary,
        skipped,
        restart,
    })
}

/// Whether a refit needs its effect: the parameter's 95 % interval
/// (value ± 1.96 se) excludes the off value, 0.
pub fn needs_effect(value: f64, se: f64) -> bool {
    value.abs() > 1.96 * se
}

/// One confirming refit, as [`better_start`] weighs it.
#[derive(Debug, Clone, PartialEq)]
pub struct Refit {
    /// Its χ².
    pub chi2: f64,
    /// Whether it needs its effect ([`needs_effect`]).
    pub needs_effect: bool,
    /// Its values of the base model's free parameters.
    pub others: Vec<(String, f64)>,
}

/// The better start for a base fit at `base_chi2` that the confirming
/// refits offer: the lowest refit that did not need its effect, when it
/// lies more than 3.84 below the base (the 5 % point of χ² with one degree
/// of freedom, so not a chance dip of the scatter) and below every refit
/// that did need its effect (else that effect is the better explanation).
/// None for a base model without free parameters: there is nothing to
/// start elsewhere, and its lower χ² is the scatter of a chaotic run.
pub fn better_start(base_chi2: f64, refits: &[Refit]) -> Option<Vec<(String, f64)>> {
    let needed = refits.iter().filter(|r| r.needs_effect).map(|r| r.chi2).fold(f64::INFINITY, f64::min);
    refits
        .iter()
        .filter(|r| !r.others.is_empty())
        .filter(|r| !r.needs_effect && r.chi2 < base_chi2 - 3.84 && r.chi2 < needed)
        .min_by(|a, b| a.chi2.total_cmp(&b.chi2))
        .map(|r| r.others.clone())
}

fn summary(detected: Option<&CandidateTest>, chi2: f64, dof: usize, p: f64, alpha: f64) -> String {
    let per = if dof > 0 { chi2 / dof as f64 } else { f64::NAN };
    match detected {
        Some(t) => {
            let obs: Vec<String> = t
                .evidence
                .iter()
                .filter(|e| e.2 > 0.0)
                .map(|e| format!("{} (z = {:+.1})", e.0, e.1))
                .collect();
            let (after, value) = match (t.refit_chi2, t.refit_value) {
                (Some(c), Some(v)) if c > chi2 => (
                    format!(
                        "leaves χ² at {c:.1} (refitted), above the base's {chi2:.1} ({dof} dof): the refit stopped \
                         short on a rugged χ² or against its parameter's range"
                    ),
                    v,
                ),
                (Some(c), Some(v)) => (format!("lowers χ² from {chi2:.1} ({dof} dof) to {c:.1} (refitted)"), v),
                _ => (
                    format!("lowers χ² from {chi2:.1} ({dof} dof) to about {:.1} (linearised)", t.predicted_chi2),
                    t.estimate,
                ),
            };
            format!(
                "The residuals point to {} ({}): p = {:.2e}, Holm-adjusted {:.2e} < {alpha}. Adding it {after}, \
                 with {} ≈ {:.3}. The observables whose residual pattern it matches: {}.",
                t.effect.name,
                t.effect.about,
                t.p_value,
                t.p_adjusted,
                t.effect.parameter,
                value,
                obs.join(", ")
            )
        }
        _ if p < alpha => format!(
            "The model misfits (χ²/dof = {per:.2}, p = {p:.2e}) but no candidate effect explains the pattern at the \
             {alpha} level (family-wise, Holm): the missing physics is not among the candidates tested."
        ),
        _ => format!(
            "No missing effect detected: no candidate is significant at the {alpha} level (family-wise, Holm), and the \
             misfit χ²/dof = {per:.2} (p = {p:.2}) is consistent with the uncertainties."
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn refit(chi2: f64, needs_effect: bool, mu: f64) -> Refit {
        Refit { chi2, needs_effect, others: vec![("static_friction".into(), mu)] }
    }

    /// The sentence for a person says "lowers" only when the refit did:
    /// an engine smooth-wall run refitted to χ² 62.4 from a base of 54.8
    /// (against the offset's range bound) and must not be told "lowers".
    #[test]
    fn the_summary_says_whether_the_refit_lowered_the_misfit() {
        let effect =
            crate::effects::builtin_effects().into_iter().find(|e| e.name == "wall_friction").unwrap();
        let mut t = CandidateTest {
            effect,
            statistic: -3.05,
            p_value: 2.29e-3,
            p_adjusted: 9.16e-3,
            significant: true,
            estimate: -0.0592,
            predicted_chi2: 45.5,
            distinct_fraction: 0.43,
            evidence: vec![("wall-friction / wall_shear_stress @ 8000.0000".into(), 4.4, 0.5)],
            refit_chi2: Some(62.4),
            refit_value: Some(-0.4352),
            refit_needs_effect: Some(true),
            error: None,
        };
        let s = summary(Some(&t), 54.8, 23, 2.05e-4, 0.05);
        assert!(
            s.contains("leaves χ² at 62.4 (refitted), above the base's 54.8") && !s.contains("lowers"),
            "{s}"
        );
        t.refit_chi2 = Some(30.1);
        let s = summary(Some(&t), 54.8, 23, 2.05e-4, 0.05);
        assert!(s.contains("lowers χ² from 54.8 (23 dof) to 30.1 (refitted)"), "{s}");
        t.refit_chi2 = None;
        let s = summary(Some(&t), 54.8, 23, 2.05e-4, 0.05);
        assert!(s.contains("to about 45.5 (linearised)"), "{s}");
    }

    /// The engine's hidden-JKR runs at `test` fidelity. Round
    /// 1 of the first: the base fit (friction and surface energy) at
    /// χ² = 14.4; the polydispersity refit reached 3.6 with a spread of
    /// 0.0047 ± 0.0085 (the base model at a better point), wall friction
    /// 7.8 at an offset well away from zero, plasticity 13.9. Round 0 of
    /// the second: base 99.4; JKR's refit 14.4 needs its effect, the
    /// bridge's 71.3 at a volume of zero does not and is no better start.
    #[test]
    fn a_refit_with_its_effect_at_zero_is_a_better_start_not_a_confirmation() {
        assert!(!needs_effect(0.0047, 0.0085));
        assert!(needs_effect(0.451, 0.05));
        assert!(needs_effect(-0.12, 0.011), "a negative offset needs its effect too");
        let round1 = [refit(3.6, false, 0.968), refit(7.8, true, 1.0), refit(13.9, true, 0.99)];
        assert_eq!(better_start(14.4, &round1), Some(vec![("static_friction".to_string(), 0.968)]));
        let round0 = [refit(14.4, true, 0.99), refit(71.3, false, 0.97)];
        assert_eq!(better_start(99.4, &round0), None);
        // A dip within the scatter (less than 3.84 below the base) is not a
        // better start; of two, the lower wins.
        assert_eq!(better_start(14.4, &[refit(11.0, false, 0.9)]), None);
        let two = [refit(9.0, false, 0.8), refit(5.0, false, 0.7)];
        assert_eq!(better_start(14.4, &two), Some(vec![("static_friction".to_string(), 0.7)]));
        // A base model without free parameters has no start to move.
        let fixed = [Refit { chi2: 3.6, needs_effect: false, others: Vec::new() }];
        assert_eq!(better_start(14.4, &fixed), None);
    }
}
