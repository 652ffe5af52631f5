//! Reports as files: JSON, markdown tables for people, and SVG plots
//! (profiles measured versus simulated, residuals by observable, the
//! misfit falling over discover's rounds).

use std::path::{Path, PathBuf};

use plotters::prelude::*;
use serde::Serialize;

use crate::compare::Comparison;
use crate::diagnose::Diagnosis;
use crate::discover::{DiscoverReport, DiscoverStep};
use crate::error::DiscoveryError;
use crate::fit::FitReport;
use crate::fit_book::describe;
use crate::measurement::MeasurementSet;
use crate::removal::RemovalTest;
use crate::rivals::Rival;

fn io(p: &Path, e: impl std::fmt::Display) -> DiscoveryError {
    DiscoveryError::Io { path: p.display().to_string(), reason: e.to_string() }
}

/// Writes `value` as pretty JSON, atomically.
pub fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<(), DiscoveryError> {
    let text = serde_json::to_string_pretty(value).map_err(|e| io(path, e))?;
    write_text(path, &(text + "\n"))
}

/// Writes text atomically ([`calibration::write_atomic`]), creating the
/// directory.
fn write_text(path: &Path, text: &str) -> Result<(), DiscoveryError> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
    }
    Ok(calibration::write_atomic(path, text)?)
}

fn num(v: f64) -> String {
    if !v.is_finite() {
        "—".into()
    } else if v == 0.0 || (1e-3..1e5).contains(&v.abs()) {
        format!("{v:.4}")
    } else {
        format!("{v:.4e}")
    }
}

/// The comparison as a markdown table, worst observables first.
pub fn comparison_markdown(c: &Comparison) -> String {
    let mut s = format!(
        "Simulator: {}; seeds {:?}.\n\n**Misfit** χ² = {:.2} over {} observations, {} free parameter(s), χ²/dof = {:.2} \
         (p = {:.3e}).\n\n| observable | unit | measured ± u | simulated ± se (sd) | residual | z | rel. error |\n|---|---|---|---|---|---|---|\n",
        c.simulator, c.seeds, c.chi2, c.n, c.n_free, c.chi2_per_dof, c.p_value
    );
    for &i in &c.worst_first {
        let r = &c.rows[i];
        s += &format!(
            "| {} | {} | {} ± {} | {} ± {} ({}) | {} | {:+.2} | {:+.1} % |\n",
            r.label,
            r.unit,
            num(r.measured),
            num(r.uncertainty),
            num(r.simulated),
            num(r.simulated_se),
            num(r.simulated_sd),
            num(r.residual),
            r.z,
            100.0 * r.relative_error
        );
    }
    if !c.unmeasured.is_empty() {
        s += &format!("\nNot measurable in the simulation (left out): {}.\n", c.unmeasured.join(", "));
    }
    s
}

/// The fit as markdown: parameters with intervals, identifiability.
pub fn fit_markdown(f: &FitReport) -> String {
    let profiled = f.free.iter().any(|p| p.profile_ci95.is_some());
    let mut s = if profiled {
        String::from(
            "| parameter | fitted | se | 95 % interval (linearised) | 95 % profile interval | range |\n\
             |---|---|---|---|---|---|\n",
        )
    } else {
        String::from("| parameter | fitted | se | 95 % interval | range |\n|---|---|---|---|---|\n")
    };
    for p in &f.free {
        let profile = match (profiled, p.profile_ci95) {
            (false, _) => String::new(),
            (true, Some((a, b))) => format!(" [{}, {}] |", num(a), num(b)),
            (true, None) => " — |".into(),
        };
        s += &format!(
            "| {} | {} | {} | [{}, {}] |{} [{}, {}]{} |\n",
            p.parameter,
            num(p.value),
            num(p.se),
            num(p.ci95.0),
            num(p.ci95.1),
            profile,
            num(p.range.0),
            num(p.range.1),
            if p.at_bound { " (at a bound)" } else { "" }
        );
    }
    let id = &f.identifiability;
    s += &format!(
        "\n{} iterations, {} simulation points. Jacobian rank {} of {}, condition number {:.3e}, singular values {:?}.\n",
        f.iterations,
        f.points_evaluated,
        id.rank,
        f.free.len(),
        id.condition_number,
        id.singular_values.iter().map(|v| format!("{v:.3e}")).collect::<Vec<_>>()
    );
    if f.free.len() > 1 {
        s += "\nCorrelations:\n\n| |";
        for p in &f.free {
            s += &format!(" {} |", p.parameter);
        }
        s += "\n|---|";
        s += &"---|".repeat(f.free.len());
        s += "\n";
        for (a, p) in f.free.iter().enumerate() {
            s += &format!("| {} |", p.parameter);
            for b in 0..f.free.len() {
                s += &format!(" {:+.3} |", id.correlations[a][b]);
            }
            s += "\n";
        }
    }
    if !id.interval_check.is_empty() {
        s += "\nInterval check, χ² rise at value ∓ 2 se, the other parameters held (the Jacobian's prediction in \
              brackets; 4 for one parameter): ";
        let parts: Vec<String> = id
            .interval_check
            .iter()
            .map(|c| format!("{} {:+.2} / {:+.2} ({:.2})", c.parameter, c.below, c.above, c.expected))
            .collect();
        s += &parts.join("; ");
        s += ".\n";
    }
    for w in &id.warnings {
        s += &format!("\n**Warning:** {w}.\n");
    }
    s
}

