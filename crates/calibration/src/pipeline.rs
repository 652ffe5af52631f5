//! The whole calibration: screening, steepest ascent, response surface,
//! solve, verification. Each stage's runs go through the [`Runner`]
//! (cache, parallel jobs, job files), so an interrupted campaign resumes
//! where it stopped and a rerun reads everything from the cache; the report
//! holds no timing and no cache statistics, so it is the same, bitwise,
//! however the runs were obtained.

use std::collections::BTreeMap;

use scenarios::{CollapseConfig, Fidelity, SoilModel};
use serde::{Deserialize, Serialize};

use crate::ascent::{path_values, selected_indices};
use crate::ascent::{run_ascent, AscentReport};
use crate::config::{CalibrationConfig, FactorSpec};
use crate::error::CalibError;
use crate::jump::{probe_jump, JumpReport};
use crate::record::{model_at, run_spec, settings_of, RunRecord};
use crate::run_spec::Scenario;
use crate::runner::Runner;
use crate::screening::{measured, run_screening, ScreeningReport};
use crate::surface::{run_surface, SurfaceReport};

/// The verification at the optimum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VerificationReport {
    /// The runs (one per seed).
    pub runs: Vec<RunRecord>,
    /// Mean simulated angle (degrees; standing runs count 90).
    pub mean_deg: f64,
    /// Sample standard deviation over seeds (degrees; NaN for one seed).
    pub std_dev_deg: f64,
    /// How many stood.
    pub standing: usize,
    /// |mean − target| / target (%).
    pub deviation_from_target_percent: f64,
    /// mean − the surface's prediction (degrees; the nearest run's angle when the
    /// surface does not reach the target).
    pub deviation_from_prediction_deg: f64,
}

/// The calibrated result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Optimum {
    /// Every varied parameter's calibrated value, by factor name (SI).
    pub settings: BTreeMap<String, f64>,
    /// The surface's predicted angle there (the run's simulated angle when
    /// `from_run`).
    pub predicted_deg: f64,
    /// No setting of the surface reaches the target: this is the design run
    /// nearest it.
    #[serde(default)]
    pub from_run: bool,
    /// The full calibrated model (what `verify-furrow --params` reads).
    pub model: SoilModel,
}

/// The whole report (`report.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// The config used.
    pub config: CalibrationConfig,
    /// Fidelity preset.
    pub fidelity: String,
    /// The scenario (and its config) of the design runs (screening, ascent,
    /// surface), and of the verification unless `verification_scenario`
    /// says otherwise.
    pub scenario: Scenario,
    /// The verification's scenario where it differs from `scenario`
    /// ([`calibrate_verified_on`]); the presets verify on the design runs'
    /// own scenario, and then it is absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub verification_scenario: Option<Scenario>,
    /// Stage 1.
    pub screening: ScreeningReport,
    /// Stage 2.
    pub ascent: AscentReport,
    /// Factors held fixed from stage 3 on: at their screening centres, the
    /// shear modulus at its low level (the cheapest; it was not significant).
    pub fixed: Vec<(FactorSpec, f64)>,
    /// Stage 2b: the path's jump from heaps to standing blocks over the
    /// target, probed with replicate seeds (absent when the path shows none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jump: Option<JumpReport>,
    /// Stages 3-4.
    pub surface: SurfaceReport,
    /// The optimum.
    pub optimum: Optimum,
    /// Stage 5.
    pub verification: VerificationReport,
    /// What a person must know about the result, plainly (empty when the
    /// verification confirms the optimum).
    pub findings: Vec<String>,
}

