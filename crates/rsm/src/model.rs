//! Models as lists of terms, from formula strings or standard orders.

use serde::{Deserialize, Serialize};

use crate::error::RsmError;
use crate::term::{factor_letter, Term};

/// A polynomial model: an intercept plus terms in `k` factors.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Model {
    /// Number of factors.
    pub k: usize,
    /// Terms, the intercept first.
    pub terms: Vec<Term>,
}

impl Model {
    /// Parses `"A + B + C + AB + A^2 + A^2B"` for `k` factors. The intercept
    /// is always included (and may be written `1`). Letters are factors A,
    /// B, …; `^n` raises the preceding letter.
    pub fn parse(formula: &str, k: usize) -> Result<Self, RsmError> {
        let err = |reason: String| RsmError::Formula { formula: formula.into(), reason };
        let mut terms = vec![Term::intercept(k)];
        for raw in formula.split('+') {
            let tok: String = raw.chars().filter(|c| !c.is_whitespace()).collect();
            if tok.is_empty() {
                return Err(err("an empty term (two '+' in a row, or a trailing '+')".into()));
            }
            if tok == "1" || tok.eq_ignore_ascii_case("intercept") {
                continue;
            }
            let chars: Vec<char> = tok.chars().collect();
            let mut parts = Vec::new();
            let mut i = 0;
            while i < chars.len() {
                let c = chars[i].to_ascii_uppercase();
                if !c.is_ascii_uppercase() {
                    return Err(err(format!("term {tok:?}: {:?} is not a factor letter", chars[i])));
                }
                let f = (c as u8 - b'A') as usize;
                if f >= k {
                    return Err(err(format!("term {tok:?}: factor {c} is beyond the {k} factors")));
                }
                i += 1;
                let mut p = 1u8;
                if i < chars.len() && chars[i] == '^' {
                    i += 1;
                    let start = i;
                    while i < chars.len() && chars[i].is_ascii_digit() {
                        i += 1;
                    }
                    let digits: String = chars[start..i].iter().collect();
                    p = digits.parse().map_err(|_| err(format!("term {tok:?}: '^' needs a power")))?;
                    if p == 0 {
                        return Err(err(format!("term {tok:?}: power 0")));
                    }
                }
                parts.push((f, p));
            }
            let t = Term::from_powers(k, &parts);
            if terms.contains(&t) {
                return Err(err(format!("term {} appears twice", t.name())));
            }
            terms.push(t);
        }
        Ok(Self { k, terms })
    }

    /// The formula text of this model (without the intercept; `1` when the
    /// intercept is all there is), which [`Model::parse`] reads back.
    pub fn formula(&self) -> String {
        let f =
            self.terms.iter().filter(|t| !t.is_intercept()).map(Term::name).collect::<Vec<_>>().join(" + ");
        if f.is_empty() {
            "1".into()
        } else {
            f
        }
    }

    /// Every term of degree 1 to `degree`, in Design-Expert's order.
    fn with(k: usize, degree: u32) -> Self {
        let mut terms = vec![Term::intercept(k)];
        let mut all = Vec::new();
        enumerate(k, degree, &mut vec![0; k], 0, &mut all);
        all.retain(|t| t.degree() >= 1);
        all.sort_by(design_expert_order);
        terms.extend(all);
        Self { k, terms }
    }

    /// Intercept and main effects.
    pub fn linear(k: usize) -> Self {
        Self::with(k, 1)
    }

    /// Linear plus two-factor interactions.
    pub fn two_fi(k: usize) -> Self {
        let mut m = Self::with(k, 2);
        m.terms.retain(|t| t.powers.iter().all(|&p| p <= 1));
        m
    }

    /// Full quadratic: 2FI plus squares.
    pub fn quadratic(k: usize) -> Self {
        Self::with(k, 2)
    }

    /// Full cubic: every term of degree ≤ 3.
    pub fn cubic(k: usize) -> Self {
        Self::with(k, 3)
    }

    /// Number of terms including the intercept.
    pub fn len(&self) -> usize {
        self.terms.len()
    }

    /// Whether the model has no terms (never for a built model: the intercept
    /// is always there).
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// The model row of a point.
    pub fn row(&self, x: &[f64]) -> Vec<f64> {
        self.terms.iter().map(|t| t.eval(x)).collect()
    }

    /// Evaluates the model with coefficients `b` at `x`.
    pub fn predict(&self, b: &[f64], x: &[f64]) -> f64 {
        self.terms.iter().zip(b).map(|(t, c)| if c.is_nan() { 0.0 } else { c * t.eval(x) }).sum()
    }

    /// Names of the terms.
    pub fn names(&self) -> Vec<String> {
        self.terms.iter().map(Term::name).collect()
    }

    /// The model without term `j`.
    pub fn without(&self, j: usize) -> Self {
        let mut m = self.clone();
        m.terms.remove(j);
        m
    }

    /// Index of the term named `name`.
    pub fn position(&self, name: &str) -> Option<usize> {
        self.terms.iter().position(|t| t.name() == name)
    }
}

fn enumerate(k: usize, degree: u32, cur: &mut Vec<u8>, f: usize, out: &mut Vec<Term>) {
    if f == k {
        out.push(Term { powers: cur.clone() });
        return;
    }
    let used: u32 = cur.iter().map(|&p| p as u32).sum();
    for p in 0..=(degree - used) {
        cur[f] = p as u8;
        enumerate(k, degree, cur, f + 1, out);
    }
    cur[f] = 0;
}

/// Design-Expert's listing order: by degree; within a degree, products of
/// distinct factors (AB, ABC) before powers (A^2, A^2B), then by letters.
fn design_expert_order(a: &Term, b: &Term) -> std::cmp::Ordering {
    let pure = |t: &Term| t.powers.iter().all(|&p| p <= 1);
    let key = |t: &Term| {
        let letters: String = t.name();
        (t.degree(), !pure(t), t.powers.iter().map(|&p| std::cmp::Reverse(p)).collect::<Vec<_>>(), letters)
    };
    key(a).cmp(&key(b))
}

/// Letter names for reports.
pub fn factor_names(k: usize) -> Vec<String> {
    (0..k).map(|i| factor_letter(i).to_string()).collect()
}
