//! Does the model still need each effect? The backward half of stepwise
//! selection, and the measure of each effect's presence.
//!
//! For effect e in a fitted model, the model without e is refitted from
//! the fitted point with e switched off (the better of that and any
//! earlier fit of the same form counts) and the likelihood
//! ratio statistic Λ = χ²_without − χ²_with compared with its null
//! distribution. An effect whose parameter is bounded at its off value (a
//! surface energy, a bridge volume) is tested on the boundary of its range,
//! so under the null Λ follows the mixture ½χ²₀ + ½χ²₁ (Self and Liang
//! 1987) and p = ½P(χ²₁ ≥ Λ); a parameter that may take either sign (the
//! wall-friction offset) has p = P(χ²₁ ≥ Λ). The family is the model's
//! effects under test, corrected by Holm's step-down method at the level
//! of the diagnosis (5 %), the same correction the additions pass. An
//! effect is still needed when its adjusted p is below the level and its
//! parameter does not sit at its off value; otherwise the data no longer
//! need it. (Not the parameter's linearised interval: at a poor point of
//! a curved χ² its standard error can be wide while Λ says plainly that
//! the effect is needed.)
//!
//! Presence in σ is the signed root of Λ, √Λ: the number of standard
//! deviations by which the data reject the model without the effect
//! (standard normal under the null for one parameter).

use serde::{Deserialize, Serialize};
use statrs::distribution::{ChiSquared, ContinuousCDF};

use crate::diagnose::holm;
use crate::effects::Registry;
use crate::error::DiscoveryError;
use crate::fit::FitReport;
use crate::fit_book::FitBook;

/// The removal test of one effect of a fitted model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct RemovalTest {
    /// The effect.
    pub effect: String,
    /// χ² of the model with it.
    pub chi2_with: f64,
    /// χ² of the model without it, refitted.
    pub chi2_without: f64,
    /// Λ = χ²_without − χ²_with.
    pub statistic: f64,
    /// P(Λ ≥ observed) under the null that the effect is not needed.
    pub p_value: f64,
    /// Holm-adjusted over the effects tested together.
    pub p_adjusted: f64,
    /// The effect's parameter in the fit with it (None when it is fixed).
    pub value: Option<f64>,
    /// Its standard error.
    pub se: Option<f64>,
    /// Whether its fitted parameter sits at the off value (within 10⁻³ of
    /// its range).
    pub at_off: bool,
    /// Whether the data still need it: adjusted p below the level and the
    /// parameter away from its off value.
    pub needed: bool,
    /// √max(Λ, 0): how many σ the data reject the model without it.
    pub sigma: f64,
}

/// P(Λ ≥ `lr`) for one parameter: ½P(χ²₁ ≥ Λ) on the boundary (a
/// one-sided effect), P(χ²₁ ≥ Λ) for a two-sided one; 1 for Λ ≤ 0.
pub fn lr_p_value(lr: f64, two_sided: bool) -> f64 {
    if lr.is_nan() || lr <= 0.0 {
        return 1.0;
    }
    let sf = ChiSquared::new(1.0).map_or(f64::NAN, |d| 1.0 - d.cdf(lr));
    if two_sided {
        sf
    } else {
        0.5 * sf
    }
}

/// Tests each of `effects` of the fitted model `f` for removal at level
/// `alpha` (Holm over `effects`).
pub(crate) fn removal_tests(
    book: &mut FitBook<'_>,
    f: &FitReport,
    effects: &[String],
    registry: &Registry,
    alpha: f64,
) -> Result<Vec<RemovalTest>, DiscoveryError> {
    let mut tests = Vec::with_capacity(effects.len());
    for name in effects {
        let info = registry
            .effect(name)
            .ok_or_else(|| DiscoveryError::Refused(format!("unknown effect \"{name}\"")))?;
        let without = book.refit(&f.model.without_effect(&info)?)?;
        let own = f.free.iter().find(|p| p.parameter == info.parameter);
        let lr = without.comparison.chi2 - f.comparison.chi2;
        tests.push(RemovalTest {
            effect: name.clone(),
            chi2_with: f.comparison.chi2,
            chi2_without: without.comparison.chi2,
            statistic: lr,
            p_value: lr_p_value(lr, info.two_sided),
            p_adjusted: 1.0,
            value: own.map(|p| p.value),
            se: own.map(|p| p.se),
            at_off: own.is_some_and(|p| p.value.abs() <= 1e-3 * (p.range.1 - p.range.0)),
            needed: false,
            sigma: lr.max(0.0).sqrt(),
        });
    }
    let adj = holm(&tests.iter().map(|t| t.p_value).collect::<Vec<_>>());
    for (t, a) in tests.iter_mut().zip(adj) {
        t.p_adjusted = a;
        t.needed = a < alpha && !t.at_off;
    }
    Ok(tests)
}

/// The effect the data need least among those they no longer need: the
/// largest adjusted p, then the smallest Λ.
pub(crate) fn least_needed(tests: &[RemovalTest]) -> Option<&RemovalTest> {
    tests
        .iter()
        .filter(|t| !t.needed)
        .max_by(|a, b| a.p_adjusted.total_cmp(&b.p_adjusted).then(b.statistic.total_cmp(&a.statistic)))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The boundary mixture halves the χ²₁ tail: Λ = 2.706 is the 10 %
    /// point of χ²₁, so p = 0.05 one-sided and 0.10 two-sided; Λ = 3.841
    /// (the 5 % point) gives 0.025 and 0.05.
    #[test]
    fn lr_p_values_follow_the_chi2_mixture() {
        assert!((lr_p_value(2.705_543, false) - 0.05).abs() < 1e-5);
        assert!((lr_p_value(2.705_543, true) - 0.10).abs() < 1e-5);
        assert!((lr_p_value(3.841_459, false) - 0.025).abs() < 1e-5);
        assert!((lr_p_value(3.841_459, true) - 0.05).abs() < 1e-5);
        assert_eq!(lr_p_value(-0.3, false), 1.0, "a refit without the effect that fits better");
        assert_eq!(lr_p_value(f64::NAN, true), 1.0);
    }

    fn t(effect: &str, p_adjusted: f64, statistic: f64, needed: bool) -> RemovalTest {
        RemovalTest {
            effect: effect.into(),
            chi2_with: 20.0,
            chi2_without: 20.0 + statistic,
            statistic,
            p_value: p_adjusted,
            p_adjusted,
            value: None,
            se: None,
            at_off: false,
            needed,
            sigma: statistic.max(0.0).sqrt(),
        }
    }

    #[test]
    fn the_least_needed_effect_goes_first() {
        let tests = [t("jkr", 1e-9, 40.0, true), t("bridge", 0.4, 0.1, false), t("poly", 0.2, 1.0, false)];
        assert_eq!(least_needed(&tests).unwrap().effect, "bridge");
        assert!(least_needed(&tests[..1]).is_none());
        // Equal adjusted p (Holm caps at 1): the smaller Λ goes.
        let capped = [t("a", 1.0, 0.5, false), t("b", 1.0, 0.0, false)];
        assert_eq!(least_needed(&capped).unwrap().effect, "b");
    }
}
