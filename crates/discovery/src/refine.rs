//! Smoothing the end of a fit on a chaotic simulator: Gauss-Newton steps
//! on a local quadratic response surface of the whitened residuals, fitted
//! by least squares to a designed set of points around the estimate.
//!
//! Why: an engine run is chaotic, so the simulated mean at each parameter
//! point carries its own seed-to-seed scatter and χ² is rugged on the
//! scale of a standard error. Levenberg-Marquardt accepts a step only when
//! χ² falls, so it ends on the luckiest point it saw, which is biased (the
//! engine runs of `docs/guides/discover.md` ended short of the minimum, with the
//! truth fitting the data better than the fit). A regression over many
//! points averages the scatter out of both the residuals at the centre
//! and their slopes, and its Gauss-Newton step is taken whether or not the
//! simulated χ² at the new point happens to be lower: no winner's curse.
//!
//! Design around the centre c (parameters scaled to [0, 1]), radius r_k =
//! max(2 se_k, `radius`), at most 0.25, per parameter: the centre; each parameter alone at ±r_k and ±2r_k; for two
//! or three parameters, the 2^p corners at ±r_k. Each residual is fitted
//! with a constant, linear and pure quadratic terms (and the pair products
//! where the corners are there), so a residual that is quadratic in the
//! parameters is reproduced exactly and a deterministic simulator
//! converges to its own least-squares solution. The step d = −(BᵀB)⁻¹Bᵀa
//! (a the residuals and B their slopes at c, from the surface) is limited
//! to 4 r_k per parameter and to the range. The radius must be wide
//! against the scatter: slopes fitted over a narrow design are as noisy as
//! finite differences (on the engine's `test` heap and oedometer, a design
//! 4 % of the range wide walked a fitted plasticity from 0.28 to 0.53,
//! past the truth 0.4; at 10 % it stayed at 0.29 with an interval that held
//! the truth: `docs/guides/discover.md`). Rounds stop when every |d_k| is
//! below r_k/4 or after `rounds`; the estimate is then c + d.

use nalgebra::{DMatrix, DVector};

use crate::error::DiscoveryError;

/// One design point's whitened residuals (None: some observation could not
/// be measured there).
pub(crate) type Residuals = Option<DVector<f64>>;

/// Simulates design points (the round number for progress output) and
/// returns their whitened residuals.
pub(crate) type Eval<'a> = dyn FnMut(&[Vec<f64>], usize) -> Result<Vec<Residuals>, DiscoveryError> + 'a;

/// The outcome: the estimate, the slopes of the residuals at the last
/// centre (per unit of the scaled parameters), and the points simulated.
pub(crate) struct Refined {
    pub u: Vec<f64>,
    pub jacobian: DMatrix<f64>,
    pub points: usize,
}

/// The design around `c` with radii `r`, clamped to [0, 1]; the centre
/// first, duplicates (from clamping) left out.
fn design(c: &[f64], r: &[f64]) -> Vec<Vec<f64>> {
    let p = c.len();
    let mut pts = vec![c.to_vec()];
    for k in 0..p {
        for m in [-2.0, -1.0, 1.0, 2.0] {
            let mut v = c.to_vec();
            v[k] = (c[k] + m * r[k]).clamp(0.0, 1.0);
            pts.push(v);
        }
    }
    if (2..=3).contains(&p) {
        for mask in 0..(1usize << p) {
            let v: Vec<f64> = (0..p)
                .map(|k| (c[k] + if mask >> k & 1 == 1 { r[k] } else { -r[k] }).clamp(0.0, 1.0))
                .collect();
            pts.push(v);
        }
    }
    let mut out: Vec<Vec<f64>> = Vec::with_capacity(pts.len());
    for v in pts {
        if !out.contains(&v) {
            out.push(v);
        }
    }
    out
}

/// The regression terms of a point offset `d` from the centre: 1, d_k,
/// d_k², and d_a·d_b when `pairs`.
fn terms(d: &[f64], pairs: bool) -> Vec<f64> {
    let mut t = vec![1.0];
    t.extend_from_slice(d);
    t.extend(d.iter().map(|x| x * x));
    if pairs {
        for a in 0..d.len() {
            for b in (a + 1)..d.len() {
                t.push(d[a] * d[b]);
            }
        }
    }
    t
}

