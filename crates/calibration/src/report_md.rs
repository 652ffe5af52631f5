//! Writes a report to a directory: `report.json` (everything), `report.md`
//! (for a person) and the SVG plots.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::error::CalibError;
use crate::pipeline::Report;
use crate::plots;
use crate::run_spec::Scenario;

/// The files written.
#[derive(Debug, Clone)]
pub struct ReportFiles {
    /// `report.json`.
    pub json: PathBuf,
    /// `report.md`.
    pub markdown: PathBuf,
    /// The plots.
    pub plots: Vec<PathBuf>,
}

/// Writes `text` to `path` atomically (a temporary file, then a rename), so
/// an interrupted write never leaves half a report.
pub fn write_atomic(path: &Path, text: &str) -> Result<(), CalibError> {
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, text)
        .and_then(|_| std::fs::rename(&tmp, path))
        .map_err(|e| CalibError::Io { path: path.display().to_string(), reason: e.to_string() })
}

/// Writes `report.json`, `report.md` and the plots into `dir`.
pub fn write_report(report: &Report, dir: &Path) -> Result<ReportFiles, CalibError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| CalibError::Io { path: dir.display().to_string(), reason: e.to_string() })?;
    let json = dir.join("report.json");
    write_atomic(&json, &serde_json::to_string_pretty(report).expect("report serializes"))?;
    let mut files = vec![dir.join("pareto.svg"), dir.join("ascent.svg")];
    plots::pareto(report, &files[0])?;
    plots::ascent(report, &files[1])?;
    let (p, r) = (dir.join("predicted_vs_simulated.svg"), dir.join("residuals.svg"));
    plots::fit_quality(report, &p, &r)?;
    files.push(p);
    files.push(r);
    files.extend(plots::contours(report, dir)?);
    let markdown = dir.join("report.md");
    write_atomic(&markdown, &markdown_text(report))?;
    Ok(ReportFiles { json, markdown, plots: files })
}

fn fmt(v: f64) -> String {
    if v == 0.0 || (1e-3..1e4).contains(&v.abs()) {
        format!("{v:.4}")
    } else {
        format!("{v:.4e}")
    }
}

