//! The pipeline on a closed-form angle with a known truth: saturation is
//! handled, the optimum hits the target in truth, and an interrupted,
//! corrupted or batch-run campaign gives the same report, bitwise.

use std::path::Path;

use calibration::{
    calibrate_with, run_job, Cache, CalibError, CalibrationConfig, Parameter, Report, Runner, Scenario,
    Silent, SyntheticAngle,
};
use scenarios::SoilModel;

/// Saturates badly at the paper's levels (surface energy 0.5-4 J/m²).
fn truth() -> SyntheticAngle {
    SyntheticAngle {
        intercept: 8.0,
        slopes: vec![
            (Parameter::SurfaceEnergy, 70.0),
            (Parameter::RollingFriction, 30.0),
            (Parameter::StaticFriction, 20.0),
        ],
        curvature: -6.0,
        noise_sd: 1.0,
        stands_above_deg: 90.0,
    }
}

fn latent(m: &SoilModel) -> f64 {
    let t = truth();
    let g = m.soil_soil.surface_energy;
    t.intercept + t.slopes.iter().map(|(p, s)| s * p.get(m)).sum::<f64>() + t.curvature * g * g
}

fn campaign(cache: &Path, emit: Option<&Path>) -> Result<(Report, calibration::RunStats), CalibError> {
    let runner = Runner::new(Cache::open(cache)?, 2, &Silent, emit.map(Path::to_path_buf))?;
    let r =
        calibrate_with(&CalibrationConfig::default(), Scenario::Synthetic(truth()), "synthetic", &runner)?;
    Ok((r, runner.stats()))
}

#[test]
fn saturated_paper_levels_are_moved_and_the_optimum_hits_the_target_in_truth() {
    let dir = tempfile::tempdir().unwrap();
    let (r, _) = campaign(dir.path(), None).unwrap();
    let first = &r.screening.rounds[0];
    let sc = &r.config.screening;
    let limit = sc.max_censored_fraction;
    assert!(first.censored as f64 > limit * first.runs.len() as f64, "the paper's levels saturate");
    assert!(r.screening.rounds.len() >= 2, "the region was moved");
    let last = r.screening.rounds.last().unwrap();
    // The rule: moved until no longer saturated, or the moves ran out.
    assert!(
        last.censored as f64 <= limit * last.runs.len() as f64
            || r.screening.rounds.len() == sc.max_contractions + 1
    );
    assert!(r.screening.selected.iter().any(|n| n.starts_with("D ")), "surface energy selected");
    assert!(r.screening.selected.iter().all(|n| !n.contains("dummy")));
    // The surface hits 53° at the optimum, and so does the truth there.
    assert!((r.optimum.predicted_deg - 53.0).abs() < 1e-6);
    let t = latent(&r.optimum.model);
    assert!((t - 53.0).abs() < 2.5, "truth at the optimum {t}");
    assert_eq!(r.verification.runs.len(), 3);
    assert!(r.verification.std_dev_deg.is_finite() && r.verification.std_dev_deg > 0.0);
    assert!((r.verification.mean_deg - 53.0).abs() < 4.0);
    // The report files: JSON that reads back equal, markdown, plots.
    let out = tempfile::tempdir().unwrap();
    let out =
        std::env::var("SYNTH_REPORT_DIR").map(std::path::PathBuf::from).unwrap_or(out.path().to_path_buf());
    let files = calibration::write_report(&r, &out).unwrap();
    let back: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&files.json).unwrap()).unwrap();
    assert_eq!(back, serde_json::to_value(&r).unwrap());
    let md = std::fs::read_to_string(&files.markdown).unwrap();
    assert!(md.contains("## 1. Plackett-Burman screening") && md.contains("## 5. Verification"));
    assert!(files.plots.len() >= 5);
    for p in &files.plots {
        assert!(std::fs::read_to_string(p).unwrap().starts_with("<svg"), "{}", p.display());
    }
    // Every ascent point carries its relative error to the target.
    for p in &r.ascent.points {
        let e = 100.0 * (p.run.angle_deg - 53.0).abs() / 53.0;
        assert!((p.relative_error_percent - e).abs() < 1e-12);
    }
}

