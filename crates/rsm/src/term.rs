//! A model term: a monomial in the factors, `A^2B` = powers (2, 1, 0, …).

use serde::{Deserialize, Serialize};

/// A monomial: the power of each factor. All zeros is the intercept.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Term {
    /// Power of each factor.
    pub powers: Vec<u8>,
}

/// Factor letters: A, B, C, …, as Design-Expert (and the paper) write them.
pub fn factor_letter(i: usize) -> char {
    (b'A' + i as u8) as char
}

impl Term {
    /// The intercept for k factors.
    pub fn intercept(k: usize) -> Self {
        Self { powers: vec![0; k] }
    }

    /// A term from (factor, power) pairs.
    pub fn from_powers(k: usize, parts: &[(usize, u8)]) -> Self {
        let mut powers = vec![0; k];
        for &(f, p) in parts {
            powers[f] += p;
        }
        Self { powers }
    }

    /// Total degree.
    pub fn degree(&self) -> u32 {
        self.powers.iter().map(|&p| p as u32).sum()
    }

    /// Whether this is the intercept.
    pub fn is_intercept(&self) -> bool {
        self.degree() == 0
    }

    /// Whether `other` divides this term (other's powers ≤ ours): the
    /// hierarchy relation (A and B are parents of AB and of A²B).
    pub fn contains(&self, other: &Term) -> bool {
        self != other && self.powers.iter().zip(&other.powers).all(|(a, b)| b <= a)
    }

    /// Design-Expert's name: "A", "AB", "A^2", "A^2B", "ABC"; "Intercept".
    pub fn name(&self) -> String {
        if self.is_intercept() {
            return "Intercept".into();
        }
        let mut s = String::new();
        for (i, &p) in self.powers.iter().enumerate() {
            if p > 0 {
                s.push(factor_letter(i));
                if p > 1 {
                    s.push('^');
                    s.push_str(&p.to_string());
                }
            }
        }
        s
    }

    /// Value at a point (coded or actual, as the point is).
    #[inline]
    pub fn eval(&self, x: &[f64]) -> f64 {
        let mut v = 1.0;
        for (xi, &p) in x.iter().zip(&self.powers) {
            for _ in 0..p {
                v *= xi;
            }
        }
        v
    }
}
