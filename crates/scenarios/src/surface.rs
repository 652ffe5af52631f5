//! The free-surface profile of a granular bed and the angle of its slope.
//!
//! Method (stated, since angles of repose depend on it): the domain is cut
//! into stations along x, each a bin of width `dx`; at each station the
//! surface height is the highest particle top (z + r) in the bin, taken per
//! strip across the width and averaged over the strips that hold
//! particles. The slope is the contiguous part of the profile after the
//! highest station inside the box (see [`slope_angle`]) whose height lies
//! between `low_fraction` and `high_fraction` of that peak; a least-squares
//! line through those stations gives the angle, `atan(−slope)`.

use serde::{Deserialize, Serialize};

/// Surface heights h(x) at stations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct SurfaceProfile {
    /// Station centres along x (m).
    pub x: Vec<f64>,
    /// Mean surface height at each station (m); NaN where empty.
    pub h: Vec<f64>,
}

/// Computes the surface profile of particles (centres, radii) over
/// `[x0, x1]` with station width `dx` and `strips` strips across y in
/// `[y0, y1]`.
pub fn surface_profile(
    centres: &[[f64; 3]],
    radii: &[f64],
    (x0, x1): (f64, f64),
    dx: f64,
    (y0, y1): (f64, f64),
    strips: usize,
) -> SurfaceProfile {
    let n = (((x1 - x0) / dx).round() as usize).max(1);
    let strips = strips.max(1);
    let mut top = vec![vec![f64::NAN; strips]; n];
    for (c, r) in centres.iter().zip(radii) {
        if c[0] < x0 || c[0] >= x1 || c[1] < y0 || c[1] > y1 {
            continue;
        }
        let i = (((c[0] - x0) / dx) as usize).min(n - 1);
        let j = ((((c[1] - y0) / (y1 - y0)) * strips as f64) as usize).min(strips - 1);
        let t = c[2] + r;
        if top[i][j].is_nan() || t > top[i][j] {
            top[i][j] = t;
        }
    }
    let x = (0..n).map(|i| x0 + (i as f64 + 0.5) * dx).collect();
    let h = top
        .iter()
        .map(|row| {
            let v: Vec<f64> = row.iter().copied().filter(|t| !t.is_nan()).collect();
            if v.is_empty() {
                f64::NAN
            } else {
                v.iter().sum::<f64>() / v.len() as f64
            }
        })
        .collect();
    SurfaceProfile { x, h }
}

/// Whether the profile, walked from its peak at x ≤ `peak_before` as
/// [`crate::slope_angle`] walks it, ends (an empty station or the end of the
/// profile) before it ever drops below `low_fraction` of the peak: the
/// material ends in a vertical face, a block (standing or slid), not a heap.
pub fn ends_in_a_face(p: &SurfaceProfile, low_fraction: f64, peak_before: f64) -> bool {
    let Some((imax, hmax)) = first_peak(p, peak_before) else {
        return false;
    };
    for i in imax..p.x.len() {
        if p.h[i].is_nan() {
            return true;
        }
        if p.h[i] < low_fraction * hmax {
            return false;
        }
    }
    true
}

/// Whether the top of the soil is intact from the profile's peak at
/// x ≤ `x_end` up to `x_end` (the removed wall): no station in between
/// that holds soil is lower than `fraction` of the peak (an empty station
/// is a gap the grid sees no grain in, not a fallen top). A block that slid
/// forward keeps its top; one that slumped has lost it before the wall.
pub fn top_intact_to(p: &SurfaceProfile, fraction: f64, x_end: f64) -> bool {
    let inside = |i: &usize| p.x[*i] <= x_end;
    let Some((imax, hmax)) = first_peak(p, x_end) else {
        return false;
    };
    (imax..p.x.len()).filter(inside).all(|i| p.h[i].is_nan() || p.h[i] >= fraction * hmax)
}

/// The first of the highest stations at x ≤ `peak_before` holding soil
/// (its index and height; the floor and below count).
pub(crate) fn first_peak(p: &SurfaceProfile, peak_before: f64) -> Option<(usize, f64)> {
    let mut best: Option<(usize, f64)> = None;
    for (i, &h) in p.h.iter().enumerate() {
        if !h.is_nan() && p.x[i] <= peak_before && best.is_none_or(|(_, b)| h > b) {
            best = Some((i, h));
        }
    }
    best
}

/// Mean absolute change of the surface height between two profiles on the
/// same stations (m), over the stations that hold soil in either; a
/// station that filled or emptied counts its whole height. A single grain
/// hopping on the surface moves this mean by a fraction of its size, where
/// the largest change per station would see the whole grain.
pub fn mean_change(a: &SurfaceProfile, b: &SurfaceProfile) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for (ha, hb) in a.h.iter().zip(&b.h) {
        let d = match (ha.is_nan(), hb.is_nan()) {
            (true, true) => continue,
            (false, false) => (ha - hb).abs(),
            (false, true) => ha.abs(),
            (true, false) => hb.abs(),
        };
        sum += d;
        n += 1;
    }
    if n == 0 {
        0.0
    } else {
        sum / n as f64
    }
}