/// The plain-language verdict on a finished campaign.
fn findings(
    cfg: &CalibrationConfig,
    runs: &[&RunRecord],
    optimum: &Optimum,
    v: &VerificationReport,
) -> Vec<String> {
    let mut out = Vec::new();
    let t = cfg.target_angle_deg;
    // Confirmed: the mean within two standard deviations of the target (at
    // least 5 % of it), and the runs reproducible, their scatter within 5 %
    // of the target. A tolerance that grows with the scatter would
    // otherwise confirm any optimum whose runs scatter widely enough.
    let tolerance = (2.0 * v.std_dev_deg).max(0.05 * t);
    let within = (v.mean_deg - t).abs() <= tolerance;
    let reproducible = v.std_dev_deg <= 0.05 * t;
    if !within {
        let claim = if optimum.from_run {
            format!(
                "no setting of the response surface reaches {t}° and the design run nearest it gave {:.2}°",
                optimum.predicted_deg
            )
        } else {
            format!("the surface predicts {:.2}° at the optimum", optimum.predicted_deg)
        };
        out.push(format!(
            "NOT CONFIRMED: {claim}, but the verification runs give {:.2}° ± {:.2}° ({:.1} % from the {t}° target); \
             the optimum does not reproduce the measurement.",
            v.mean_deg, v.std_dev_deg, v.deviation_from_target_percent
        ));
    }
    let confirmed = within && reproducible;
    let measured: Vec<f64> =
        runs.iter().filter(|r| !r.stands && r.angle_deg.is_finite()).map(|r| r.angle_deg).collect();
    let standing = runs.iter().filter(|r| r.stands).count();
    if let Some(top) = measured.iter().copied().reduce(f64::max) {
        if top < t && standing > 0 {
            out.push(format!(
                "No run of the campaign formed a heap steeper than {top:.1}° ({} heaps, {standing} standing blocks): \
                 with this contact model the collapse jumps from a heap of at most about {top:.0}° to a block that \
                 stands, and the {t}° target lies in that jump. A smooth surface fitted across it can pass through \
                 {t}°, the simulations do not. The paper's own EDEM runs show the same jump (`cargo xtask \
                 paper-check`: none of its 47 simulated angles lies between 30.16° and 87.09°). The model lacks an \
                 effect that makes steep cohesive heaps (`cargo xtask diagnose` tests candidates), or the fidelity \
                 cannot resolve them (docs/explanations/collapse-fidelity.md).",
                measured.len()
            ));
        }
    }
    if !reproducible {
        let tol = cfg.jump.within_deg;
        let hits = v.runs.iter().filter(|r| !r.stands && (r.angle_deg - t).abs() <= tol).count();
        let (lo, hi) = crate::jump::wilson(hits, v.runs.len());
        let text = format!(
            "{}verification runs scatter by {:.2}° (standard deviation over {} seeds), more than 5 % of the \
             {t}° target: {hits} of {} runs land within ±{tol}° of {t}° (95 % interval {lo:.2}-{hi:.2}), so a \
             single simulated test does not reproduce the measurement{}. More seeds or a higher fidelity narrow \
             the scatter.",
            if within { "NOT CONFIRMED: the " } else { "The " },
            v.std_dev_deg,
            v.runs.len(),
            v.runs.len(),
            if within {
                format!(", although their mean {:.2}° lies within two of their standard deviations of it", v.mean_deg)
            } else {
                String::new()
            }
        );
        // The verdict comes first; otherwise after what the campaign shows.
        if within {
            out.insert(0, text);
        } else {
            out.push(text);
        }
    }
    if confirmed && out.is_empty() {
        return out;
    }
    if v.standing > 0 {
        out.push(format!("{} of {} verification runs stood.", v.standing, v.runs.len()));
    }
    out
}

/// Name of a fidelity preset.
pub fn fidelity_name(f: Fidelity) -> String {
    format!("{f:?}").to_lowercase()
}

/// Runs the calibration on the lateral-wall collapse at a fidelity preset,
/// design runs and verification on the same set-up (at `quick` the 50 mm
/// slice that agrees with `paper`: `docs/explanations/collapse-fidelity.md`).
pub fn calibrate(cfg: &CalibrationConfig, fidelity: Fidelity, runner: &Runner) -> Result<Report, CalibError> {
    let scenario = Scenario::Collapse(CollapseConfig::preset(fidelity));
    calibrate_verified_on(cfg, scenario.clone(), scenario, &fidelity_name(fidelity), runner)
}