/// The diagnosis as markdown.
pub fn diagnosis_markdown(d: &Diagnosis) -> String {
    let mut s = format!(
        "{}\n\n| rank | effect | T | p | Holm p | significant | estimate | predicted χ² | refitted χ² (value) | distinct |\n|---|---|---|---|---|---|---|---|---|---|\n",
        d.summary
    );
    for (k, t) in d.ranked.iter().enumerate() {
        if let Some(e) = &t.error {
            s += &format!(
                "| {} | {} ({}) | — | — | — | not tested: {e} | | | | |\n",
                k + 1,
                t.effect.name,
                t.effect.parameter
            );
            continue;
        }
        s += &format!(
            "| {} | {} ({}) | {:+.2} | {:.2e} | {:.2e} | {} | {} | {:.1} | {} | {:.2} |\n",
            k + 1,
            t.effect.name,
            t.effect.parameter,
            t.statistic,
            t.p_value,
            t.p_adjusted,
            if t.significant { "yes" } else { "no" },
            num(t.estimate),
            t.predicted_chi2,
            match (t.refit_chi2, t.refit_value) {
                (Some(c), Some(v)) if t.refit_needs_effect == Some(false) => {
                    format!("{c:.1} ({}, not needed)", num(v))
                }
                (Some(c), Some(v)) => format!("{c:.1} ({})", num(v)),
                _ => "—".into(),
            },
            t.distinct_fraction
        );
    }
    s
}

