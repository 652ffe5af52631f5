//! Two-level full and fractional factorials, with the alias structure.
//!
//! Effects are words: sets of factor letters, stored as bit masks
//! (bit i is factor i). A fractional factorial 2^(k−p) is the full
//! factorial in the first k−p factors plus p generated columns, each the
//! product of base columns (`E = ABCD`). The defining relation is every
//! product of the generator words; an effect's aliases are its products
//! with the defining relation.

use serde::{Deserialize, Serialize};

use crate::design::{coded_factors, Design};
use crate::error::DoeError;
use crate::factor::letter;

/// Full 2^k factorial in standard (Yates) order: factor A alternates
/// fastest.
pub fn full_factorial(k: usize) -> Result<Design, DoeError> {
    if k == 0 || k > 20 {
        return Err(DoeError::Unsupported(format!("a full factorial needs 1-20 factors, not {k}")));
    }
    let runs = (0..1usize << k)
        .map(|r| (0..k).map(|j| if r >> j & 1 == 1 { 1.0 } else { -1.0 }).collect())
        .collect();
    Design::new(&format!("full factorial 2^{k}"), coded_factors(k), runs)
}

/// A word (effect) as the names of its factors, e.g. "ABD"; "I" for none.
pub fn word_name(w: u32) -> String {
    if w == 0 {
        return "I".into();
    }
    (0..32).filter(|i| w >> i & 1 == 1).map(letter).collect()
}

/// Parses "ABD" into a word.
fn parse_word(s: &str, k: usize, generator: &str) -> Result<u32, DoeError> {
    let mut w = 0u32;
    for ch in s.chars() {
        let idx = (0..k).find(|&i| letter(i) == ch.to_string()).ok_or_else(|| DoeError::BadGenerator {
            generator: generator.into(),
            reason: format!("{ch} is not one of the first {k} factor letters"),
        })?;
        w ^= 1 << idx;
    }
    Ok(w)
}

/// A fractional factorial with its alias structure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FractionalFactorial {
    /// The runs.
    pub design: Design,
    /// The defining relation (every word equal to I), excluding I.
    pub defining_relation: Vec<u32>,
    /// Resolution: the length of the shortest defining word.
    pub resolution: usize,
}

impl FractionalFactorial {
    /// Builds 2^(k−p) from generators such as `["E=ABCD"]` (p of them, one
    /// per generated factor, in order after the k−p base factors).
    pub fn new(k: usize, generators: &[&str]) -> Result<Self, DoeError> {
        let p = generators.len();
        if k < 2 || p >= k || k > 20 {
            return Err(DoeError::Unsupported(format!("2^({k}-{p}) is not a valid fraction")));
        }
        let base = k - p;
        let base_design = full_factorial(base)?;
        let mut gens = Vec::with_capacity(p);
        for (g, text) in generators.iter().enumerate() {
            let (lhs, rhs) = text.split_once('=').ok_or_else(|| DoeError::BadGenerator {
                generator: text.to_string(),
                reason: "expected the form E=ABCD".into(),
            })?;
            let target = base + g;
            if lhs.trim() != letter(target) {
                return Err(DoeError::BadGenerator {
                    generator: text.to_string(),
                    reason: format!("generator {} must define factor {}", g + 1, letter(target)),
                });
            }
            let w = parse_word(rhs.trim(), base, text)?;
            if w.count_ones() < 2 {
                return Err(DoeError::BadGenerator {
                    generator: text.to_string(),
                    reason: "must be a product of at least two base factors".into(),
                });
            }
            gens.push(w);
        }
        let runs: Vec<Vec<f64>> = base_design
            .runs
            .iter()
            .map(|r| {
                let mut row = r.clone();
                for w in &gens {
                    let v: f64 = (0..base).filter(|i| w >> i & 1 == 1).map(|i| r[i]).product();
                    row.push(v);
                }
                row
            })
            .collect();
        // Defining words: generator g is I = (word)·(its factor).
        let words: Vec<u32> = gens.iter().enumerate().map(|(g, w)| w | 1 << (base + g)).collect();
        let mut relation = Vec::new();
        for mask in 1u32..(1 << p) {
            let mut w = 0;
            for (g, word) in words.iter().enumerate() {
                if mask >> g & 1 == 1 {
                    w ^= word;
                }
            }
            relation.push(w);
        }
        relation.sort_by_key(|w| (w.count_ones(), *w));
        let resolution = relation.iter().map(|w| w.count_ones() as usize).min().unwrap_or(k);
        let design = Design::new(&format!("fractional factorial 2^({k}-{p})"), coded_factors(k), runs)?;
        Ok(Self { design, defining_relation: relation, resolution })
    }

    /// Aliases of an effect (its products with the defining relation).
    pub fn aliases(&self, effect: u32) -> Vec<u32> {
        let mut a: Vec<u32> = self.defining_relation.iter().map(|d| d ^ effect).collect();
        a.sort_by_key(|w| (w.count_ones(), *w));
        a
    }

    /// The alias structure of main effects and two-factor interactions,
    /// as text lines "A = BCE = …", keeping aliases up to `max_order`.
    pub fn alias_table(&self, max_order: usize) -> Vec<String> {
        let k = self.design.factor_count();
        let mut lines = Vec::new();
        let mut seen = std::collections::BTreeSet::new();
        let mut effects: Vec<u32> = (0..k).map(|i| 1 << i).collect();
        for i in 0..k {
            for j in i + 1..k {
                effects.push(1 << i | 1 << j);
            }
        }
        for e in effects {
            if seen.contains(&e) {
                continue;
            }
            let al: Vec<u32> =
                self.aliases(e).into_iter().filter(|w| w.count_ones() as usize <= max_order).collect();
            seen.insert(e);
            for w in &al {
                seen.insert(*w);
            }
            let mut line = word_name(e);
            for w in al {
                line.push_str(" = ");
                line.push_str(&word_name(w));
            }
            lines.push(line);
        }
        lines
    }
}
