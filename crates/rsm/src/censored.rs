//! Least squares for responses that saturate: the censored-normal (Tobit)
//! likelihood.
//!
//! An angle of repose reads 90° when the block stands; the true "angle" of
//! such a run is only known to be at least 90°. Fitting a polynomial through
//! the 90.00 values biases every coefficient towards the saturated level.
//! The censored model keeps the normal linear model `y* = Xβ + ε`,
//! `ε ~ N(0, σ²)`, and observes `y = y*` below the limit `c` and only
//! `y* ≥ c` at it, so a run at the limit contributes `P(y* ≥ c) =
//! Φ((xβ − c)/σ)` to the likelihood instead of a density.
//!
//! The maximum is found by Newton's method in Olsen's parametrisation
//! (γ = β/σ, h = 1/σ), in which the log-likelihood is globally concave, so
//! the iteration converges from the least-squares start whenever a maximum
//! exists. It does not when the censored runs are separable (a set of
//! coefficients puts every censored run above the limit and fits the rest
//! exactly); [`censored_fit`] then reports that the data cannot estimate
//! the model instead of returning huge coefficients. Standard errors come
//! from the observed information, mapped back to (β, σ) by the delta
//! method; tests of terms are likelihood-ratio tests.

use faer::linalg::solvers::{DenseSolveCore, Solve};
use faer::{Mat, Side};
use serde::{Deserialize, Serialize};
use statrs::distribution::{ChiSquared, ContinuousCDF, Normal};

use crate::error::RsmError;
use crate::fit::{check_inputs, fit};
use crate::model::Model;
use crate::reduction::worst_removable;

/// A censored-normal fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CensoredFit {
    /// The model.
    pub model: Model,
    /// The censoring limit: responses at or above it are censored.
    pub limit: f64,
    /// Which runs were censored.
    pub censored: Vec<bool>,
    /// Coefficients β, one per term.
    pub coefficients: Vec<f64>,
    /// Standard errors of β (observed information).
    pub std_errors: Vec<f64>,
    /// Wald z = β / SE.
    pub z_values: Vec<f64>,
    /// Two-sided normal p values of z.
    pub p_values: Vec<f64>,
    /// Error standard deviation σ.
    pub sigma: f64,
    /// Maximised log-likelihood.
    pub log_likelihood: f64,
    /// Newton iterations used.
    pub iterations: usize,
    /// The points.
    pub x: Vec<Vec<f64>>,
    /// The responses as given.
    pub y: Vec<f64>,
}

impl CensoredFit {
    /// The predicted latent (uncensored) response at `x`.
    pub fn predict(&self, x: &[f64]) -> f64 {
        self.model.predict(&self.coefficients, x)
    }

    /// Number of censored runs.
    pub fn censored_count(&self) -> usize {
        self.censored.iter().filter(|c| **c).count()
    }
}

/// One likelihood-ratio test of dropping a term.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LrTest {
    /// The term.
    pub term: String,
    /// 2·(ℓ_full − ℓ_without).
    pub statistic: f64,
    /// Upper tail of χ²(1).
    pub p_value: f64,
}

/// log Φ(a) and the inverse Mills ratio φ(a)/Φ(a), stable for large |a|.
fn log_cdf_and_mills(a: f64) -> (f64, f64) {
    if a < -30.0 {
        // Asymptotic series of the Mills ratio: Φ(a) ≈ φ(a)/|a| (1 − 1/a² + 3/a⁴).
        let s = 1.0 - 1.0 / (a * a) + 3.0 / a.powi(4);
        let log_phi = -0.5 * a * a - 0.5 * (2.0 * std::f64::consts::PI).ln();
        (log_phi - (-a).ln() + s.ln(), -a / s)
    } else {
        let n = Normal::standard();
        let cdf = n.cdf(a);
        let pdf = (-0.5 * a * a).exp() / (2.0 * std::f64::consts::PI).sqrt();
        (cdf.ln(), pdf / cdf)
    }
}

