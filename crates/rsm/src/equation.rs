//! The fitted equation in actual units, expanded from the coded one.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::error::RsmError;
use crate::fit::Fit;
use crate::term::Term;

/// A coded factor's map: `x = (a − center)/half_range`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Coding {
    /// Actual value at coded 0.
    pub center: f64,
    /// Actual units per coded unit.
    pub half_range: f64,
}

impl Coding {
    /// From low and high actual levels.
    pub fn from_range(name: &str, low: f64, high: f64) -> Result<Self, RsmError> {
        if !(low.is_finite() && high.is_finite() && low < high) {
            return Err(RsmError::BadRange { name: name.into(), low, high });
        }
        Ok(Self { center: 0.5 * (low + high), half_range: 0.5 * (high - low) })
    }
}

fn binomial(n: u8, k: u8) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

/// Expands a fit made in coded units into monomials of the actual values:
/// each `Π ((a_i − c_i)/h_i)^{p_i}` by the binomial theorem. Returns the
/// terms in ascending order with their actual-unit coefficients.
pub fn actual_equation(f: &Fit, coding: &[Coding]) -> Result<Vec<(Term, f64)>, RsmError> {
    let k = f.model.k;
    if coding.len() != k {
        return Err(RsmError::Mismatch(format!("{} codings for {k} factors", coding.len())));
    }
    let mut acc: BTreeMap<Vec<u8>, f64> = BTreeMap::new();
    for (t, &b) in f.model.terms.iter().zip(&f.coefficients) {
        if b.is_nan() {
            continue;
        }
        // Start with the constant b and multiply in each factor's expansion.
        let mut parts: Vec<(Vec<u8>, f64)> = vec![(vec![0; k], b)];
        for (i, &p) in t.powers.iter().enumerate() {
            if p == 0 {
                continue;
            }
            let c = coding[i];
            let mut next = Vec::new();
            for (pw, coef) in &parts {
                for q in 0..=p {
                    let mut w = pw.clone();
                    w[i] += q;
                    let v = coef * binomial(p, q) * (-c.center).powi((p - q) as i32)
                        / c.half_range.powi(p as i32);
                    next.push((w, v));
                }
            }
            parts = next;
        }
        for (w, v) in parts {
            *acc.entry(w).or_insert(0.0) += v;
        }
    }
    let mut out: Vec<(Term, f64)> = acc.into_iter().map(|(p, v)| (Term { powers: p }, v)).collect();
    out.sort_by_key(|(t, _)| (t.degree(), std::cmp::Reverse(t.powers.clone())));
    Ok(out)
}

/// Evaluates an actual-unit equation at actual settings.
pub fn eval_equation(eq: &[(Term, f64)], a: &[f64]) -> f64 {
    eq.iter().map(|(t, c)| c * t.eval(a)).sum()
}
