//! Optimisation of a fitted surface inside the design region: hit a target
//! by desirability, list the distinct settings that do, and the canonical
//! analysis of a quadratic.

use serde::{Deserialize, Serialize};

use crate::error::RsmError;
use crate::fit::Fit;

/// Derringer-Suich desirability of hitting `target` within `[low, high]`:
/// 1 at the target, falling linearly to 0 at either bound.
pub fn target_desirability(y: f64, low: f64, target: f64, high: f64) -> f64 {
    if !(y.is_finite()) || y < low || y > high {
        0.0
    } else if y <= target {
        if target == low {
            1.0
        } else {
            (y - low) / (target - low)
        }
    } else if high == target {
        1.0
    } else {
        (high - y) / (high - target)
    }
}

/// One setting that hits the target.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Solution {
    /// Coded settings, inside [−1, 1]^k.
    pub x: Vec<f64>,
    /// Predicted response.
    pub predicted: f64,
    /// Desirability.
    pub desirability: f64,
    /// Distance from the design centre (coded).
    pub distance_from_center: f64,
}

/// Nelder-Mead on the box [−1, 1]^k (points clamped into it).
fn nelder_mead(f: &dyn Fn(&[f64]) -> f64, x0: &[f64], scale: f64, iters: usize) -> Vec<f64> {
    let k = x0.len();
    let clamp = |v: &mut Vec<f64>| v.iter_mut().for_each(|c| *c = c.clamp(-1.0, 1.0));
    let mut simplex: Vec<Vec<f64>> = vec![x0.to_vec()];
    for i in 0..k {
        let mut p = x0.to_vec();
        p[i] += if p[i] > 0.0 { -scale } else { scale };
        clamp(&mut p);
        simplex.push(p);
    }
    let mut vals: Vec<f64> = simplex.iter().map(|p| f(p)).collect();
    for _ in 0..iters {
        let mut idx: Vec<usize> = (0..=k).collect();
        idx.sort_by(|&a, &b| vals[a].total_cmp(&vals[b]));
        simplex = idx.iter().map(|&i| simplex[i].clone()).collect();
        vals = idx.iter().map(|&i| vals[i]).collect();
        if (vals[k] - vals[0]).abs() < 1e-16 {
            break;
        }
        let centroid: Vec<f64> =
            (0..k).map(|d| simplex[..k].iter().map(|p| p[d]).sum::<f64>() / k as f64).collect();
        let along = |t: f64| {
            let mut p: Vec<f64> = (0..k).map(|d| centroid[d] + t * (simplex[k][d] - centroid[d])).collect();
            clamp(&mut p);
            p
        };
        let r = along(-1.0);
        let fr = f(&r);
        if fr < vals[0] {
            let e = along(-2.0);
            let fe = f(&e);
            if fe < fr {
                simplex[k] = e;
                vals[k] = fe;
            } else {
                simplex[k] = r;
                vals[k] = fr;
            }
        } else if fr < vals[k - 1] {
            simplex[k] = r;
            vals[k] = fr;
        } else {
            let c = along(if fr < vals[k] { -0.5 } else { 0.5 });
            let fc = f(&c);
            if fc < vals[k].min(fr) {
                simplex[k] = c;
                vals[k] = fc;
            } else {
                for i in 1..=k {
                    let p: Vec<f64> =
                        (0..k).map(|d| simplex[0][d] + 0.5 * (simplex[i][d] - simplex[0][d])).collect();
                    vals[i] = f(&p);
                    simplex[i] = p;
                }
            }
        }
    }
    let best = (0..=k).min_by(|&a, &b| vals[a].total_cmp(&vals[b])).unwrap_or(0);
    simplex[best].clone()
}

/// Radical-inverse (Halton) start points in [−1, 1]^k, deterministic.
fn halton(i: usize, k: usize) -> Vec<f64> {
    const PRIMES: [usize; 12] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37];
    (0..k)
        .map(|d| {
            let b = PRIMES[d % PRIMES.len()];
            let (mut f, mut r, mut n) = (1.0, 0.0, i + 1);
            while n > 0 {
                f /= b as f64;
                r += f * (n % b) as f64;
                n /= b;
            }
            2.0 * r - 1.0
        })
        .collect()
}

/// Settings in the coded box [−1, 1]^k whose prediction hits `target`
/// (desirability over `[low, high]`), distinct by at least `min_separation`
/// (coded distance), nearest to the design centre first.
///
/// Each start minimises `(ŷ − target)²` plus a small pull towards the centre
/// (so that, on the level set of solutions, it finds the point nearest the
/// centre from its side), then polishes along the gradient to hit the
/// target exactly where it can. Returns an empty list when the target lies
/// outside what the surface reaches in the box.
pub fn hit_target(
    f: &Fit,
    target: f64,
    low: f64,
    high: f64,
    starts: usize,
    min_separation: f64,
) -> Result<Vec<Solution>, RsmError> {
    hit_target_with(&|x| f.predict(x), f.model.k, target, low, high, starts, min_separation)
}