/// The human-readable report.
pub fn markdown_text(r: &Report) -> String {
    let mut s = String::new();
    let t = r.config.target_angle_deg;
    let v = &r.verification;
    let _ = writeln!(s, "# Calibration report\n");
    let _ = writeln!(
        s,
        "Target angle of repose {t}°, every heap read by the {} (`angle_definition`: `{}`), collapse at `{}` \
         fidelity. **Result:** verification angle {:.2}° ± {:.2}° over {} seeds ({} standing), {:.2} % from the \
         target; {} {:.2}°.\n",
        r.config.angle_definition.describe(),
        r.config.angle_definition.name(),
        r.fidelity,
        v.mean_deg,
        v.std_dev_deg,
        v.runs.len(),
        v.standing,
        v.deviation_from_target_percent,
        if r.optimum.from_run {
            "no setting of the surface reaches the target, and the design run nearest it gave"
        } else {
            "the surface predicted"
        },
        r.optimum.predicted_deg
    );
    for f in &r.findings {
        let _ = writeln!(s, "> **{f}**\n");
    }
    if let (Some(Scenario::Collapse(run)), Scenario::Collapse(d)) = (&r.verification_scenario, &r.scenario) {
        if (run.box_width, run.particles, run.flow_time) != (d.box_width, d.particles, d.flow_time) {
            let _ = writeln!(
                s,
                "The verification ran the collapse {:.0} mm wide with {} particles and a flow of up to {:.1} s \
                 (the design runs: {:.0} mm, {}, {:.1} s).\n",
                run.box_width * 1e3,
                run.particles,
                run.flow_time.1,
                d.box_width * 1e3,
                d.particles,
                d.flow_time.1,
            );
        }
    }
    let _ = writeln!(s, "## Calibrated parameters\n\n| parameter | value |\n|---|---|");
    for (k, val) in &r.optimum.settings {
        let _ = writeln!(s, "| {k} | {} |", fmt(*val));
    }
    let _ = writeln!(s, "\n## 1. Plackett-Burman screening\n");
    for (i, round) in r.screening.rounds.iter().enumerate() {
        let _ = writeln!(s, "Round {}: {}\n", i + 1, round.action);
        let _ = writeln!(
            s,
            "| run | {} | angle (°) |",
            round
                .factors
                .iter()
                .filter(|f| !f.is_dummy())
                .map(|f| f.name.as_str())
                .collect::<Vec<_>>()
                .join(" | ")
        );
        let _ =
            writeln!(s, "|---|{}---|", "---|".repeat(round.factors.iter().filter(|f| !f.is_dummy()).count()));
        for run in &round.runs {
            let vals: Vec<String> =
                round.factors.iter().filter(|f| !f.is_dummy()).map(|f| fmt(run.settings[&f.name])).collect();
            let a = if run.stands { "90 (stands)".to_string() } else { format!("{:.2}", run.angle_deg) };
            let _ = writeln!(s, "| {} | {} | {a} |", run.label, vals.join(" | "));
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s, "Analysis: {}.\n\n| factor | coded slope (°) | SE | p | contribution (raw, %) |\n|---|---|---|---|---|", r.screening.method);
    for f in &r.screening.slopes {
        let _ = writeln!(
            s,
            "| {} | {:.3} | {:.3} | {:.4} | {:.2} |",
            f.name, f.slope, f.std_error, f.p_value, f.contribution_percent
        );
    }
    let _ = writeln!(s, "\nSelected: {}.", r.screening.selected.join(", "));
    for n in &r.screening.notes {
        let _ = writeln!(s, "\n- {n}");
    }
    let _ = writeln!(s, "\n![Pareto](pareto.svg)\n\n## 2. Steepest ascent\n");
    let _ = writeln!(
        s,
        "| t | {} | angle (°) | relative error (%) |\n|---|{}---|---|",
        r.ascent.surface_factors.iter().map(|f| f.name.as_str()).collect::<Vec<_>>().join(" | "),
        "---|".repeat(r.ascent.surface_factors.len())
    );
    for (i, p) in r.ascent.points.iter().enumerate() {
        let vals: Vec<String> =
            r.ascent.surface_factors.iter().map(|f| fmt(p.run.settings[&f.name])).collect();
        let mark = if i == r.ascent.best { " **best**" } else { "" };
        let a = if p.run.stands { "90 (stands)".to_string() } else { format!("{:.2}", p.run.angle_deg) };
        let _ = writeln!(
            s,
            "| {:+.3}{mark} | {} | {a} | {:.2} |",
            p.t,
            vals.join(" | "),
            p.relative_error_percent
        );
    }
    for n in &r.ascent.notes {
        let _ = writeln!(s, "\n- {n}");
    }
    let _ = writeln!(s, "\n![Ascent](ascent.svg)\n");
    if let Some(j) = &r.jump {
        let _ = writeln!(
            s,
            "## 2b. The jump from heaps to standing blocks\n\n{}\n\n| t | runs | stand | steepest heap (°) | within ±{}° | 95 % interval |\n|---|---|---|---|---|---|",
            j.finding(),
            j.within_deg
        );
        for p in &j.points {
            let _ = writeln!(
                s,
                "| {:+.3} | {} | {:.2} | {} | {:.2} | {:.2}-{:.2} |",
                p.t,
                p.runs.len(),
                p.stand_fraction,
                if p.steepest_heap_deg.is_finite() {
                    format!("{:.2}", p.steepest_heap_deg)
                } else {
                    "—".into()
                },
                p.hit_fraction,
                p.hit_interval.0,
                p.hit_interval.1
            );
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s, "## 3. Response surface ({})\n", r.surface.design);
    let _ = writeln!(s, "| factor | coded −1 | coded +1 |\n|---|---|---|");
    for (i, f) in r.surface.factors.iter().enumerate() {
        let _ = writeln!(s, "| {} = {} | {} | {} |", rsm::factor_letter(i), f.name, fmt(f.low), fmt(f.high));
    }
    for (f, val) in &r.fixed {
        let _ = writeln!(s, "\nHeld (not selected): {} = {}.", f.name, fmt(*val));
    }
    let _ = writeln!(
        s,
        "\n{} of {} runs stood. Fit: {}; model `{}`; removed: {}.\n",
        r.surface.censored,
        r.surface.runs.len(),
        r.surface.fit.method,
        r.surface.fit.formula,
        if r.surface.fit.removed.is_empty() {
            "none".to_string()
        } else {
            r.surface
                .fit
                .removed
                .iter()
                .map(|(n, p)| format!("{n} (p {p:.3})"))
                .collect::<Vec<_>>()
                .join(", ")
        }
    );
    let _ = writeln!(s, "| term | coded coefficient | SE | p |\n|---|---|---|---|");
    for e in &r.surface.fit.terms {
        let _ = writeln!(s, "| {} | {:.4} | {:.4} | {:.4} |", e.term, e.coefficient, e.std_error, e.p_value);
    }
    if let Some(a) = &r.surface.fit.anova {
        let _ = writeln!(s, "\nANOVA:\n\n| source | SS | df | MS | F | p |\n|---|---|---|---|---|---|");
        for row in &a.rows {
            let _ = writeln!(
                s,
                "| {} | {:.3} | {} | {:.3} | {:.3} | {:.4} |",
                row.source, row.sum_of_squares, row.df, row.mean_square, row.f_value, row.p_value
            );
        }
    }
    if let Some(st) = &r.surface.fit.statistics {
        let _ = writeln!(
            s,
            "\nR² {:.4}, adjusted {:.4}, predicted {:.4}, CV {:.2} %, Adeq Precision {:.2}.",
            st.r_squared, st.adj_r_squared, st.pred_r_squared, st.cv_percent, st.adeq_precision
        );
    }
    if let Some(tests) = &r.surface.fit.lr_tests {
        let _ = writeln!(
            s,
            "\nLikelihood-ratio tests (censored fit, σ = {:.3}°):\n\n| term | χ² | p |\n|---|---|---|",
            r.surface.fit.sigma.unwrap_or(f64::NAN)
        );
        for t in tests {
            let _ = writeln!(s, "| {} | {:.3} | {:.4} |", t.term, t.statistic, t.p_value);
        }
        let _ = writeln!(s, "\nA least-squares fit through the 90° values would be biased towards 90°; its ANOVA is in `report.json` (`biased_least_squares_anova`) for comparison only.");
    }
    for n in &r.surface.notes {
        let _ = writeln!(s, "\n- {n}");
    }
    let _ = writeln!(s, "\n![Predicted vs simulated](predicted_vs_simulated.svg)\n![Residuals](residuals.svg)\n\n## 4. Solve for {t}°\n");
    let from_run = r.surface.solutions.first().is_some_and(|c| c.from_run);
    let column = if from_run { "simulated (°), a design run" } else { "predicted (°)" };
    let _ = writeln!(s, "| # | coded | {column} | distance from centre |\n|---|---|---|---|");
    for (i, c) in r.surface.solutions.iter().enumerate() {
        let coded: Vec<String> = c.coded.iter().map(|v| format!("{v:+.3}")).collect();
        let _ = writeln!(
            s,
            "| {} | {} | {:.3} | {:.3} |",
            i + 1,
            coded.join(", "),
            c.predicted_deg,
            c.distance_from_center
        );
    }
    let chosen = if from_run {
        format!("No setting of the surface reaches {t}°: the design run nearest it is the optimum.")
    } else {
        "The first (nearest the centre) is the optimum.".to_string()
    };
    let _ = writeln!(s, "\n{chosen}\n\n## 5. Verification\n\n| seed | angle (°) |\n|---|---|");
    for run in &v.runs {
        let _ = writeln!(
            s,
            "| {} | {} |",
            run.seed,
            if run.stands { "90 (stands)".into() } else { format!("{:.2}", run.angle_deg) }
        );
    }
    let _ = writeln!(
        s,
        "\nMean {:.2}° ± {:.2}°; {:.2} % from {t}°; {:+.2}° from the surface's prediction.",
        v.mean_deg, v.std_dev_deg, v.deviation_from_target_percent, v.deviation_from_prediction_deg
    );
    s
}

/// Writes `furrow_report.json`, `furrow_report.md` and a cross-section plot
/// per station into `dir`.
pub fn write_furrow_report(
    report: &crate::verify_furrow::FurrowReport,
    dir: &Path,
) -> Result<ReportFiles, CalibError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| CalibError::Io { path: dir.display().to_string(), reason: e.to_string() })?;
    let json = dir.join("furrow_report.json");
    write_atomic(&json, &serde_json::to_string_pretty(report).expect("report serializes"))?;
    let plots = plots::furrow_sections(report, dir)?;
    let mut s = String::new();
    let _ = writeln!(s, "# Furrow verification\n");
    if report.measurement.example {
        let _ = writeln!(
            s,
            "**The measurement file is an EXAMPLE, not a measurement** ({}). Replace it with your own.\n",
            report.measurement.description
        );
    } else {
        let _ = writeln!(s, "Measurement: {}.\n", report.measurement.description);
    }
    let _ = writeln!(
        s,
        "Fidelity `{}`, {} seed(s), coarse graining s = {}. Comprehensive error (Eq. 8) {:.2} %: width {:.2} %, depth {:.2} %. \
         Steady draught force {:.2} N, vertical force {:.2} N{}.\n",
        report.fidelity,
        report.seeds.len(),
        report.config.coarse_graining,
        report.comprehensive_error_percent,
        report.width_error_percent,
        report.depth_error_percent,
        report.draught_force_n,
        report.vertical_force_n,
        report.draught_force_error_percent.map_or(String::new(), |e| format!(" ({e:.2} % from the measured)"))
    );
    let _ = writeln!(
        s,
        "| station | measured x (m) | simulated x (m) | W_P (mm) | W_S (mm) | width error (%) | V_P (mm) | V_S (mm) | depth error (%) | Eq. 8 (%) |\n|---|---|---|---|---|---|---|---|---|---|"
    );
    for (i, st) in report.stations.iter().enumerate() {
        let _ = writeln!(
            s,
            "| {} | {:.3} | {:.3} | {:.1} | {:.1} | {:.2} | {:.1} | {:.1} | {:.2} | {:.2} |",
            i + 1,
            st.measured.x_m,
            st.simulated_x_m,
            st.measured.width_mm,
            st.simulated_width_mm,
            st.width_error_percent,
            st.measured.depth_mm,
            st.simulated_depth_mm,
            st.depth_error_percent,
            st.comprehensive_error_percent
        );
    }
    let _ = writeln!(
        s,
        "\nThe paper reports 14.02 % (width), 9.18 % (depth), 11.60 % (Eq. 8) for its own measurements.\n"
    );
    for p in &plots {
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        let _ = writeln!(s, "![{name}]({name})");
    }
    let markdown = dir.join("furrow_report.md");
    write_atomic(&markdown, &s)?;
    Ok(ReportFiles { json, markdown, plots })
}