/// Runs the calibration on any scenario that measures `angle_of_repose`
/// and `stands`.
pub fn calibrate_with(
    cfg: &CalibrationConfig,
    scenario: Scenario,
    fid: &str,
    runner: &Runner,
) -> Result<Report, CalibError> {
    calibrate_verified_on(cfg, scenario.clone(), scenario, fid, runner)
}

/// [`calibrate_with`] whose verification runs on its own scenario.
pub fn calibrate_verified_on(
    cfg: &CalibrationConfig,
    scenario: Scenario,
    verify_on: Scenario,
    fid: &str,
    runner: &Runner,
) -> Result<Report, CalibError> {
    cfg.validate("config")?;
    let (scenario, verify_on) = (read_by(scenario, cfg), read_by(verify_on, cfg));
    let fid = fid.to_string();
    let screening = run_screening(cfg, &scenario, &fid, runner)?;
    let ascent = run_ascent(cfg, &screening, &scenario, &fid, runner)?;
    let region = &screening.rounds.last().expect("a round").factors;
    // Unselected factors stay at their screening centres, except the shear
    // modulus: the time step scales as 1/√G, so an insignificant modulus is
    // held at its low level, the cheapest to simulate.
    let fixed: Vec<(FactorSpec, f64)> = region
        .iter()
        .filter(|f| !f.is_dummy() && !screening.selected.contains(&f.name))
        .map(|f| (f.clone(), f.held_value()))
        .collect();
    let surface = run_surface(cfg, &ascent.surface_factors, &fixed, &scenario, &fid, runner)?;
    let best = surface.solutions.first().ok_or_else(|| CalibError::Stuck("no optimum".into()))?;
    let mut model = cfg.base_model.clone();
    for (f, v) in &fixed {
        f.parameter.apply(&mut model, *v);
    }
    let mut settings: BTreeMap<String, f64> = fixed.iter().map(|(f, v)| (f.name.clone(), *v)).collect();
    for f in &surface.factors {
        let v = best.settings[&f.name];
        f.parameter.apply(&mut model, v);
        settings.insert(f.name.clone(), v);
    }
    let mut optimum = Optimum { settings, predicted_deg: best.predicted_deg, from_run: best.from_run, model };
    let mut coded = best.coded.clone();
    // A quadratic surface fitted across a jump is never the optimum: the
    // optimum is the probed point of the path that hits the target most
    // often, or, when none does, the steepest reproducible heap next to
    // the jump (what the model can reach).
    let jump = probe_jump(cfg, &screening, &ascent, &scenario, &fid, runner)?;
    if let Some(j) = &jump {
        let (t, predicted) = j.optimum_point();
        let region = &screening.rounds.last().expect("a screening round").factors;
        let values = path_values(region, &selected_indices(&screening), &ascent.direction, t);
        optimum = Optimum {
            settings: settings_of(region, &values),
            predicted_deg: predicted,
            from_run: true,
            model: model_at(&cfg.base_model, region, &values),
        };
        coded = vec![t];
    }
    let specs: Vec<_> = (0..cfg.verify.seeds)
        .map(|s| {
            run_spec(
                format!("verification seed {}", cfg.seed + 1000 + s as u64),
                &verify_on,
                &fid,
                optimum.model.clone(),
                cfg.seed + 1000 + s as u64,
            )
        })
        .collect();
    let obs = runner.run("verification", &specs)?;
    let runs: Vec<RunRecord> = specs
        .iter()
        .zip(&obs)
        .map(|(sp, o)| RunRecord::new(sp, coded.clone(), optimum.settings.clone(), o))
        .collect();
    let mut unmeasured = Vec::new();
    let ok = measured(&runs, &mut unmeasured);
    if ok.is_empty() {
        return Err(CalibError::Stuck("no verification run gave a measurable angle".into()));
    }
    let a: Vec<f64> = ok.iter().map(|&i| runs[i].angle_deg).collect();
    let n = a.len() as f64;
    let mean = a.iter().sum::<f64>() / n;
    let sd = if a.len() > 1 {
        (a.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
    } else {
        f64::NAN
    };
    let verification = VerificationReport {
        standing: runs.iter().filter(|r| r.stands).count(),
        runs,
        mean_deg: mean,
        std_dev_deg: sd,
        deviation_from_target_percent: 100.0 * (mean - cfg.target_angle_deg).abs() / cfg.target_angle_deg,
        deviation_from_prediction_deg: mean - optimum.predicted_deg,
    };
    let mut all: Vec<&RunRecord> = screening.rounds.iter().flat_map(|r| r.runs.iter()).collect();
    all.extend(ascent.points.iter().map(|p| &p.run));
    all.extend(jump.iter().flat_map(|j| j.points.iter().flat_map(|p| p.runs.iter())));
    all.extend(surface.runs.iter());
    all.extend(surface.abandoned_runs.iter());
    all.extend(verification.runs.iter());
    let mut findings = findings(cfg, &all, &optimum, &verification);
    if let Some(j) = &jump {
        findings.insert(findings.len().min(1), j.finding());
    }
    Ok(Report {
        findings,
        config: cfg.clone(),
        fidelity: fid,
        verification_scenario: (verify_on != scenario).then_some(verify_on),
        scenario,
        screening,
        ascent,
        fixed,
        jump,
        surface,
        optimum,
        verification,
    })
}

/// The scenario with its angle read by the calibration's definition (a
/// collapse; other scenarios as they are).
fn read_by(scenario: Scenario, cfg: &CalibrationConfig) -> Scenario {
    match scenario {
        Scenario::Collapse(c) => {
            Scenario::Collapse(CollapseConfig { angle_definition: cfg.angle_definition, ..c })
        }
        s => s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(angle: f64, stands: bool) -> RunRecord {
        RunRecord::of_angle(angle, stands)
    }

    #[test]
    fn a_target_inside_the_jump_from_heap_to_block_is_said_plainly() {
        let cfg = CalibrationConfig::default();
        let runs = [run(24.0, false), run(33.5, false), run(0.0, true), run(0.0, true)];
        let refs: Vec<&RunRecord> = runs.iter().collect();
        let opt = Optimum {
            settings: BTreeMap::new(),
            predicted_deg: 53.0,
            from_run: false,
            model: SoilModel::default(),
        };
        let v = VerificationReport {
            runs: vec![run(24.3, false), run(20.0, false), run(28.0, false)],
            mean_deg: 24.1,
            std_dev_deg: 4.0,
            standing: 0,
            deviation_from_target_percent: 54.5,
            deviation_from_prediction_deg: -28.9,
        };
        let f = findings(&cfg, &refs, &opt, &v);
        assert!(f[0].starts_with("NOT CONFIRMED"), "{f:?}");
        assert!(f[1].contains("steeper than 33.5°") && f[1].contains("jump"), "{f:?}");
        // A confirmed optimum with steep heaps in the campaign says nothing.
        let runs = [run(24.0, false), run(58.0, false), run(0.0, true)];
        let refs: Vec<&RunRecord> = runs.iter().collect();
        let v = VerificationReport { mean_deg: 52.0, std_dev_deg: 2.0, ..v };
        assert!(findings(&cfg, &refs, &opt, &v).is_empty());
        // Within two standard deviations only through a wide scatter: not
        // confirmed, with the hits.
        let v = VerificationReport {
            runs: vec![run(40.0, false), run(52.0, false), run(66.0, false)],
            mean_deg: 52.67,
            std_dev_deg: 13.0,
            ..v
        };
        let f = findings(&cfg, &refs, &opt, &v);
        assert_eq!(f.len(), 1, "{f:?}");
        assert!(f[0].starts_with("NOT CONFIRMED: the verification runs scatter by 13.00°"), "{f:?}");
        assert!(f[0].contains("1 of 3 runs land within ±2°"), "{f:?}");
    }
}
