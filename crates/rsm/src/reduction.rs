//! Backward elimination by p value, keeping the model hierarchical.

use serde::{Deserialize, Serialize};

use crate::anova::anova;
use crate::error::RsmError;
use crate::fit::{fit, Fit};
use crate::model::Model;

/// The outcome of a reduction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Reduction {
    /// The reduced fit.
    pub fit: Fit,
    /// Terms removed, in order, with the p value each had when removed.
    pub removed: Vec<(String, f64)>,
}

/// Removes, one at a time, the term with the largest p value above
/// `alpha_out`, never removing a term that a remaining higher-order term
/// contains (A stays while AB or A² is in the model). Aliased terms are
/// dropped first.
pub fn backward_eliminate(
    model: &Model,
    x: &[Vec<f64>],
    y: &[f64],
    alpha_out: f64,
) -> Result<Reduction, RsmError> {
    let mut m = model.clone();
    let mut removed = Vec::new();
    loop {
        let f = fit(&m, x, y)?;
        if let Some(j) = f.coefficients.iter().position(|c| c.is_nan()) {
            removed.push((m.terms[j].name(), f64::NAN));
            m = m.without(j);
            continue;
        }
        if f.df_residual == 0 {
            return Ok(Reduction { fit: f, removed });
        }
        let a = anova(&f)?;
        match worst_removable(&m, |name| a.row(name).map(|r| r.p_value).unwrap_or(f64::NAN), alpha_out) {
            Some((j, p)) => {
                removed.push((m.terms[j].name(), p));
                m = m.without(j);
            }
            None => return Ok(Reduction { fit: f, removed }),
        }
    }
}

/// The term to remove next: among the terms no other term contains (and
/// not the intercept), the one with the largest p value above `alpha_out`.
pub(crate) fn worst_removable(m: &Model, p_of: impl Fn(&str) -> f64, alpha_out: f64) -> Option<(usize, f64)> {
    let mut worst: Option<(usize, f64)> = None;
    for (j, t) in m.terms.iter().enumerate() {
        if t.is_intercept() || m.terms.iter().any(|o| o.contains(t)) {
            continue;
        }
        let p = p_of(&t.name());
        if p > alpha_out && worst.is_none_or(|(_, wp)| p > wp) {
            worst = Some((j, p));
        }
    }
    worst
}
