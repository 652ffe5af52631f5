//! The repose map's plot: every run's angle against the Bond number, in
//! the colours of the collapse plots.

use std::path::Path;

use plotters::prelude::*;
use scenarios::AngleDefinition;

use super::ReposeMap;
use crate::collapse_plots::{colour, err};
use crate::error::CalibError;

/// The repose map: every run's angle against the Bond number, one colour a
/// definition (offset a little along Bo so that they do not hide each
/// other), standing blocks as crosses at 90°, the slope band shaded.
pub fn repose_map_plot(map: &ReposeMap, path: &Path) -> Result<(), CalibError> {
    let bonds: Vec<f64> = map.points.iter().map(|p| p.bond).collect();
    let (b0, b1) = bonds.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    let pad = 0.05 * (b1 - b0).max(1.0);
    let (x0, x1) = (b0 - pad, b1 + pad);
    let root = SVGBackend::new(path, (900, 480)).into_drawing_area();
    root.fill(&WHITE).map_err(err(path))?;
    let mut c = ChartBuilder::on(&root)
        .caption(
            format!("Collapse outcome against cohesion ({}; crosses: the block stands)", map.fidelity),
            ("sans-serif", 15),
        )
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, 0f64..95f64)
        .map_err(err(path))?;
    c.configure_mesh()
        .x_desc("granular Bond number (JKR pull-off / grain weight)")
        .y_desc("angle of repose (deg)")
        .draw()
        .map_err(err(path))?;
    let (lo, hi) = map.config.band_deg;
    c.draw_series(std::iter::once(Rectangle::new([(x0, lo), (x1, hi)], RGBColor(230, 230, 200).filled())))
        .map_err(err(path))?;
    let dx = 0.012 * (x1 - x0);
    for (k, d) in AngleDefinition::ALL.into_iter().enumerate() {
        let off = (k as f64 - 1.0) * dx;
        let heaps: Vec<(f64, f64)> = map
            .points
            .iter()
            .flat_map(|p| {
                p.runs.iter().filter(|r| !r.stands).map(move |r| (p.bond + off, r.angles[d.name()]))
            })
            .filter(|(_, a)| a.is_finite())
            .collect();
        let style = colour(d).filled();
        c.draw_series(heaps.iter().map(|&p| Circle::new(p, 3, style)))
            .map_err(err(path))?
            .label(d.name())
            .legend(move |(x, y)| Circle::new((x + 8, y), 3, style));
    }
    let standing: Vec<(f64, f64)> = map
        .points
        .iter()
        .flat_map(|p| p.runs.iter().filter(|r| r.stands).map(move |_| (p.bond, 90.0)))
        .collect();
    c.draw_series(standing.iter().map(|&p| Cross::new(p, 5, BLACK.stroke_width(2)))).map_err(err(path))?;
    c.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .position(SeriesLabelPosition::LowerRight)
        .draw()
        .map_err(err(path))?;
    root.present().map_err(err(path))
}