/// [`hit_target`] for any surface `predict` over the coded box [−1, 1]^k
/// (a censored fit's latent prediction, for instance).
pub fn hit_target_with(
    predict: &dyn Fn(&[f64]) -> f64,
    k: usize,
    target: f64,
    low: f64,
    high: f64,
    starts: usize,
    min_separation: f64,
) -> Result<Vec<Solution>, RsmError> {
    if !(low <= target && target <= high) {
        return Err(RsmError::Mismatch(format!("target {target} outside [{low}, {high}]")));
    }
    let scale = (high - low).max(1e-12);
    let objective = |x: &[f64]| {
        let e = (predict(x) - target) / scale;
        e * e + 1e-6 * x.iter().map(|v| v * v).sum::<f64>()
    };
    let mut found: Vec<Solution> = Vec::new();
    for s in 0..starts.max(1) {
        let x0 = if s == 0 { vec![0.0; k] } else { halton(s, k) };
        let mut x = nelder_mead(&objective, &x0, 0.25, 400 * k);
        // Polish: Newton steps along the gradient of ŷ.
        for _ in 0..20 {
            let y = predict(&x);
            let r = y - target;
            if r.abs() < 1e-10 * scale {
                break;
            }
            let g: Vec<f64> = (0..k)
                .map(|d| {
                    let mut a = x.clone();
                    let mut b = x.clone();
                    a[d] += 1e-6;
                    b[d] -= 1e-6;
                    (predict(&a) - predict(&b)) / 2e-6
                })
                .collect();
            let g2: f64 = g.iter().map(|v| v * v).sum();
            if g2 == 0.0 {
                break;
            }
            for d in 0..k {
                x[d] = (x[d] - r * g[d] / g2).clamp(-1.0, 1.0);
            }
        }
        let y = predict(&x);
        let d = target_desirability(y, low, target, high);
        if (y - target).abs() > 1e-6 * scale {
            continue;
        }
        let dist = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        if found
            .iter()
            .all(|o| o.x.iter().zip(&x).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt() >= min_separation)
        {
            found.push(Solution { x, predicted: y, desirability: d, distance_from_center: dist });
        }
    }
    found.sort_by(|a, b| a.distance_from_center.total_cmp(&b.distance_from_center));
    Ok(found)
}

/// Canonical analysis of a quadratic surface `b0 + bᵀx + xᵀBx`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Canonical {
    /// Stationary point (coded), `−½B⁻¹b`; `None` if B is singular.
    pub stationary_point: Option<Vec<f64>>,
    /// Predicted response there.
    pub stationary_response: Option<f64>,
    /// Eigenvalues of B, ascending.
    pub eigenvalues: Vec<f64>,
    /// "maximum", "minimum", "saddle" or "ridge".
    pub kind: String,
}

/// Symmetric eigenvalues by cyclic Jacobi rotations.
fn symmetric_eigenvalues(mut a: Vec<Vec<f64>>) -> Vec<f64> {
    let n = a.len();
    for _ in 0..100 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a[i][j] * a[i][j])
            .sum();
        if off < 1e-30 {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                if a[p][q].abs() < 1e-300 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for r in 0..n {
                    let (arp, arq) = (a[r][p], a[r][q]);
                    a[r][p] = c * arp - s * arq;
                    a[r][q] = s * arp + c * arq;
                }
                for r in 0..n {
                    let (apr, aqr) = (a[p][r], a[q][r]);
                    a[p][r] = c * apr - s * aqr;
                    a[q][r] = s * apr + c * aqr;
                }
            }
        }
    }
    let mut e: Vec<f64> = (0..n).map(|i| a[i][i]).collect();
    e.sort_by(f64::total_cmp);
    e
}

/// Canonical analysis of the second-order part of a fit (its terms of
/// degree ≤ 2; higher-order terms are ignored and reported by the caller).
pub fn canonical(f: &Fit) -> Canonical {
    let k = f.model.k;
    let mut b = vec![0.0; k];
    let mut bb = vec![vec![0.0; k]; k];
    for (t, &c) in f.model.terms.iter().zip(&f.coefficients) {
        if c.is_nan() || t.degree() == 0 || t.degree() > 2 {
            continue;
        }
        let nz: Vec<usize> = (0..k).filter(|&i| t.powers[i] > 0).collect();
        match (t.degree(), nz.as_slice()) {
            (1, [i]) => b[*i] += c,
            (2, [i]) => bb[*i][*i] += c,
            (2, [i, j]) => {
                bb[*i][*j] += 0.5 * c;
                bb[*j][*i] += 0.5 * c;
            }
            _ => {}
        }
    }
    let eig = symmetric_eigenvalues(bb.clone());
    // Solve 2B x = −b by Gaussian elimination with partial pivoting.
    let mut m: Vec<Vec<f64>> = (0..k)
        .map(|i| {
            let mut r: Vec<f64> = bb[i].iter().map(|v| 2.0 * v).collect();
            r.push(-b[i]);
            r
        })
        .collect();
    let mut singular = false;
    for col in 0..k {
        let piv = (col..k).max_by(|&a, &c| m[a][col].abs().total_cmp(&m[c][col].abs())).unwrap_or(col);
        if m[piv][col].abs() < 1e-12 * eig.iter().fold(0.0f64, |a, e| a.max(e.abs())).max(1e-300) {
            singular = true;
            break;
        }
        m.swap(col, piv);
        for r in 0..k {
            if r != col {
                let fct = m[r][col] / m[col][col];
                for c in col..=k {
                    m[r][c] -= fct * m[col][c];
                }
            }
        }
    }
    let xs = (!singular).then(|| (0..k).map(|i| m[i][k] / m[i][i]).collect::<Vec<f64>>());
    let scale = eig.iter().fold(0.0f64, |a, e| a.max(e.abs()));
    let kind = if eig.iter().any(|e| e.abs() < 1e-8 * scale.max(1e-300)) {
        "ridge"
    } else if eig.iter().all(|e| *e < 0.0) {
        "maximum"
    } else if eig.iter().all(|e| *e > 0.0) {
        "minimum"
    } else {
        "saddle"
    };
    Canonical {
        stationary_response: xs.as_ref().map(|x| f.predict(x)),
        stationary_point: xs,
        eigenvalues: eig,
        kind: kind.into(),
    }
}
