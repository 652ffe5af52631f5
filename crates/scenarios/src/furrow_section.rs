//! Furrow width and depth from a cross-section profile (the paper's Fig. 10).
//!
//! Definition used (Fig. 10 draws the furrow as a V cut below the soil
//! surface): the undisturbed level h₀ is the median height of the profile's
//! outer parts (the outer `edge_fraction` of stations on each side); the
//! depth is h₀ minus the lowest point; the width is the distance between
//! the two crossings of h₀, found by walking outwards from the lowest point
//! and interpolating linearly, so that soil thrown up beside the furrow
//! (ridges above h₀) does not widen it.

use serde::{Deserialize, Serialize};

/// Width and depth of one cross-section (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct FurrowSection {
    /// Undisturbed surface level h₀ (m).
    pub surface: f64,
    /// Depth h₀ − min h (m).
    pub depth: f64,
    /// Width at h₀ (m); NaN when a side never climbs back to h₀.
    pub width: f64,
    /// Lateral position of the lowest point (m).
    pub centre: f64,
}

/// Measures a cross-section given as heights `h` at lateral stations `y`
/// (sorted, NaN for empty stations).
pub fn measure_section(y: &[f64], h: &[f64], edge_fraction: f64) -> Option<FurrowSection> {
    let pts: Vec<(f64, f64)> =
        y.iter().zip(h).filter(|(_, h)| h.is_finite()).map(|(a, b)| (*a, *b)).collect();
    if pts.len() < 5 {
        return None;
    }
    let n_edge = ((pts.len() as f64 * edge_fraction).ceil() as usize).max(1);
    let mut edges: Vec<f64> = pts[..n_edge].iter().chain(&pts[pts.len() - n_edge..]).map(|p| p.1).collect();
    edges.sort_by(f64::total_cmp);
    let h0 = if edges.len() % 2 == 1 {
        edges[edges.len() / 2]
    } else {
        0.5 * (edges[edges.len() / 2 - 1] + edges[edges.len() / 2])
    };
    let (imin, _) =
        pts.iter().enumerate().fold((0, f64::INFINITY), |a, (i, p)| if p.1 < a.1 { (i, p.1) } else { a });
    let depth = h0 - pts[imin].1;
    let crossing = |range: Box<dyn Iterator<Item = usize>>, step: isize| -> Option<f64> {
        for i in range {
            let j = (i as isize + step) as usize;
            let (a, b) = (pts[i], pts[j]);
            if a.1 < h0 && b.1 >= h0 {
                let t = (h0 - a.1) / (b.1 - a.1);
                return Some(a.0 + t * (b.0 - a.0));
            }
        }
        None
    };
    let left = crossing(Box::new((1..=imin).rev()), -1);
    let right = crossing(Box::new(imin..pts.len() - 1), 1);
    let width = match (left, right) {
        (Some(l), Some(r)) => r - l,
        _ => f64::NAN,
    };
    Some(FurrowSection { surface: h0, depth, width, centre: pts[imin].0 })
}

/// The paper's Eq. 8: the mean of the width and depth relative errors (%).
pub fn comprehensive_error(measured: (f64, f64), simulated: (f64, f64)) -> f64 {
    let (wp, vp) = measured;
    let (ws, vs) = simulated;
    50.0 * ((wp - ws).abs() / wp + (vp - vs).abs() / vp)
}
