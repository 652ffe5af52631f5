//! Least squares by QR with column pivoting (faer), with a rank report.

use faer::Mat;
use serde::{Deserialize, Serialize};

use crate::dist::t_pvalue;
use crate::error::RsmError;
use crate::model::Model;

/// Relative tolerance on |R_jj| below which a column counts as aliased.
pub const RANK_TOLERANCE: f64 = 1e-9;

/// A fitted model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Fit {
    /// The model.
    pub model: Model,
    /// Coefficients, one per term; NaN for an aliased term.
    pub coefficients: Vec<f64>,
    /// Standard errors (NaN when aliased or without residual df).
    pub std_errors: Vec<f64>,
    /// t statistics.
    pub t_values: Vec<f64>,
    /// Two-sided p values.
    pub p_values: Vec<f64>,
    /// Rank of the model matrix.
    pub rank: usize,
    /// Names of terms that are linear combinations of earlier-pivoted ones.
    pub aliased: Vec<String>,
    /// Fitted values.
    pub fitted: Vec<f64>,
    /// Residuals y − ŷ.
    pub residuals: Vec<f64>,
    /// Diagonal of the hat matrix.
    pub leverage: Vec<f64>,
    /// Residual sum of squares.
    pub sse: f64,
    /// Residual degrees of freedom n − rank.
    pub df_residual: usize,
    /// The responses.
    pub y: Vec<f64>,
    /// The points (in the units the model was fitted in).
    pub x: Vec<Vec<f64>>,
}

impl Fit {
    /// Residual mean square σ̂² (NaN without residual df).
    pub fn sigma2(&self) -> f64 {
        if self.df_residual == 0 {
            f64::NAN
        } else {
            self.sse / self.df_residual as f64
        }
    }

    /// Prediction at a point.
    pub fn predict(&self, x: &[f64]) -> f64 {
        self.model.predict(&self.coefficients, x)
    }

    /// Number of runs.
    pub fn n(&self) -> usize {
        self.y.len()
    }
}

/// Checks the responses and sizes.
pub(crate) fn check_inputs(model: &Model, x: &[Vec<f64>], y: &[f64]) -> Result<(), RsmError> {
    if x.len() != y.len() {
        return Err(RsmError::Mismatch(format!("{} points but {} responses", x.len(), y.len())));
    }
    if let Some(p) = x.iter().position(|r| r.len() != model.k) {
        return Err(RsmError::Mismatch(format!(
            "point {p} has {} values for {} factors",
            x[p].len(),
            model.k
        )));
    }
    if let Some((i, v)) = y.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(RsmError::BadResponse { index: i, value: *v });
    }
    if x.iter().flatten().any(|v| !v.is_finite()) {
        return Err(RsmError::Mismatch("a factor setting is not finite".into()));
    }
    if y.len() < model.len() {
        return Err(RsmError::TooFewRuns { runs: y.len(), terms: model.len() });
    }
    Ok(())
}

/// Fits `model` to responses `y` at points `x` by least squares.
///
/// QR with column pivoting finds the rank; columns whose pivot falls below
/// [`RANK_TOLERANCE`] relative to the largest are aliased: their
/// coefficient is NaN and their names are listed in [`Fit::aliased`], as
/// Design-Expert does. The estimable part is solved by the triangular
/// factor.
pub fn fit(model: &Model, x: &[Vec<f64>], y: &[f64]) -> Result<Fit, RsmError> {
    check_inputs(model, x, y)?;
    let n = y.len();
    let p = model.len();
    let xm = Mat::<f64>::from_fn(n, p, |i, j| model.terms[j].eval(&x[i]));
    let qr = xm.col_piv_qr();
    let r = qr.thin_R();
    let (fwd, _) = qr.P().arrays();
    let r00 = r[(0, 0)].abs();
    let mut rank = 0;
    while rank < p.min(n) && r[(rank, rank)].abs() > RANK_TOLERANCE * r00.max(f64::MIN_POSITIVE) {
        rank += 1;
    }
    let q = qr.compute_thin_Q();
    // Q₁ᵀ y and back substitution R₁₁ β = Q₁ᵀ y.
    let qty: Vec<f64> = (0..rank).map(|j| (0..n).map(|i| q[(i, j)] * y[i]).sum()).collect();
    let mut beta_piv = vec![0.0; rank];
    for j in (0..rank).rev() {
        let mut s = qty[j];
        for l in j + 1..rank {
            s -= r[(j, l)] * beta_piv[l];
        }
        beta_piv[j] = s / r[(j, j)];
    }
    // R₁₁⁻¹ for the covariance (XᵀX)⁻¹ = R⁻¹R⁻ᵀ of the estimable columns.
    let mut rinv = vec![vec![0.0; rank]; rank];
    for c in 0..rank {
        for j in (0..=c).rev() {
            let mut s = if j == c { 1.0 } else { 0.0 };
            for l in j + 1..=c {
                s -= r[(j, l)] * rinv[l][c];
            }
            rinv[j][c] = s / r[(j, j)];
        }
    }
    let mut coefficients = vec![f64::NAN; p];
    let mut var_unscaled = vec![f64::NAN; p];
    for (pos, &orig) in fwd.iter().enumerate().take(rank) {
        coefficients[orig] = beta_piv[pos];
        var_unscaled[orig] = (pos..rank).map(|c| rinv[pos][c] * rinv[pos][c]).sum();
    }
    let mut aliased: Vec<usize> = fwd.iter().skip(rank).copied().collect();
    aliased.sort_unstable();
    let fitted: Vec<f64> = x.iter().map(|xi| model.predict(&coefficients, xi)).collect();
    let residuals: Vec<f64> = y.iter().zip(&fitted).map(|(a, b)| a - b).collect();
    let sse: f64 = residuals.iter().map(|e| e * e).sum();
    let leverage: Vec<f64> = (0..n).map(|i| (0..rank).map(|j| q[(i, j)] * q[(i, j)]).sum()).collect();
    let df_residual = n - rank;
    let s2 = if df_residual > 0 { sse / df_residual as f64 } else { f64::NAN };
    let std_errors: Vec<f64> = var_unscaled.iter().map(|v| (v * s2).sqrt()).collect();
    let t_values: Vec<f64> = coefficients.iter().zip(&std_errors).map(|(b, s)| b / s).collect();
    let p_values: Vec<f64> = t_values.iter().map(|t| t_pvalue(*t, df_residual as f64)).collect();
    Ok(Fit {
        model: model.clone(),
        coefficients,
        std_errors,
        t_values,
        p_values,
        rank,
        aliased: aliased.iter().map(|&j| model.terms[j].name()).collect(),
        fitted,
        residuals,
        leverage,
        sse,
        df_residual,
        y: y.to_vec(),
        x: x.to_vec(),
    })
}