/// Log-likelihood, gradient and Hessian in Olsen's parameters θ = (γ, h).
fn olsen(xm: &Mat<f64>, y: &[f64], cens: &[bool], limit: f64, theta: &[f64]) -> (f64, Vec<f64>, Mat<f64>) {
    let (n, p) = (xm.nrows(), xm.ncols());
    let h = theta[p];
    let mut ll = 0.0;
    let mut g = vec![0.0; p + 1];
    let mut hess = Mat::<f64>::zeros(p + 1, p + 1);
    let half_log_2pi = 0.5 * (2.0 * std::f64::consts::PI).ln();
    for i in 0..n {
        let xg: f64 = (0..p).map(|j| xm[(i, j)] * theta[j]).sum();
        // d = ∂(index)/∂θ and the scalar first and second derivatives.
        let (d_last, first, second) = if cens[i] {
            let a = xg - h * limit;
            let (lc, lam) = log_cdf_and_mills(a);
            ll += lc;
            (-limit, lam, -lam * (a + lam))
        } else {
            let u = h * y[i] - xg;
            ll += h.ln() - 0.5 * u * u - half_log_2pi;
            g[p] += 1.0 / h;
            hess[(p, p)] -= 1.0 / (h * h);
            // ℓ = −s²/2 in the index s = xγ − h·y = −u: ℓ' = u, ℓ'' = −1.
            (-y[i], u, -1.0)
        };
        // Index s = xγ + d_last·h; ℓ depends on θ through s (plus log h).
        for j in 0..=p {
            let dj = if j < p { xm[(i, j)] } else { d_last };
            g[j] += first * dj;
            for l in 0..=p {
                let dl = if l < p { xm[(i, l)] } else { d_last };
                hess[(j, l)] += second * dj * dl;
            }
        }
    }
    (ll, g, hess)
}

/// Fits `model` by maximum likelihood with responses at or above `limit`
/// treated as right-censored.
///
/// Errors when fewer uncensored runs than terms remain, or when the
/// likelihood has no maximum (the censored runs are separable).
pub fn censored_fit(model: &Model, x: &[Vec<f64>], y: &[f64], limit: f64) -> Result<CensoredFit, RsmError> {
    check_inputs(model, x, y)?;
    let n = y.len();
    let p = model.len();
    let cens: Vec<bool> = y.iter().map(|v| *v >= limit).collect();
    let open = cens.iter().filter(|c| !**c).count();
    if open < p + 1 {
        return Err(RsmError::TooFewRuns { runs: open, terms: p + 1 });
    }
    let xm = Mat::<f64>::from_fn(n, p, |i, j| model.terms[j].eval(&x[i]));
    // Start: least squares on the uncensored runs.
    let xo: Vec<Vec<f64>> = (0..n).filter(|&i| !cens[i]).map(|i| x[i].clone()).collect();
    let yo: Vec<f64> = (0..n).filter(|&i| !cens[i]).map(|i| y[i]).collect();
    let start = fit(model, &xo, &yo)?;
    if !start.aliased.is_empty() {
        return Err(RsmError::Mismatch(format!(
            "the uncensored runs cannot separate the terms {}",
            start.aliased.join(", ")
        )));
    }
    let s0 = if start.df_residual > 0 { start.sigma2().sqrt() } else { 0.0 };
    let scale = y.iter().map(|v| v.abs()).fold(0.0, f64::max).max(1e-12);
    let s0 = if s0 > 1e-6 * scale { s0 } else { 0.05 * scale };
    let mut theta: Vec<f64> = start.coefficients.iter().map(|b| b / s0).collect();
    theta.push(1.0 / s0);
    let (mut ll, mut g, mut hess) = olsen(&xm, y, &cens, limit, &theta);
    let mut iterations = 0;
    let separable = || {
        RsmError::Mismatch(
            "the censored runs are separable: the likelihood has no maximum (the data cannot estimate \
             this model)"
                .into(),
        )
    };
    for it in 0..200 {
        iterations = it + 1;
        let neg = Mat::<f64>::from_fn(p + 1, p + 1, |i, j| -hess[(i, j)]);
        let llt = neg.llt(Side::Lower).map_err(|_| separable())?;
        let rhs = Mat::<f64>::from_fn(p + 1, 1, |i, _| g[i]);
        let step = llt.solve(&rhs);
        let mut t = 1.0;
        let mut improved = false;
        for _ in 0..60 {
            let cand: Vec<f64> = (0..=p).map(|i| theta[i] + t * step[(i, 0)]).collect();
            if cand[p] > 0.0 {
                let (l2, g2, h2) = olsen(&xm, y, &cens, limit, &cand);
                if l2.is_finite() && l2 >= ll - 1e-12 * ll.abs().max(1.0) {
                    theta = cand;
                    improved = l2 > ll;
                    ll = l2;
                    g = g2;
                    hess = h2;
                    break;
                }
            }
            t *= 0.5;
        }
        let gnorm = g.iter().map(|v| v * v).sum::<f64>().sqrt();
        if gnorm < 1e-9 * (1.0 + ll.abs()) || !improved {
            break;
        }
    }
    let h = theta[p];
    let sigma = 1.0 / h;
    if !(sigma.is_finite() && sigma > 1e-9 * scale) || theta.iter().any(|v| !v.is_finite()) {
        return Err(separable());
    }
    let neg = Mat::<f64>::from_fn(p + 1, p + 1, |i, j| -hess[(i, j)]);
    let cov_olsen = neg.llt(Side::Lower).map_err(|_| separable())?.inverse();
    // Delta method: β = γ/h, σ = 1/h.
    let jac = Mat::<f64>::from_fn(p + 1, p + 1, |i, j| {
        if i < p {
            if j == i {
                1.0 / h
            } else if j == p {
                -theta[i] / (h * h)
            } else {
                0.0
            }
        } else if j == p {
            -1.0 / (h * h)
        } else {
            0.0
        }
    });
    let cov = &jac * &cov_olsen * jac.transpose();
    let coefficients: Vec<f64> = (0..p).map(|j| theta[j] / h).collect();
    if coefficients.iter().any(|b| b.abs() > 1e6 * scale) {
        return Err(separable());
    }
    let std_errors: Vec<f64> = (0..p).map(|j| cov[(j, j)].max(0.0).sqrt()).collect();
    let z_values: Vec<f64> = coefficients.iter().zip(&std_errors).map(|(b, s)| b / s).collect();
    let normal = Normal::standard();
    let p_values = z_values.iter().map(|z| 2.0 * normal.sf(z.abs())).collect();
    Ok(CensoredFit {
        model: model.clone(),
        limit,
        censored: cens,
        coefficients,
        std_errors,
        z_values,
        p_values,
        sigma,
        log_likelihood: ll,
        iterations,
        x: x.to_vec(),
        y: y.to_vec(),
    })
}