/// Fits the surface to the design's residuals: the residuals `a` and their
/// slopes `B` at the centre; None when too few points could be measured.
fn surface(c: &[f64], pts: &[Vec<f64>], z: &[Residuals]) -> Option<(DVector<f64>, DMatrix<f64>)> {
    let p = c.len();
    let pairs = (2..=3).contains(&p);
    let rows: Vec<(Vec<f64>, &DVector<f64>)> = pts
        .iter()
        .zip(z)
        .filter_map(|(v, z)| {
            let d: Vec<f64> = v.iter().zip(c).map(|(a, b)| a - b).collect();
            z.as_ref().map(|z| (terms(&d, pairs), z))
        })
        .collect();
    let nt = rows.first()?.0.len();
    if rows.len() < nt {
        return None;
    }
    let m = rows[0].1.len();
    let x = DMatrix::from_fn(rows.len(), nt, |i, j| rows[i].0[j]);
    let y = DMatrix::from_fn(rows.len(), m, |i, j| rows[i].1[j]);
    // Least squares through the SVD: a clamped design can leave a
    // quadratic term without support; its coefficient is then dropped.
    let coef = x.svd(true, true).solve(&y, 1e-10).ok()?;
    let a = DVector::from_fn(m, |i, _| coef[(0, i)]);
    let b = DMatrix::from_fn(m, p, |i, k| coef[(1 + k, i)]);
    Some((a, b))
}

/// Refines `u` (scaled) for at most `rounds` rounds. `eval` simulates
/// points and returns their whitened residuals; `se` are the linearised
/// standard errors (scaled), `radius` the least design radius (scaled).
pub(crate) fn refine(
    u: &[f64],
    se: &[f64],
    radius: f64,
    rounds: usize,
    eval: &mut Eval<'_>,
) -> Result<Option<Refined>, DiscoveryError> {
    let p = u.len();
    let r: Vec<f64> = se.iter().map(|s| (2.0 * s).max(radius).min(0.25)).collect();
    let mut c = u.to_vec();
    let mut points = 0;
    let mut last = None;
    for round in 0..rounds {
        let pts = design(&c, &r);
        let z = eval(&pts, round + 1)?;
        points += pts.len();
        let Some((a, b)) = surface(&c, &pts, &z) else { break };
        let btb = b.transpose() * &b;
        let Some(d) = btb
            .clone()
            .pseudo_inverse(1e-12 * btb.norm().max(1e-300))
            .ok()
            .map(|inv| -(inv * b.transpose() * &a))
        else {
            break;
        };
        let next: Vec<f64> =
            (0..p).map(|k| (c[k] + d[k].clamp(-4.0 * r[k], 4.0 * r[k])).clamp(0.0, 1.0)).collect();
        let small = (0..p).all(|k| (next[k] - c[k]).abs() < 0.25 * r[k]);
        last = Some(Refined { u: next.clone(), jacobian: b, points });
        if small {
            break;
        }
        c = next;
    }
    if let Some(l) = &mut last {
        l.points = points;
    }
    Ok(last)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A residual vector quadratic in two parameters, minimal at (0.3, 0.6):
    /// the surface reproduces it exactly and the rounds land on the minimum.
    #[test]
    fn quadratic_residuals_converge_to_their_minimum() {
        let f = |v: &[f64]| {
            let (x, y) = (v[0] - 0.3, v[1] - 0.6);
            DVector::from_vec(vec![x + 0.5 * x * x, 2.0 * y - x * y, x + y + y * y])
        };
        let mut eval = |pts: &[Vec<f64>], _: usize| Ok(pts.iter().map(|v| Some(f(v))).collect());
        let r = refine(&[0.5, 0.4], &[0.02, 0.02], 0.04, 10, &mut eval).unwrap().unwrap();
        assert!((r.u[0] - 0.3).abs() < 1e-3 && (r.u[1] - 0.6).abs() < 1e-3, "{:?}", r.u);
        // Slopes at the last centre: ∂z/∂x = (1 + x, −y, 1), ∂z/∂y = (0, 2 − x, 1 + 2y).
        assert!((r.jacobian[(1, 1)] - 2.0).abs() < 0.05, "{}", r.jacobian);
    }

    /// Noise on every point: the estimates are unbiased, and they scatter
    /// less than one point's own noise would place the minimum
    /// (0.3/√(20² + 10²) = 0.0134 in the parameter): the regression averages.
    #[test]
    fn scatter_is_averaged_out() {
        let n = 200;
        let estimates: Vec<f64> = (0..n)
            .map(|seed| {
                let mut rng = seeded_rng::Rng::new(seed);
                let mut eval = |pts: &[Vec<f64>], _: usize| {
                    Ok(pts
                        .iter()
                        .map(|v| {
                            let x = v[0] - 0.5;
                            Some(DVector::from_vec(vec![
                                20.0 * x + 0.3 * rng.normal(),
                                -10.0 * x + 0.3 * rng.normal(),
                            ]))
                        })
                        .collect())
                };
                refine(&[0.55], &[0.005], 0.04, 6, &mut eval).unwrap().unwrap().u[0]
            })
            .collect();
        let mean = estimates.iter().sum::<f64>() / n as f64;
        let sd = (estimates.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
        let one_point = 0.3 / 500f64.sqrt();
        assert!(sd < 0.8 * one_point, "sd {sd:.4} against one point's {one_point:.4}");
        assert!((mean - 0.5).abs() < 3.0 * sd / (n as f64).sqrt(), "bias: mean {mean:.4}, sd {sd:.4}");
    }
}