/// Residual z-scores by observation, as an SVG bar chart.
pub fn plot_residuals(c: &Comparison, path: &Path, title: &str) -> Result<(), DiscoveryError> {
    let rows: Vec<&crate::compare::Residual> = c.rows.iter().filter(|r| r.z.is_finite()).collect();
    let zmax = rows.iter().map(|r| r.z.abs()).fold(3.0, f64::max) * 1.1;
    let h = 120 + 18 * rows.len() as u32;
    let root = SVGBackend::new(path, (900, h)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| io(path, e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(330)
        .build_cartesian_2d(-zmax..zmax, 0.0..rows.len() as f64)
        .map_err(|e| io(path, e))?;
    let labels: Vec<String> = rows.iter().map(|r| r.label.clone()).collect();
    chart
        .configure_mesh()
        .x_desc("z = (simulated − measured)/σ (standard deviations)")
        .y_desc("observation")
        .y_labels(rows.len().max(1))
        .y_label_formatter(&|y| {
            let k = y.floor() as usize;
            labels.get(k).cloned().unwrap_or_default()
        })
        .draw()
        .map_err(|e| io(path, e))?;
    for band in [-2.0, 2.0] {
        chart
            .draw_series(LineSeries::new(vec![(band, 0.0), (band, rows.len() as f64)], BLACK.mix(0.3)))
            .map_err(|e| io(path, e))?;
    }
    chart
        .draw_series(rows.iter().enumerate().map(|(k, r)| {
            let color = if r.z.abs() > 2.0 { RED.mix(0.8) } else { BLUE.mix(0.6) };
            Rectangle::new([(0.0, k as f64 + 0.15), (r.z, k as f64 + 0.85)], color.filled())
        }))
        .map_err(|e| io(path, e))?;
    root.present().map_err(|e| io(path, e))
}

/// One SVG per measured profile: measured ± u against simulated ± se.
pub fn plot_profiles(
    set: &MeasurementSet,
    c: &Comparison,
    dir: &Path,
) -> Result<Vec<PathBuf>, DiscoveryError> {
    let mut out = Vec::new();
    for e in &set.experiments {
        for m in e.observables.iter().filter(|m| !m.x.is_empty()) {
            let rows: Vec<&crate::compare::Residual> =
                c.rows.iter().filter(|r| r.experiment == e.name && r.observable == m.name).collect();
            let path = dir.join(format!("profile_{}_{}.svg", e.name, m.name));
            let xs: Vec<f64> = rows.iter().filter_map(|r| r.station).collect();
            let ys: Vec<f64> = rows
                .iter()
                .flat_map(|r| [r.measured - r.uncertainty, r.measured + r.uncertainty, r.simulated])
                .filter(|v| v.is_finite())
                .collect();
            let (x0, x1) = (
                xs.iter().copied().fold(f64::INFINITY, f64::min),
                xs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            );
            let (y0, y1) = (
                ys.iter().copied().fold(f64::INFINITY, f64::min),
                ys.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            );
            let pad = |a: f64, b: f64| {
                let d = (b - a).abs().max(1e-9 * a.abs().max(1.0));
                (a - 0.1 * d, b + 0.1 * d)
            };
            let ((x0, x1), (y0, y1)) = (pad(x0, x1), pad(y0, y1));
            let root = SVGBackend::new(&path, (720, 480)).into_drawing_area();
            root.fill(&WHITE).map_err(|e| io(&path, e))?;
            let mut chart = ChartBuilder::on(&root)
                .caption(format!("{} / {}", e.name, m.name), ("sans-serif", 18))
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(|e| io(&path, e))?;
            chart
                .configure_mesh()
                .x_desc(format!("x ({})", m.x_unit.clone().unwrap_or_default()))
                .y_desc(format!("{} ({})", m.name, m.unit))
                .draw()
                .map_err(|e| io(&path, e))?;
            for r in &rows {
                let x = r.station.unwrap_or(0.0);
                chart
                    .draw_series(LineSeries::new(
                        vec![(x, r.measured - r.uncertainty), (x, r.measured + r.uncertainty)],
                        BLACK,
                    ))
                    .map_err(|e| io(&path, e))?;
            }
            chart
                .draw_series(
                    rows.iter()
                        .map(|r| Circle::new((r.station.unwrap_or(0.0), r.measured), 4, BLACK.filled())),
                )
                .map_err(|e| io(&path, e))?
                .label("measured ± u")
                .legend(|(x, y)| Circle::new((x, y), 4, BLACK.filled()));
            let sim: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r.simulated.is_finite())
                .map(|r| (r.station.unwrap_or(0.0), r.simulated))
                .collect();
            chart
                .draw_series(LineSeries::new(sim.clone(), RED.stroke_width(2)))
                .map_err(|e| io(&path, e))?
                .label("simulated (mean of seeds)")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()
                .map_err(|e| io(&path, e))?;
            root.present().map_err(|e| io(&path, e))?;
            drop(chart);
            drop(root);
            out.push(path);
        }
    }
    Ok(out)
}

/// χ²/dof over discover's rounds, as an SVG.
pub fn plot_misfit(r: &DiscoverReport, path: &Path) -> Result<(), DiscoveryError> {
    let h = r.misfit_history();
    let ymax = h.iter().copied().filter(|v| v.is_finite()).fold(2.0, f64::max) * 1.1;
    let root = SVGBackend::new(path, (720, 480)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| io(path, e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption("Misfit over discover's rounds", ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(-0.2..(h.len() as f64 - 0.8).max(0.2), (0.0..ymax).log_scale().base(10.0))
        .map_err(|e| io(path, e))?;
    let names: Vec<String> = r
        .steps
        .iter()
        .map(|s| if s.effects.is_empty() { "base".into() } else { s.effects.join("+") })
        .collect();
    chart
        .configure_mesh()
        .x_labels(h.len().max(1))
        .x_label_formatter(&|x| names.get(x.round() as usize).cloned().unwrap_or_default())
        .x_desc("round (the model's effects)")
        .y_desc("χ²/dof (dimensionless)")
        .draw()
        .map_err(|e| io(path, e))?;
    let pts: Vec<(f64, f64)> = h.iter().enumerate().map(|(k, v)| (k as f64, v.max(1e-3))).collect();
    chart.draw_series(LineSeries::new(pts.clone(), BLUE.stroke_width(2))).map_err(|e| io(path, e))?;
    chart.draw_series(pts.iter().map(|p| Circle::new(*p, 5, BLUE.filled()))).map_err(|e| io(path, e))?;
    chart
        .draw_series(LineSeries::new(vec![(-0.2, 1.0), (h.len() as f64, 1.0)], BLACK.mix(0.4)))
        .map_err(|e| io(path, e))?;
    root.present().map_err(|e| io(path, e))
}

/// Writes compare's files into `dir`: comparison.json, comparison.md,
/// residuals.svg and one SVG per profile.
pub fn write_comparison(
    set: &MeasurementSet,
    c: &Comparison,
    dir: &Path,
) -> Result<Vec<PathBuf>, DiscoveryError> {
    let mut files = vec![dir.join("comparison.json"), dir.join("comparison.md"), dir.join("residuals.svg")];
    write_json(&files[0], c)?;
    write_text(&files[1], &format!("# Model against measurements\n\n{}", comparison_markdown(c)))?;
    plot_residuals(c, &files[2], "Residuals by observable")?;
    files.extend(plot_profiles(set, c, dir)?);
    Ok(files)
}

/// Writes fit's files into `dir`: fit.json, fit.md, plots.
pub fn write_fit(set: &MeasurementSet, f: &FitReport, dir: &Path) -> Result<Vec<PathBuf>, DiscoveryError> {
    let mut files = vec![
        dir.join("fit.json"),
        dir.join("fit.md"),
        dir.join("fitted_model.json"),
        dir.join("residuals.svg"),
    ];
    write_json(&files[0], f)?;
    write_text(
        &files[1],
        &format!(
            "# Fit to every observable\n\n{}\n## Comparison at the fit\n\n{}",
            fit_markdown(f),
            comparison_markdown(&f.comparison)
        ),
    )?;
    write_json(&files[2], &f.model)?;
    plot_residuals(&f.comparison, &files[3], "Residuals at the fit")?;
    files.extend(plot_profiles(set, &f.comparison, dir)?);
    Ok(files)
}

/// What a round did next, for the rounds table.
fn step_action(s: &DiscoverStep) -> String {
    match (&s.added, &s.removed, &s.adopted, s.restarted) {
        (Some(e), _, _, _) => format!("add {e}"),
        (_, Some(e), _, _) => format!("remove {e}"),
        (_, _, Some(f), _) => format!("adopt rival {f}"),
        (_, _, _, true) => "refit from a better start".into(),
        _ => "—".into(),
    }
}

/// The removal tests of one round as a table.
pub fn removal_markdown(tests: &[RemovalTest]) -> String {
    let mut md = String::from(
        "| effect | χ² with | χ² without | Λ | p | Holm p | parameter | needed | presence |\n\
         |---|---|---|---|---|---|---|---|---|\n",
    );
    for t in tests {
        md += &format!(
            "| {} | {:.2} | {:.2} | {:.2} | {:.2e} | {:.2e} | {} | {} | {:.1}σ |\n",
            t.effect,
            t.chi2_with,
            t.chi2_without,
            t.statistic,
            t.p_value,
            t.p_adjusted,
            match (t.value, t.se) {
                (Some(v), Some(se)) => format!("{} ± {}", num(v), num(se)),
                _ => "fixed".into(),
            },
            if t.needed { "yes" } else { "no" },
            t.sigma
        );
    }
    md
}

/// The search's conclusion: presence of each effect, rivals, proposals.
pub fn conclusion_markdown(r: &DiscoverReport) -> String {
    let mut md = String::from("\n## Conclusion\n\n");
    md += &format!("Final model: {}. Moves: {}.\n", describe(&r.model.effects), {
        let m = r.moves();
        if m.is_empty() {
            "none".to_string()
        } else {
            m.join(", ")
        }
    });
    if !r.presence.is_empty() {
        md += "\n### Each effect's presence (χ² rise when it is removed)\n\n";
        md += &removal_markdown(&r.presence);
    }
    if let Some(rv) = &r.rivals {
        md += &format!(
            "\n### Rival forms\n\nRule: {}. The search fitted {} simulation points.\n\n{}\n\n",
            rv.rule, rv.points_evaluated, rv.conclusion
        );
        md += "| form | change | χ² | k | AIC | ΔAIC | parameters |\n|---|---|---|---|---|---|---|\n";
        let row = |x: &Rival, tag: &str| {
            format!(
                "| {}{} | {} | {:.2} | {} | {:.2} | {:+.2} | {} |\n",
                describe(&x.effects),
                tag,
                if x.change.is_empty() { "best".into() } else { x.change.clone() },
                x.chi2,
                x.free_parameters,
                x.aic,
                x.delta_aic,
                x.parameters
                    .iter()
                    .map(|p| format!("{} {} ± {}", p.parameter, num(p.value), num(p.se)))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        };
        md += &row(&rv.best, "");
        for x in &rv.rivals {
            md += &row(x, " (rival)");
        }
        for x in rv.rejected.iter().take(6) {
            md += &row(x, "");
        }
        for why in &rv.skipped {
            md += &format!("\nSkipped: {why}.\n");
        }
        if !rv.screened.is_empty() {
            md += "\nScreened out without a refit (first-order ΔAIC beyond the margin plus the tolerance): ";
            md += &rv
                .screened
                .iter()
                .map(|x| {
                    format!(
                        "{} ({}, ΔAIC ≈ {:+.1}, tolerance {:.1})",
                        describe(&x.effects),
                        x.change,
                        x.predicted_delta_aic,
                        x.tolerance
                    )
                })
                .collect::<Vec<_>>()
                .join("; ");
            md += ".\n";
        }
    }
    if !r.proposals.is_empty() {
        md += "\n### The experiments that would tell the rivals apart\n\n";
        md +=
            "| experiment | scenario | conditions | separation (refitted) | pairs |\n|---|---|---|---|---|\n";
        for p in &r.proposals {
            md += &format!(
                "| {} | {} | {} | {:.1}σ | {} |\n",
                p.experiment.name,
                p.experiment.scenario.name(),
                serde_json::to_string(&p.experiment.conditions).unwrap_or_default().replace('|', "/"),
                p.sigma,
                p.pairs
                    .iter()
                    .map(|q| format!(
                        "{} vs {}: {:.1}σ (fixed parameters {:.1}σ)",
                        q.a, q.b, q.sigma, q.fixed_sigma
                    ))
                    .collect::<Vec<_>>()
                    .join("; ")
            );
        }
    }
    md
}

/// Writes discover's files into `dir`: discover.json, discover.md,
/// misfit.svg, final_model.json and the final residual plots.
pub fn write_discover(
    set: &MeasurementSet,
    r: &DiscoverReport,
    dir: &Path,
) -> Result<Vec<PathBuf>, DiscoveryError> {
    let mut files = vec![
        dir.join("discover.json"),
        dir.join("discover.md"),
        dir.join("misfit.svg"),
        dir.join("final_model.json"),
    ];
    write_json(&files[0], r)?;
    let mut md = format!(
        "# Discover: compare, fit, diagnose, add, refit\n\nSimulator: {}. Stopped: {}.\n\n",
        r.simulator, r.stopped
    );
    md += "| round | effects | χ² | dof | χ²/dof | p | then |\n|---|---|---|---|---|---|---|\n";
    for (k, s) in r.steps.iter().enumerate() {
        let c = &s.fit.comparison;
        md += &format!(
            "| {k} | {} | {:.1} | {} | {:.2} | {:.2e} | {} |\n",
            if s.effects.is_empty() { "(base)".into() } else { s.effects.join(", ") },
            c.chi2,
            c.dof,
            c.chi2_per_dof,
            c.p_value,
            step_action(s)
        );
    }
    md += "\n## Each observable's z-score by round\n\n| observable |";
    for k in 0..r.steps.len() {
        md += &format!(" round {k} |");
    }
    md += "\n|---|";
    md += &"---|".repeat(r.steps.len());
    md += "\n";
    if let Some(first) = r.steps.first() {
        for (i, row) in first.fit.comparison.rows.iter().enumerate() {
            md += &format!("| {} |", row.label);
            for s in &r.steps {
                md += &format!(" {:+.2} |", s.fit.comparison.rows[i].z);
            }
            md += "\n";
        }
    }
    md += &conclusion_markdown(r);
    for (k, s) in r.steps.iter().enumerate() {
        md += &format!("\n## Round {k}\n\n### Fit\n\n{}", fit_markdown(&s.fit));
        if !s.removal.is_empty() {
            md += &format!("\n### Removal tests\n\n{}", removal_markdown(&s.removal));
        }
        if let Some(d) = &s.diagnosis {
            md += &format!("\n### Diagnosis\n\n{}", diagnosis_markdown(d));
        }
        if !s.why.is_empty() {
            md += &format!("\n{}.\n", s.why);
        }
    }
    write_text(&files[1], &md)?;
    plot_misfit(r, &files[2])?;
    write_json(&files[3], &r.model)?;
    if let Some(last) = r.steps.last() {
        let p = dir.join("residuals_final.svg");
        plot_residuals(&last.fit.comparison, &p, "Residuals after discover")?;
        files.push(p);
        if let Some(first) = r.steps.first() {
            let p = dir.join("residuals_initial.svg");
            plot_residuals(&first.fit.comparison, &p, "Residuals of the starting model (fitted)")?;
            files.push(p);
        }
        files.extend(plot_profiles(set, &last.fit.comparison, dir)?);
    }
    Ok(files)
}