#[test]
fn interrupted_corrupted_and_cached_campaigns_give_the_same_report_bitwise() {
    let dir = tempfile::tempdir().unwrap();
    let (full, s0) = campaign(dir.path(), None).unwrap();
    // Identical runs within a campaign (clamped settings, same seed) are
    // simulated once.
    assert!(s0.computed > 0);
    let reference = serde_json::to_string(&full).unwrap();
    // A rerun reads everything from the cache.
    let (again, s1) = campaign(dir.path(), None).unwrap();
    assert_eq!(s1.computed, 0, "{s1:?}");
    assert_eq!(serde_json::to_string(&again).unwrap(), reference);
    // "Kill" the campaign midway: only some runs finished (every other entry
    // gone), a torn temporary file is left behind, one entry is corrupted.
    let mut entries: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    entries.sort();
    let total = entries.len();
    for p in entries.iter().step_by(2) {
        std::fs::remove_file(p).unwrap();
    }
    std::fs::write(dir.path().join(".deadbeef.1.0.tmp"), "{\"key\": \"dead").unwrap();
    let victim = &entries[1];
    let text = std::fs::read_to_string(victim).unwrap();
    let i = text.find("\"value\": ").unwrap() + 9;
    let mut bytes = text.into_bytes();
    bytes[i] = if bytes[i] == b'1' { b'2' } else { b'1' };
    std::fs::write(victim, bytes).unwrap();
    let (resumed, s2) = campaign(dir.path(), None).unwrap();
    assert_eq!(s2.corrupt, 1, "the edited entry fails its checksum");
    assert_eq!(s2.computed, total.div_ceil(2) + 1);
    assert_eq!(serde_json::to_string(&resumed).unwrap(), reference);
    assert!(victim.with_extension("json.corrupt").exists());
}

#[test]
fn job_files_run_by_a_scheduler_fill_the_same_cache() {
    let direct = tempfile::tempdir().unwrap();
    let (reference, _) = campaign(direct.path(), None).unwrap();
    let cache = tempfile::tempdir().unwrap();
    let jobs = tempfile::tempdir().unwrap();
    let mut stages = 0;
    let report = loop {
        match campaign(cache.path(), Some(jobs.path())) {
            Ok((r, _)) => break r,
            Err(CalibError::JobsEmitted { count, .. }) => {
                stages += 1;
                let files: Vec<_> =
                    std::fs::read_dir(jobs.path()).unwrap().map(|e| e.unwrap().path()).collect();
                assert!(files.len() >= count);
                for f in files {
                    run_job(&f).unwrap();
                    std::fs::remove_file(f).unwrap();
                }
            }
            Err(e) => panic!("{e}"),
        }
        assert!(stages < 40);
    };
    assert!(stages >= 4, "screening, ascent, surface and verification each emitted jobs");
    assert_eq!(serde_json::to_string(&report).unwrap(), serde_json::to_string(&reference).unwrap());
}

/// The "not confirmed" finding follows the verification, whatever the
/// surface predicted.
#[test]
fn an_unconfirmed_optimum_is_flagged() {
    let steep = SyntheticAngle {
        intercept: 5.0,
        slopes: vec![(Parameter::SurfaceEnergy, 10.0)],
        curvature: 120.0,
        noise_sd: 4.0,
        stands_above_deg: 90.0,
    };
    let dir = tempfile::tempdir().unwrap();
    let runner = Runner::new(Cache::open(dir.path()).unwrap(), 2, &Silent, None).unwrap();
    let r = calibrate_with(&CalibrationConfig::default(), Scenario::Synthetic(steep), "synthetic", &runner)
        .unwrap();
    let v = &r.verification;
    let tol = (2.0 * v.std_dev_deg).max(0.05 * 53.0);
    let flagged = r.findings.iter().any(|f| f.starts_with("NOT CONFIRMED"));
    let reproducible = v.std_dev_deg <= 0.05 * 53.0;
    assert_eq!(flagged, (v.mean_deg - 53.0).abs() > tol || !reproducible, "{:?}", r.findings);
}

