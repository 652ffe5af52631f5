//! Response surfaces: the statistics of Design-Expert, checked against
//! statsmodels.
//!
//! A [`Model`] is a list of monomial [`Term`]s, parsed from a formula
//! (`"A + B + AB + A^2 + A^2B"`) or built in standard orders (linear, 2FI,
//! quadratic, cubic). [`fit`] solves least squares by QR with column
//! pivoting (faer), reports the rank and the aliased terms, and gives
//! coefficients with standard errors, t and p values. [`anova`] prints what
//! Design-Expert prints: the model, each term's partial (type III) sum of
//! squares, residual, lack of fit and pure error, and the fit statistics
//! (R², adjusted and predicted R², CV, Adeq Precision); [`fit_summary`]
//! gives the sequential sums across model orders. Around them: two-level
//! screening with dummy-factor error ([`screen`]), backward elimination
//! that keeps hierarchy ([`backward_eliminate`]), diagnostics and Box-Cox,
//! the equation in actual units ([`actual_equation`]), and optimisation
//! towards a target inside the design region ([`hit_target`], [`canonical`]),
//! and the censored-normal (Tobit) fit for responses that saturate, such as
//! an angle of repose of 90° when the block stands ([`censored_fit`]).
//!
//! The key design decision: one least-squares routine. Every sum of squares
//! — partial, sequential, lack of fit — is a difference of residual sums
//! of squares of fits made by [`fit`], so the numbers cannot disagree with
//! each other, and the independent reference (statsmodels, in
//! `tests/fixtures/`) checks them all at once.

mod anova;
mod censored;
mod diagnostics;
mod dist;
mod equation;
mod error;
mod fit;
mod model;
mod optimize;
mod reduction;
mod screening;
mod term;

pub use anova::{anova, fit_statistics, fit_summary, pure_error, Anova, AnovaRow, FitStatistics, SummaryRow};
pub use censored::{censored_backward_eliminate, censored_fit, lr_tests, CensoredFit, LrTest};
pub use diagnostics::{box_cox, diagnostics, BoxCox, Diagnostics};
pub use dist::{f_pvalue, t_critical, t_pvalue};
pub use equation::{actual_equation, eval_equation, Coding};
pub use error::RsmError;
pub use fit::{fit, Fit, RANK_TOLERANCE};
pub use model::{factor_names, Model};
pub use optimize::{canonical, hit_target, hit_target_with, target_desirability, Canonical, Solution};
pub use reduction::{backward_eliminate, Reduction};
pub use screening::{screen, Effect, Screening};
pub use term::{factor_letter, Term};
