//! The seed paper's tables as data, and a recomputation of every figure
//! they determine.
//!
//! The paper (Zhu et al., `shared/seed/`) is data to check, not truth.
//! [`load`] reads `data/paper/` (validated, errors name the file and
//! field); [`run_checks`] recomputes each printed figure from the paper's
//! own tables with `doe` and `rsm` and gives a [`Verdict`] with a one-line
//! reason. Where a single transcription error explains a mismatch (a sign
//! that breaks the orthogonality of the Plackett-Burman design), the
//! corrected recomputation is shown beside the one as printed; nothing is
//! corrected silently.

mod check;
mod checks;
mod data;

pub use check::{Check, Verdict};
pub use checks::{find_sign_fix, run_checks};
pub use data::{load, DataError, PaperData};

/// Plain-text table of checks for a person.
pub fn render(checks: &[Check]) -> String {
    let fmt = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.4}"));
    let mut s = String::new();
    for c in checks {
        let verdict = match c.verdict {
            Verdict::Reproduced => "reproduced",
            Verdict::NotReproduced => "NOT reproduced",
            Verdict::CannotCheck => "cannot be checked",
        };
        s.push_str(&format!(
            "{:<38} paper {:>12}  ours {:>12}  corrected {:>12}  {}\n    {}: {}\n",
            c.id,
            fmt(c.paper),
            fmt(c.ours),
            fmt(c.ours_corrected),
            verdict,
            c.what,
            c.reason
        ));
    }
    let count = |v: Verdict| checks.iter().filter(|c| c.verdict == v).count();
    s.push_str(&format!(
        "\n{} checks: {} reproduced, {} not reproduced, {} cannot be checked\n",
        checks.len(),
        count(Verdict::Reproduced),
        count(Verdict::NotReproduced),
        count(Verdict::CannotCheck)
    ));
    s
}