/// A verification on another scenario runs there, and only there: the
/// design stages are those of the plain campaign, the verification angles
/// the other truth's (here 10° higher everywhere), and the report names it.
#[test]
fn a_verification_on_its_own_scenario_runs_there() {
    let dir = tempfile::tempdir().unwrap();
    let runner = Runner::new(Cache::open(dir.path()).unwrap(), 2, &Silent, None).unwrap();
    let plain =
        calibrate_with(&CalibrationConfig::default(), Scenario::Synthetic(truth()), "synthetic", &runner)
            .unwrap();
    let higher = SyntheticAngle { intercept: truth().intercept + 10.0, ..truth() };
    let r = calibration::calibrate_verified_on(
        &CalibrationConfig::default(),
        Scenario::Synthetic(truth()),
        Scenario::Synthetic(higher.clone()),
        "synthetic",
        &runner,
    )
    .unwrap();
    // As JSON: the ANOVA tables hold NaN, which no value equals.
    let json = |x: &Report| serde_json::to_value((&x.screening, &x.ascent, &x.surface, &x.optimum)).unwrap();
    assert_eq!(json(&r), json(&plain));
    assert_eq!(r.verification_scenario, Some(Scenario::Synthetic(higher)));
    assert_eq!(plain.verification_scenario, None);
    let shift = r.verification.mean_deg - plain.verification.mean_deg;
    assert!((shift - 10.0).abs() < 3.0, "verification shifted by {shift}");
    // Not written when the verification ran the design's scenario.
    assert!(serde_json::to_value(&plain).unwrap().get("verification_scenario").is_none());
    assert!(serde_json::to_value(&r).unwrap().get("verification_scenario").is_some());
}

/// Heaps top out at 35° and blocks stand above, as the paper's EDEM runs
/// and ours do: the path's jump over the 53° target is probed with
/// replicate seeds, the report says the target lies in it, and the optimum
/// is the steepest reproducible heap, not the quadratic surface's solution
/// through the jump.
#[test]
fn a_target_inside_a_jump_is_probed_and_never_taken_from_the_surface() {
    let jumpy = SyntheticAngle { stands_above_deg: 35.0, ..truth() };
    let dir = tempfile::tempdir().unwrap();
    let runner = Runner::new(Cache::open(dir.path()).unwrap(), 2, &Silent, None).unwrap();
    let r = calibrate_with(
        &CalibrationConfig::default(),
        Scenario::Synthetic(jumpy.clone()),
        "synthetic",
        &runner,
    )
    .unwrap();
    let j = r.jump.as_ref().expect("the path shows a jump over the target");
    assert_eq!(j.points.len(), 3);
    assert!(j.points.iter().all(|p| p.runs.len() == 3 && p.t > j.heap.0 && p.t < j.stands_at));
    assert!(j.heap.1 < 35.0 && j.best.is_none(), "{j:?}");
    // Every probed run is a heap below the jump or a standing block.
    for run in j.points.iter().flat_map(|p| &p.runs) {
        assert!(run.stands || run.angle_deg < 35.0, "{run:?}");
    }
    assert!(r.findings[0].starts_with("NOT CONFIRMED"), "{:?}", r.findings);
    assert!(r.findings[1].contains("lies in a jump") && r.findings[1].contains("not a calibrated model"));
    // The optimum is the path's steepest heap: a heap in truth, below the jump.
    assert!(r.optimum.from_run && (r.optimum.predicted_deg - j.heap.1).abs() < 1e-12);
    let t = {
        let m = &r.optimum.model;
        let g = m.soil_soil.surface_energy;
        jumpy.intercept
            + jumpy.slopes.iter().map(|(p, s)| s * p.get(m)).sum::<f64>()
            + jumpy.curvature * g * g
    };
    assert!(t < 35.0 + 3.0, "truth at the optimum {t}");
    let out = tempfile::tempdir().unwrap();
    let md = calibration::write_report(&r, out.path()).unwrap().markdown;
    assert!(std::fs::read_to_string(md).unwrap().contains("## 2b. The jump from heaps to standing blocks"));
    // A smooth response (no jump below 90°) is not probed.
    let plain =
        calibrate_with(&CalibrationConfig::default(), Scenario::Synthetic(truth()), "synthetic", &runner)
            .unwrap();
    assert!(plain.jump.is_none());
}
