//! SVG plots of collapses: the side view of one run (its surface profile
//! and the line of every angle definition, the one in use drawn thick).
//! The repose map's plot is beside the map (`repose_map/plot.rs`), in the
//! same colours.

use std::path::Path;

use plotters::prelude::*;
use scenarios::{AngleDefinition, Observables};

use crate::error::CalibError;

pub(crate) fn err<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> CalibError + '_ {
    move |e| CalibError::Io { path: path.display().to_string(), reason: format!("plot: {e}") }
}

/// The colour of a definition, the same in every plot.
pub(crate) fn colour(d: AngleDefinition) -> RGBColor {
    match d {
        AngleDefinition::LineFit => RGBColor(30, 90, 200),
        AngleDefinition::Face => RGBColor(200, 50, 40),
        AngleDefinition::TopToToe => RGBColor(40, 150, 60),
    }
}

/// The side view of one collapse: the surface profile (mm) and the line
/// each definition read, with its angle in the legend; `used` is drawn
/// thick and named in the caption. A standing block has no lines (90° by
/// every definition).
pub fn collapse_profile(
    obs: &Observables,
    title: &str,
    used: AngleDefinition,
    path: &Path,
) -> Result<(), CalibError> {
    let Some(surface) = obs.profiles.get("surface") else {
        return Err(CalibError::Io {
            path: path.display().to_string(),
            reason: "the run has no surface profile".into(),
        });
    };
    let pts: Vec<(f64, f64)> = surface
        .x
        .iter()
        .zip(&surface.y)
        .filter(|(_, h)| h.is_finite())
        .map(|(x, h)| (1e3 * x, 1e3 * h))
        .collect();
    let xmax = surface.x.last().map_or(300.0, |x| 1e3 * x + 5.0);
    let hmax = pts.iter().map(|p| p.1).fold(10.0, f64::max) * 1.15;
    let stands = obs.get("stands").unwrap_or(0.0) > 0.5;
    let root = SVGBackend::new(path, (840, 420)).into_drawing_area();
    root.fill(&WHITE).map_err(err(path))?;
    let verdict =
        if stands { "the block stands (90°)".to_string() } else { format!("angle by {}", used.name()) };
    let mut c = ChartBuilder::on(&root)
        .caption(format!("{title}: {verdict}"), ("sans-serif", 14))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(64)
        .build_cartesian_2d(0f64..xmax, 0f64..hmax)
        .map_err(err(path))?;
    c.configure_mesh()
        .x_desc("x from the back wall (mm)")
        .y_desc("surface height (mm)")
        .draw()
        .map_err(err(path))?;
    c.draw_series(LineSeries::new(pts.iter().copied(), BLACK.stroke_width(2)))
        .map_err(err(path))?
        .label("surface")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], BLACK.stroke_width(2)));
    for d in AngleDefinition::ALL {
        let Some(line) = obs.profiles.get(&format!("{}_line", d.observable())) else { continue };
        let angle = obs.get(d.observable()).unwrap_or(f64::NAN);
        let width = if d == used { 4 } else { 2 };
        let style = colour(d).stroke_width(width);
        let seg: Vec<(f64, f64)> = line.x.iter().zip(&line.y).map(|(x, h)| (1e3 * x, 1e3 * h)).collect();
        c.draw_series(LineSeries::new(seg, style))
            .map_err(err(path))?
            .label(format!("{}: {angle:.1}°{}", d.name(), if d == used { " (used)" } else { "" }))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], style));
    }
    c.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(err(path))?;
    root.present().map_err(err(path))
}
