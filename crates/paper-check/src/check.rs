//! One recomputed figure and its verdict.

use serde::{Deserialize, Serialize};

/// How a printed figure compares with its recomputation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Equal within the rounding of the printed digits.
    Reproduced,
    /// Different beyond the printed digits.
    NotReproduced,
    /// The tables do not determine it.
    CannotCheck,
}

/// One check.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Check {
    /// Short id ("table4.A.effect").
    pub id: String,
    /// What is checked.
    pub what: String,
    /// The paper's value.
    pub paper: Option<f64>,
    /// Ours, from the paper's own tables as printed.
    pub ours: Option<f64>,
    /// Ours after a stated correction of a likely transcription error.
    pub ours_corrected: Option<f64>,
    /// ours − paper.
    pub difference: Option<f64>,
    /// The verdict on the figure as printed.
    pub verdict: Verdict,
    /// One line saying why.
    pub reason: String,
}

impl Check {
    /// Compares `ours` with a `paper` value printed with `decimals` decimals.
    pub fn compare(id: &str, what: &str, paper: f64, ours: f64, decimals: i32, reason_if_not: &str) -> Self {
        let tol = 0.5 * 10f64.powi(-decimals) * (1.0 + 1e-9) + 1e-12;
        let mut c = Self::compare_within(id, what, paper, ours, tol, reason_if_not);
        if c.verdict == Verdict::Reproduced {
            c.reason = format!("equal to the {decimals} printed decimals");
        }
        c
    }

    /// Compares with an explicit absolute tolerance (printed rounding plus
    /// the rounding of the inputs it was computed from).
    pub fn compare_within(
        id: &str,
        what: &str,
        paper: f64,
        ours: f64,
        tol: f64,
        reason_if_not: &str,
    ) -> Self {
        let ok = (ours - paper).abs() <= tol;
        Self {
            id: id.into(),
            what: what.into(),
            paper: Some(paper),
            ours: Some(ours),
            ours_corrected: None,
            difference: Some(ours - paper),
            verdict: if ok { Verdict::Reproduced } else { Verdict::NotReproduced },
            reason: if ok {
                format!("equal within {tol:.3}, the rounding of the printed figure and of its inputs")
            } else {
                reason_if_not.to_string()
            },
        }
    }

    /// A figure the tables cannot determine.
    pub fn cannot(id: &str, what: &str, paper: Option<f64>, reason: &str) -> Self {
        Self {
            id: id.into(),
            what: what.into(),
            paper,
            ours: None,
            ours_corrected: None,
            difference: None,
            verdict: Verdict::CannotCheck,
            reason: reason.into(),
        }
    }

    /// Adds the value after a correction.
    pub fn with_corrected(mut self, v: f64) -> Self {
        self.ours_corrected = Some(v);
        self
    }

    /// Replaces the reason.
    pub fn because(mut self, reason: String) -> Self {
        self.reason = reason;
        self
    }
}