/// Likelihood-ratio test of each non-intercept term of a censored fit
/// (refit without it), type III in spirit.
pub fn lr_tests(f: &CensoredFit) -> Result<Vec<LrTest>, RsmError> {
    let chi = ChiSquared::new(1.0).map_err(|e| RsmError::Mismatch(e.to_string()))?;
    let mut out = Vec::new();
    for (j, t) in f.model.terms.iter().enumerate() {
        if t.is_intercept() {
            continue;
        }
        let reduced = censored_fit(&f.model.without(j), &f.x, &f.y, f.limit)?;
        let stat = (2.0 * (f.log_likelihood - reduced.log_likelihood)).max(0.0);
        out.push(LrTest { term: t.name(), statistic: stat, p_value: chi.sf(stat) });
    }
    Ok(out)
}

/// Backward elimination of a censored fit by likelihood-ratio p value,
/// keeping the model hierarchical (a term stays while a higher-order term
/// containing it remains). Returns the reduced fit and the removed terms.
pub fn censored_backward_eliminate(
    model: &Model,
    x: &[Vec<f64>],
    y: &[f64],
    limit: f64,
    alpha_out: f64,
) -> Result<(CensoredFit, Vec<(String, f64)>), RsmError> {
    let mut m = model.clone();
    let mut removed = Vec::new();
    loop {
        let f = censored_fit(&m, x, y, limit)?;
        let tests = lr_tests(&f)?;
        let p_of = |name: &str| tests.iter().find(|r| r.term == name).map(|r| r.p_value).unwrap_or(f64::NAN);
        match worst_removable(&m, p_of, alpha_out) {
            Some((j, p)) => {
                removed.push((m.terms[j].name(), p));
                m = m.without(j);
            }
            None => return Ok((f, removed)),
        }
    }
}
