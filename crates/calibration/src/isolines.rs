//! Isolines of a field sampled on a regular grid (marching squares), and
//! "nice" contour levels, for the response-surface contour plots.
//!
//! The field is given at the grid's nodes, `values[i][j]` at node (i, j);
//! a segment's ends are in node coordinates (fractional i, j), each on a
//! cell edge where the field crosses the level, by linear interpolation
//! along that edge. A saddle cell (all four edges crossed) joins its
//! crossings around the cell in order, so no segment crosses another.

/// A segment of an isoline, in node coordinates.
pub type Segment = ((f64, f64), (f64, f64));

/// The segments where the field equals `level`.
pub fn isoline(values: &[Vec<f64>], level: f64) -> Vec<Segment> {
    let mut out = Vec::new();
    let ni = values.len();
    if ni < 2 {
        return out;
    }
    let nj = values[0].len();
    for i in 0..ni - 1 {
        for j in 0..nj.saturating_sub(1) {
            // Corners counter-clockwise: (i,j), (i+1,j), (i+1,j+1), (i,j+1).
            let c = [
                ((i as f64, j as f64), values[i][j]),
                (((i + 1) as f64, j as f64), values[i + 1][j]),
                (((i + 1) as f64, (j + 1) as f64), values[i + 1][j + 1]),
                ((i as f64, (j + 1) as f64), values[i][j + 1]),
            ];
            if c.iter().any(|(_, v)| !v.is_finite()) {
                continue;
            }
            let mut crossings = Vec::with_capacity(4);
            for e in 0..4 {
                let (p, a) = c[e];
                let (q, b) = c[(e + 1) % 4];
                if (a < level) != (b < level) {
                    let t = (level - a) / (b - a);
                    crossings.push((p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1)));
                }
            }
            for pair in crossings.chunks(2) {
                if let [a, b] = pair {
                    out.push((*a, *b));
                }
            }
        }
    }
    out
}

/// Contour levels over [lo, hi]: multiples of a step of 1, 2 or 5 times a
/// power of ten chosen so that there are about `about` of them.
pub fn nice_levels(lo: f64, hi: f64, about: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo || about == 0 {
        return Vec::new();
    }
    let raw = (hi - lo) / about as f64;
    let e = raw.log10().floor() as i32;
    let p = 10f64.powi(e);
    let m = [1.0, 2.0, 5.0, 10.0].into_iter().find(|m| m * p >= raw).unwrap_or(10.0);
    let step = m * p;
    // k·m·10^e, divided by 10^−e when e < 0 so that 0.3 reads 0.3 (an
    // integer over a power of ten rounds once), not 3 × 0.1.
    let level = |k: i64| if e < 0 { (k as f64 * m) / 10f64.powi(-e) } else { k as f64 * step };
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(level).filter(|v| *v > lo && *v < hi).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A plane v = i + 0.5 j: the isoline at 2 runs from (2, 0) to (1, 2)
    /// through the cells it crosses, every end exactly on the line.
    #[test]
    fn a_plane_gives_straight_isolines_through_the_level() {
        let values: Vec<Vec<f64>> =
            (0..4).map(|i| (0..3).map(|j| i as f64 + 0.5 * j as f64).collect()).collect();
        let segs = isoline(&values, 2.0);
        assert!(!segs.is_empty());
        for (a, b) in &segs {
            for p in [a, b] {
                assert!((p.0 + 0.5 * p.1 - 2.0).abs() < 1e-12, "{p:?}");
            }
        }
        // It spans the grid from j = 0 to j = 2.
        let js: Vec<f64> = segs.iter().flat_map(|(a, b)| [a.1, b.1]).collect();
        assert!(js.contains(&0.0) && js.contains(&2.0), "{segs:?}");
        // A level outside the field has no isoline.
        assert!(isoline(&values, 10.0).is_empty());
    }

    /// A saddle cell yields two segments that do not cross.
    #[test]
    fn a_saddle_cell_gives_two_segments() {
        let values = vec![vec![1.0, 0.0], vec![0.0, 1.0]];
        let segs = isoline(&values, 0.5);
        assert_eq!(segs.len(), 2, "{segs:?}");
    }

    #[test]
    fn levels_are_round_and_inside() {
        assert_eq!(nice_levels(21.3, 48.9, 6), vec![25.0, 30.0, 35.0, 40.0, 45.0]);
        assert_eq!(nice_levels(0.12, 0.58, 5), vec![0.2, 0.3, 0.4, 0.5]);
        assert!(nice_levels(5.0, 5.0, 6).is_empty());
    }
}
