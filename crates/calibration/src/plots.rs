//! SVG plots of a calibration report (plotters, SVG backend, no fonts or
//! native libraries needed): the Pareto chart of the screening effects,
//! the steepest-ascent path, response-surface contours around the optimum,
//! predicted against simulated, and residuals.

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use crate::error::CalibError;
use crate::isolines;
use crate::pipeline::Report;
use crate::surface::predictor;

fn err<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> CalibError + '_ {
    move |e| CalibError::Io { path: path.display().to_string(), reason: format!("plot: {e}") }
}

fn span(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = v
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = 0.05 * (hi - lo).max(1e-9);
    (lo - pad, hi + pad)
}

/// Pareto chart of the screening's |coded slope| per real factor.
pub fn pareto(report: &Report, path: &Path) -> Result<(), CalibError> {
    let mut s: Vec<(String, f64, bool)> = report
        .screening
        .slopes
        .iter()
        .map(|f| (f.name.clone(), 2.0 * f.slope.abs(), report.screening.selected.contains(&f.name)))
        .collect();
    s.sort_by(|a, b| b.1.total_cmp(&a.1));
    let root = SVGBackend::new(path, (720, 420)).into_drawing_area();
    root.fill(&WHITE).map_err(err(path))?;
    let ymax = s.iter().map(|v| v.1).fold(1e-9, f64::max) * 1.1;
    let mut c = ChartBuilder::on(&root)
        .caption(format!("Screening effects ({})", report.screening.method), ("sans-serif", 15))
        .margin(10)
        .x_label_area_size(60)
        .y_label_area_size(60)
        .build_cartesian_2d(0f64..s.len() as f64, 0f64..ymax)
        .map_err(err(path))?;
    let names: Vec<String> = s.iter().map(|v| v.0.clone()).collect();
    c.configure_mesh()
        .disable_x_mesh()
        .x_labels(s.len() * 2 + 1)
        .x_label_formatter(&|x| {
            let i = x.floor() as usize;
            if (x - i as f64 - 0.5).abs() < 0.26 {
                names.get(i).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .y_desc("|effect| (degrees, high − low)")
        .draw()
        .map_err(err(path))?;
    c.draw_series(s.iter().enumerate().map(|(i, (_, v, sel))| {
        let colour = if *sel { RGBColor(200, 60, 40) } else { RGBColor(150, 150, 150) };
        Rectangle::new([(i as f64 + 0.15, 0.0), (i as f64 + 0.85, *v)], colour.filled())
    }))
    .map_err(err(path))?;
    root.present().map_err(err(path))
}

/// The steepest-ascent path: angle against path coordinate, target line.
pub fn ascent(report: &Report, path: &Path) -> Result<(), CalibError> {
    let pts: Vec<(f64, f64, bool)> =
        report.ascent.points.iter().map(|p| (p.t, p.run.angle_deg, p.run.stands)).collect();
    let (x0, x1) = span(pts.iter().map(|p| p.0));
    let root = SVGBackend::new(path, (720, 420)).into_drawing_area();
    root.fill(&WHITE).map_err(err(path))?;
    let mut c = ChartBuilder::on(&root)
        .caption(
            format!(
                "Steepest ascent, angle by {} (hollow: the block stands, 90°)",
                report.config.angle_definition.name()
            ),
            ("sans-serif", 15),
        )
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(x0..x1, 0f64..95f64)
        .map_err(err(path))?;
    c.configure_mesh()
        .x_desc("path coordinate t (coded)")
        .y_desc("angle of repose (deg)")
        .draw()
        .map_err(err(path))?;
    let t = report.config.target_angle_deg;
    c.draw_series(LineSeries::new(vec![(x0, t), (x1, t)], RGBColor(40, 140, 40))).map_err(err(path))?;
    c.draw_series(LineSeries::new(pts.iter().map(|p| (p.0, p.1)), BLUE)).map_err(err(path))?;
    c.draw_series(pts.iter().map(|p| {
        let style = if p.2 { BLUE.stroke_width(2) } else { BLUE.filled() };
        Circle::new((p.0, p.1), 5, style)
    }))
    .map_err(err(path))?;
    let b = &report.ascent.points[report.ascent.best];
    c.draw_series(std::iter::once(Circle::new((b.t, b.run.angle_deg), 9, RED.stroke_width(2))))
        .map_err(err(path))?;
    root.present().map_err(err(path))
}

/// Predicted against simulated angle of the surface runs, and residuals.
pub fn fit_quality(report: &Report, pred_path: &Path, resid_path: &Path) -> Result<(), CalibError> {
    let s = &report.surface;
    let pts: Vec<(f64, f64, bool)> =
        s.runs.iter().zip(&s.fit.predicted).map(|(r, p)| (r.angle_deg, *p, r.stands)).collect();
    let (lo, hi) = span(pts.iter().flat_map(|p| [p.0, p.1]));
    let root = SVGBackend::new(pred_path, (520, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(err(pred_path))?;
    let mut c = ChartBuilder::on(&root)
        .caption(
            format!(
                "Predicted vs simulated, angle by {} (hollow: stood, censored)",
                report.config.angle_definition.name()
            ),
            ("sans-serif", 15),
        )
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(lo..hi, lo..hi)
        .map_err(err(pred_path))?;
    c.configure_mesh().x_desc("simulated (deg)").y_desc("predicted (deg)").draw().map_err(err(pred_path))?;
    c.draw_series(LineSeries::new(vec![(lo, lo), (hi, hi)], BLACK.mix(0.4))).map_err(err(pred_path))?;
    c.draw_series(pts.iter().map(|p| {
        let style = if p.2 { BLUE.stroke_width(2) } else { BLUE.filled() };
        Circle::new((p.0, p.1), 4, style)
    }))
    .map_err(err(pred_path))?;
    root.present().map_err(err(pred_path))?;
    let res: Vec<(f64, f64, bool)> =
        pts.iter().enumerate().map(|(i, p)| ((i + 1) as f64, p.0 - p.1, p.2)).collect();
    let (rlo, rhi) = span(res.iter().map(|p| p.1).chain([0.0]));
    let root = SVGBackend::new(resid_path, (720, 380)).into_drawing_area();
    root.fill(&WHITE).map_err(err(resid_path))?;
    let mut c = ChartBuilder::on(&root)
        .caption("Residuals (simulated − predicted) by run", ("sans-serif", 15))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(0f64..(res.len() + 1) as f64, rlo..rhi)
        .map_err(err(resid_path))?;
    c.configure_mesh().x_desc("run").y_desc("residual (deg)").draw().map_err(err(resid_path))?;
    c.draw_series(LineSeries::new(vec![(0.0, 0.0), ((res.len() + 1) as f64, 0.0)], BLACK.mix(0.4)))
        .map_err(err(resid_path))?;
    c.draw_series(res.iter().map(|p| {
        let style = if p.2 { RED.stroke_width(2) } else { RED.filled() };
        Circle::new((p.0, p.1), 4, style)
    }))
    .map_err(err(resid_path))?;
    root.present().map_err(err(resid_path))
}

/// An axis label: the factor's name and its unit.
fn with_unit(f: &crate::config::FactorSpec) -> String {
    match f.parameter.unit() {
        "" => format!("{} (-)", f.name),
        u => format!("{} ({u})", f.name),
    }
}

/// The colour of a value u in [0, 1] (blue low, red high).
fn ramp(u: f64) -> HSLColor {
    HSLColor(0.66 * (1.0 - u.clamp(0.0, 1.0)), 0.7, 0.55)
}

/// Contour plots of the predicted angle over each pair of surface factors,
/// the others at the optimum: colour by the angle with its colour scale,
/// labelled isolines, the target's isoline in black, the optimum marked,
/// axes with their units. Returns the files.
pub fn contours(report: &Report, dir: &Path) -> Result<Vec<PathBuf>, CalibError> {
    let s = &report.surface;
    let k = s.factors.len();
    let opt = s.solutions.first().map(|o| o.coded.clone()).unwrap_or_else(|| vec![0.0; k]);
    let mut files = Vec::new();
    let target = report.config.target_angle_deg;
    let definition = report.config.angle_definition.name();
    let predict = predictor(&s.fit, k);
    let n = 40;
    for a in 0..k {
        for b in a + 1..k {
            let path = dir.join(format!("contour_{}{}.svg", rsm::factor_letter(a), rsm::factor_letter(b)));
            let (fa, fb) = (&s.factors[a], &s.factors[b]);
            // The field at the grid's nodes, coded -1..1 on both axes.
            let coded = |i: usize| -1.0 + 2.0 * i as f64 / n as f64;
            let values: Vec<Vec<f64>> = (0..=n)
                .map(|i| {
                    (0..=n)
                        .map(|j| {
                            let mut x = opt.clone();
                            x[a] = coded(i);
                            x[b] = coded(j);
                            predict(&x)
                        })
                        .collect()
                })
                .collect();
            let (lo, hi) = values
                .iter()
                .flatten()
                .filter(|v| v.is_finite())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(*v), h.max(*v)));
            // A reduced model with no term in these factors is flat: say so
            // on the plot rather than draw one colour without a word.
            let flat = !lo.is_finite() || hi - lo <= 1e-9 * hi.abs().max(1.0);
            let (lo, hi) = match (lo.is_finite(), flat) {
                (false, _) => (0.0, 1.0),
                (true, true) => (lo - 1.0, lo + 1.0),
                (true, false) => (lo, hi),
            };
            let at = |p: (f64, f64)| {
                let u = -1.0 + 2.0 * p.0 / n as f64;
                let v = -1.0 + 2.0 * p.1 / n as f64;
                (fa.actual(u), fb.actual(v))
            };
            let root = SVGBackend::new(&path, (680, 540)).into_drawing_area();
            root.fill(&WHITE).map_err(err(&path))?;
            let (left, right) = root.split_horizontally(570);
            let mut c = ChartBuilder::on(&left)
                .caption(
                    format!("Predicted angle of repose ({definition}) over {} and {}", fa.name, fb.name),
                    ("sans-serif", 14),
                )
                .margin(10)
                .x_label_area_size(45)
                .y_label_area_size(80)
                .build_cartesian_2d(fa.low..fa.high, fb.low..fb.high)
                .map_err(err(&path))?;
            c.configure_mesh()
                .x_desc(with_unit(fa))
                .y_desc(with_unit(fb))
                .disable_mesh()
                .draw()
                .map_err(err(&path))?;
            let mut rects = Vec::with_capacity(n * n);
            for i in 0..n {
                for j in 0..n {
                    let v =
                        0.25 * (values[i][j] + values[i + 1][j] + values[i][j + 1] + values[i + 1][j + 1]);
                    let colour = ramp((v - lo) / (hi - lo));
                    let (p0, p1) = (at((i as f64, j as f64)), at(((i + 1) as f64, (j + 1) as f64)));
                    rects.push(Rectangle::new([p0, p1], colour.filled()));
                }
            }
            c.draw_series(rects).map_err(err(&path))?;
            // Isolines: round levels in grey-white, the target in black.
            let mut levels: Vec<(f64, bool)> =
                isolines::nice_levels(lo, hi, 6).into_iter().map(|l| (l, false)).collect();
            if target > lo && target < hi {
                levels.retain(|(l, _)| (l - target).abs() > 1e-9);
                levels.push((target, true));
            }
            for (level, is_target) in levels {
                let segs = isolines::isoline(&values, level);
                let style = if is_target { BLACK.stroke_width(3) } else { WHITE.stroke_width(1) };
                for (p, q) in &segs {
                    c.draw_series(std::iter::once(PathElement::new(vec![at(*p), at(*q)], style)))
                        .map_err(err(&path))?;
                }
                // The label at the middle segment of the line.
                if let Some((p, _)) = segs.get(segs.len() / 2) {
                    let label = if is_target { format!("{level}° target") } else { format!("{level}°") };
                    c.draw_series(std::iter::once(Text::new(label, at(*p), ("sans-serif", 12).into_font())))
                        .map_err(err(&path))?;
                }
            }
            if flat {
                let mid = (0.5 * (fa.low + fa.high), 0.5 * (fb.low + fb.high));
                let note =
                    format!("flat: {:.2}° everywhere (no term in these factors is significant)", lo + 1.0);
                c.draw_series(std::iter::once(Text::new(
                    note,
                    mid,
                    TextStyle::from(("sans-serif", 13).into_font()).pos(
                        plotters::style::text_anchor::Pos::new(
                            plotters::style::text_anchor::HPos::Center,
                            plotters::style::text_anchor::VPos::Center,
                        ),
                    ),
                )))
                .map_err(err(&path))?;
            }
            c.draw_series(std::iter::once(Circle::new(
                (fa.actual(opt[a]), fb.actual(opt[b])),
                6,
                WHITE.stroke_width(3),
            )))
            .map_err(err(&path))?
            .label("optimum")
            .legend(|(x, y)| Circle::new((x, y), 5, BLACK.stroke_width(2)));
            c.configure_series_labels()
                .position(SeriesLabelPosition::LowerRight)
                .background_style(WHITE.mix(0.8))
                .draw()
                .map_err(err(&path))?;
            // The colour scale.
            let mut bar = ChartBuilder::on(&right)
                .margin_top(40)
                .margin_bottom(55)
                .margin_right(10)
                .y_label_area_size(45)
                .caption("angle (°)", ("sans-serif", 12))
                .build_cartesian_2d(0.0..1.0, lo..hi)
                .map_err(err(&path))?;
            bar.configure_mesh()
                .disable_x_axis()
                .disable_mesh()
                .y_labels(6)
                .y_label_style(("sans-serif", 12))
                .draw()
                .map_err(err(&path))?;
            let steps = 60;
            bar.draw_series((0..steps).map(|k| {
                let v0 = lo + (hi - lo) * k as f64 / steps as f64;
                let v1 = lo + (hi - lo) * (k + 1) as f64 / steps as f64;
                Rectangle::new([(0.0, v0), (1.0, v1)], ramp((k as f64 + 0.5) / steps as f64).filled())
            }))
            .map_err(err(&path))?;
            root.present().map_err(err(&path))?;
            drop(c);
            drop(bar);
            drop((left, right));
            drop(root);
            files.push(path);
        }
    }
    Ok(files)
}

/// The simulated cross-section at each station (first seed) against the
/// measured width and depth: the measured furrow drawn as a V of the
/// measured width at the simulated undisturbed level and the measured
/// depth below it. Returns the files.
pub fn furrow_sections(
    report: &crate::verify_furrow::FurrowReport,
    dir: &Path,
) -> Result<Vec<PathBuf>, CalibError> {
    let mut files = Vec::new();
    let Some(run) = report.runs.first() else { return Ok(files) };
    for (i, st) in report.stations.iter().enumerate() {
        let Some(prof) = run.profiles.get(&format!("section_{}", i + 1)) else { continue };
        let path = dir.join(format!("furrow_section_{}.svg", i + 1));
        let pts: Vec<(f64, f64)> = prof
            .x
            .iter()
            .zip(&prof.y)
            .filter(|(_, h)| h.is_finite())
            .map(|(y, h)| (1e3 * y, 1e3 * h))
            .collect();
        let sec = scenarios::measure_section(&prof.x, &prof.y, report.config.edge_fraction);
        let (h0, centre) = sec.map_or((f64::NAN, 0.5 * report.config.bin_width), |s| (s.surface, s.centre));
        let (x0, x1) = span(pts.iter().map(|p| p.0));
        let (y0, y1) = span(pts.iter().map(|p| p.1).chain([1e3 * h0 - st.measured.depth_mm]));
        let root = SVGBackend::new(&path, (720, 420)).into_drawing_area();
        root.fill(&WHITE).map_err(err(&path))?;
        let mut c = ChartBuilder::on(&root)
            .caption(
                format!(
                    "Station {} (x = {:.3} m): simulated (blue) vs measured W {:.0} mm, D {:.0} mm (red)",
                    i + 1,
                    st.simulated_x_m,
                    st.measured.width_mm,
                    st.measured.depth_mm
                ),
                ("sans-serif", 14),
            )
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(err(&path))?;
        c.configure_mesh()
            .x_desc("across the bin (mm)")
            .y_desc("surface height (mm)")
            .draw()
            .map_err(err(&path))?;
        c.draw_series(LineSeries::new(pts.iter().copied(), BLUE.stroke_width(2))).map_err(err(&path))?;
        if h0.is_finite() {
            let (cy, top) = (1e3 * centre, 1e3 * h0);
            let half = 0.5 * st.measured.width_mm;
            let v = vec![(cy - half, top), (cy, top - st.measured.depth_mm), (cy + half, top)];
            c.draw_series(LineSeries::new(v, RED.stroke_width(2))).map_err(err(&path))?;
        }
        root.present().map_err(err(&path))?;
        drop(c);
        drop(root);
        files.push(path);
    }
    Ok(files)
}
