//! Other model forms that explain the data as well: each effect the
//! search added, swapped for each candidate the model lacks, and removed;
//! every form within a stated evidence margin of the best is reported as
//! not distinguishable with these experiments.
//!
//! An effect that replaces several others (`EffectInfo::excludes`: EEPA
//! replaces JKR and plastic unloading) is also swapped for all of them at
//! once, both ways: the pair in place of EEPA, and EEPA in place of the
//! pair when the best form holds both.
//!
//! The rule is Akaike's information criterion with σ known, AIC = χ² + 2k
//! (k free parameters), and the margin ΔAIC ≤ 2 (Burnham and Anderson
//! 2002, §2.6: forms within 2 have substantial support). Why AIC and not a
//! test: the rivals are not nested in each other (a swap has as many
//! parameters as the best, so ΔAIC is then simply Δχ²), and a ranking by
//! evidence is the question, not a rejection at a level. Why not BIC: its
//! penalty ln n per parameter assumes the number of observations grows
//! with the information, where here a few tens of observations carry
//! very unequal weights. A form with more free parameters than there are
//! observations cannot be refitted: it is skipped by name.
//!
//! The effects that the best form and every rival share are established;
//! the others are open: these experiments cannot tell them apart.
//!
//! A swap is screened before it is refitted (on the engine a refit is
//! hundreds of runs): at the fit without the effect, each candidate's
//! score test predicts its χ² to first order (`diagnose.rs`). A swap whose
//! predicted ΔAIC exceeds the margin by more than the screen's tolerance is
//! listed as screened out, not refitted. The tolerance is the larger of the
//! stated slack (`DiscoverOptions::rival_screen`, 4 AIC units by default)
//! and the first-order prediction's own error on the effect being swapped
//! (its predicted χ² at the reduced fit against the best form's refitted
//! χ²): the linearisation is trusted only as far as it was right there.
//! The screen costs one point per candidate and effect, the price of one
//! diagnosis, where refitting every swap costs a fit each.
//!
//! A swap that passes the screen is fitted coarsely first
//! (`DiscoverOptions::rival_coarse_iterations`: a few Levenberg-Marquardt
//! iterations from the reduced fit's point, no response-surface
//! refinement). Only when its coarse ΔAIC lies within the margin plus the
//! same tolerance is it fitted in full, from the coarse fit's point; the
//! others are rejected on the coarse fit and marked so. A coarse fit can
//! only stop short of the form's minimum, so it errs towards rejecting a
//! swap that would come closer; the tolerance is what covers that, as it
//! covers the screen's linearisation.

use serde::{Deserialize, Serialize};

use crate::effects::Registry;
use crate::error::DiscoveryError;
use crate::fit::{FitReport, FittedParameter};
use crate::fit_book::{describe, FitBook};

/// A model form and how well it explains the data.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Rival {
    /// Its effects.
    pub effects: Vec<String>,
    /// How it differs from the best form ("without jkr", "capillary_bridge
    /// in place of jkr"; empty for the best itself).
    pub change: String,
    /// χ² of its fit.
    pub chi2: f64,
    /// Its free parameters.
    pub free_parameters: usize,
    /// χ² + 2k.
    pub aic: f64,
    /// Its AIC minus the best form's.
    pub delta_aic: f64,
    /// Its fitted parameters.
    pub parameters: Vec<FittedParameter>,
    /// Whether only the coarse fit was made (Levenberg-Marquardt capped,
    /// no refinement: `DiscoverOptions::rival_coarse_iterations`) because
    /// it already lay beyond the margin by more than the tolerance; its χ²
    /// then estimates the form's best from above.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub coarse: bool,
}

impl Rival {
    pub(crate) fn of(f: &FitReport, change: String) -> Self {
        let k = f.free.len();
        Self {
            effects: f.model.effects.clone(),
            change,
            chi2: f.comparison.chi2,
            free_parameters: k,
            aic: f.comparison.chi2 + 2.0 * k as f64,
            delta_aic: 0.0,
            parameters: f.free.clone(),
            coarse: false,
        }
    }
}

/// A swap the screen did not refit: its first-order prediction lies
/// beyond the margin by more than the tolerance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Screened {
    /// Its effects.
    pub effects: Vec<String>,
    /// How it differs from the best form.
    pub change: String,
    /// Its first-order AIC minus the best form's.
    pub predicted_delta_aic: f64,
    /// The tolerance it was held to (AIC units).
    pub tolerance: f64,
}

/// The outcome of the rival search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct RivalReport {
    /// The rule, for people.
    pub rule: String,
    /// The margin in AIC units.
    pub margin: f64,
    /// The best form.
    pub best: Rival,
    /// The forms within the margin (not distinguishable), closest first.
    pub rivals: Vec<Rival>,
    /// Every other form refitted, closest first.
    pub rejected: Vec<Rival>,
    /// Forms that could not be refitted, and why.
    pub skipped: Vec<String>,
    /// Swaps the first-order screen ruled out without a refit.
    #[serde(default)]
    pub screened: Vec<Screened>,
    /// Effects in the best form and every rival (the search's own
    /// additions; the starting model's effects are the user's choice).
    pub established: Vec<String>,
    /// Effects in some but not all of them.
    pub open: Vec<String>,
    /// A sentence for a person.
    pub conclusion: String,
    /// Simulation points the search's own fits evaluated (forms the run
    /// had fitted before cost nothing).
    #[serde(default)]
    pub points_evaluated: usize,
}

/// How the rival search weighs and spends: the evidence margin (AIC
/// units), the screen's slack (infinite: every swap refitted) and the
/// coarse fit's iterations (`None`: every swap fitted in full).
#[derive(Debug, Clone, Copy)]
pub(crate) struct SearchRule {
    pub margin: f64,
    pub screen: f64,
    pub coarse: Option<usize>,
}

/// The alternatives to `best`: each effect of `under_test` removed, and
/// swapped for each of `candidates` the form lacks, each swap screened
/// first and fitted by `rule`. Returns
/// the report, and a fit of lower AIC than `best` when the search found
/// one.
pub(crate) fn search_rivals(
    book: &mut FitBook<'_>,
    best: &FitReport,
    under_test: &[String],
    candidates: &[String],
    registry: &Registry,
    rule: &SearchRule,
) -> Result<(RivalReport, Option<FitReport>), DiscoveryError> {
    let SearchRule { margin, screen, coarse } = *rule;
    let points_before = book.points();
    let best_aic = Rival::of(best, String::new()).aic;
    let mut found: Vec<(Rival, FitReport)> = Vec::new();
    let mut skipped = Vec::new();
    let mut screened = Vec::new();
    let mut own_errors: Vec<(String, f64)> = Vec::new();
    for name in under_test {
        let info = registry
            .effect(name)
            .ok_or_else(|| DiscoveryError::Refused(format!("unknown effect \"{name}\"")))?;
        let reduced = book.fit(&best.model.without_effect(&info)?)?;
        found.push((Rival::of(&reduced, format!("without {name}")), reduced.clone()));
        let mut swaps = Vec::new();
        for c in candidates.iter().filter(|c| !best.model.effects.contains(c)) {
            let cinfo = registry
                .effect(c)
                .ok_or_else(|| DiscoveryError::Refused(format!("unknown candidate effect \"{c}\"")))?;
            if cinfo.conflict(&reduced.model.effects).is_some() {
                continue;
            }
            let swapped = reduced.model.with_effect(&cinfo, cinfo.probe)?;
            if let Some(why) = book.too_small(&swapped) {
                skipped.push(why);
                continue;
            }
            swaps.push((c.clone(), swapped));
        }
        // First-order χ² of each swap (and of the effect itself, whose
        // refitted χ² is known: the screen's own error) at the reduced fit.
        let predicted: Vec<(String, f64)> = if screen.is_finite() && !swaps.is_empty() {
            let mut names: Vec<String> = swaps.iter().map(|(c, _)| c.clone()).collect();
            names.push(name.clone());
            book.scores(&reduced, &names)?
                .ranked
                .iter()
                .filter(|t| t.error.is_none() && t.predicted_chi2.is_finite())
                .map(|t| (t.effect.name.clone(), t.predicted_chi2))
                .collect()
        } else {
            Vec::new()
        };
        let own_error = predicted
            .iter()
            .find(|(c, _)| c == name)
            .map_or(f64::INFINITY, |(_, chi2)| (chi2 - best.comparison.chi2).abs());
        let tolerance = screen.max(own_error);
        own_errors.push((name.clone(), own_error));
        for (c, swapped) in swaps {
            let change = format!("{c} in place of {name}");
            let first_order = predicted.iter().find(|(n, _)| *n == c).map(|(_, chi2)| *chi2);
            if let Some(s) = screened_out(first_order, &swapped, &change, best_aic, margin, tolerance) {
                screened.push(s);
                continue;
            }
            found.push(fit_swap(book, &swapped, change, coarse, best_aic, margin + tolerance)?);
        }
        // An effect that replaces several (EEPA: JKR and plastic unloading)
        // is weighed against all of them together, the two-for-one swap a
        // one-for-one search never reaches.
        let group: Vec<&String> = info.excludes.iter().filter(|c| candidates.contains(c)).collect();
        if group.len() >= 2 && group.iter().all(|c| !best.model.effects.contains(c)) {
            let mut m = reduced.model.clone();
            let mut ok = true;
            for c in &group {
                match registry.effect(c) {
                    Some(ci) if ci.conflict(&m.effects).is_none() => m = m.with_effect(&ci, ci.probe)?,
                    _ => ok = false,
                }
            }
            if ok {
                let change = format!(
                    "{} in place of {name}",
                    group.iter().map(|c| c.as_str()).collect::<Vec<_>>().join(" + ")
                );
                match book.too_small(&m) {
                    Some(why) => skipped.push(why),
                    None => found.push(fit_swap(book, &m, change, coarse, best_aic, margin + tolerance)?),
                }
            }
        }
    }
    // The other direction of a two-for-one swap: a candidate that replaces
    // several effects of the best form (EEPA in place of JKR and plastic
    // unloading), screened at the form without them all.
    for c in candidates.iter().filter(|c| !best.model.effects.contains(c)) {
        let Some(cinfo) = registry.effect(c) else { continue };
        let group: Vec<&String> = cinfo.excludes.iter().filter(|e| under_test.contains(e)).collect();
        // Only the search's own additions are swapped: an excluded effect
        // the user's starting model holds keeps the swap out.
        if group.len() < 2
            || cinfo.excludes.iter().any(|e| best.model.effects.contains(e) && !group.contains(&e))
        {
            continue;
        }
        let mut reduced = best.model.clone();
        for e in &group {
            let info = registry
                .effect(e)
                .ok_or_else(|| DiscoveryError::Refused(format!("unknown effect \"{e}\"")))?;
            reduced = reduced.without_effect(&info)?;
        }
        let change =
            format!("{c} in place of {}", group.iter().map(|e| e.as_str()).collect::<Vec<_>>().join(" + "));
        let swapped = reduced.with_effect(&cinfo, cinfo.probe)?;
        if let Some(why) = book.too_small(&swapped) {
            skipped.push(why);
            continue;
        }
        // The members' own first-order errors bound how far the screen is
        // trusted here, as for a one-for-one swap.
        let tolerance =
            own_errors.iter().filter(|(n, _)| group.contains(&n)).fold(screen, |t, (_, e)| t.max(*e));
        if screen.is_finite() {
            let at = book.fit(&reduced)?;
            let predicted = book
                .scores(&at, std::slice::from_ref(c))?
                .ranked
                .iter()
                .find(|t| t.error.is_none() && t.predicted_chi2.is_finite() && t.effect.name == *c)
                .map(|t| t.predicted_chi2);
            if let Some(s) = screened_out(predicted, &swapped, &change, best_aic, margin, tolerance) {
                screened.push(s);
                continue;
            }
        }
        found.push(fit_swap(book, &swapped, change, coarse, best_aic, margin + tolerance)?);
    }
    let mut me = Rival::of(best, String::new());
    let better = found
        .iter()
        .filter(|(r, _)| r.aic < me.aic)
        .min_by(|a, b| a.0.aic.total_cmp(&b.0.aic))
        .map(|(_, f)| f.clone());
    let mut others: Vec<Rival> = found.into_iter().map(|(r, _)| r).collect();
    // One form reached two ways (a swap of either effect) is listed once.
    others.sort_by(|a, b| a.aic.total_cmp(&b.aic));
    let mut seen = vec![best.model.effect_set()];
    others.retain(|r| {
        let key: std::collections::BTreeSet<String> = r.effects.iter().cloned().collect();
        if seen.contains(&key) {
            false
        } else {
            seen.push(key);
            true
        }
    });
    for r in &mut others {
        r.delta_aic = r.aic - me.aic;
    }
    me.delta_aic = 0.0;
    let (rivals, rejected): (Vec<Rival>, Vec<Rival>) =
        others.into_iter().partition(|r| r.delta_aic <= margin);
    let shared = |e: &String| rivals.iter().all(|r| r.effects.contains(e));
    let established: Vec<String> = under_test.iter().filter(|e| shared(e)).cloned().collect();
    let mut open: Vec<String> = under_test.iter().filter(|e| !shared(e)).cloned().collect();
    for r in &rivals {
        for e in &r.effects {
            if !best.model.effects.contains(e) && !open.contains(e) {
                open.push(e.clone());
            }
        }
    }
    let conclusion = conclusion(&me, &rivals, &established, &open, margin);
    // A form reached both by a refit and by a screened swap is listed once,
    // as refitted; one screened twice (a swap of either effect) once, at
    // its lower predicted ΔAIC.
    screened.sort_by(|a, b| a.predicted_delta_aic.total_cmp(&b.predicted_delta_aic));
    screened.retain(|s| {
        let key: std::collections::BTreeSet<String> = s.effects.iter().cloned().collect();
        if seen.contains(&key) {
            false
        } else {
            seen.push(key);
            true
        }
    });
    let rule = format!(
        "AIC = χ² + 2k with the uncertainties known; forms within ΔAIC ≤ {margin} of the best are not \
         distinguishable with these experiments{}",
        if screen.is_finite() {
            format!(
                "; a swap whose first-order ΔAIC exceeds {margin} by more than max({screen}, the first-order \
                 error on the effect it replaces) is not refitted{}",
                match coarse {
                    Some(n) => format!(
                        ", and one whose coarse fit ({n} Levenberg-Marquardt iterations, no refinement) \
                         lies as far out is not fitted in full"
                    ),
                    None => String::new(),
                }
            )
        } else {
            String::new()
        }
    );
    Ok((
        RivalReport {
            rule,
            margin,
            best: me,
            rivals,
            rejected,
            skipped,
            screened,
            established,
            open,
            conclusion,
            points_evaluated: book.points() - points_before,
        },
        better,
    ))
}

/// The screen's verdict on a swap whose first-order χ² is `first_order`
/// (none: not screened): screened out when its predicted ΔAIC exceeds the
/// margin by more than the tolerance.
fn screened_out(
    first_order: Option<f64>,
    swapped: &crate::model_spec::ModelSpec,
    change: &str,
    best_aic: f64,
    margin: f64,
    tolerance: f64,
) -> Option<Screened> {
    let delta = first_order? + 2.0 * swapped.free.len() as f64 - best_aic;
    (delta > margin + tolerance).then(|| Screened {
        effects: swapped.effects.clone(),
        change: change.to_string(),
        predicted_delta_aic: delta,
        tolerance,
    })
}

/// The fit of a swapped form: with `coarse` iterations and a finite
/// `within`, the coarse fit first, and the full fit (from the coarse fit's
/// point) only when the coarse fit is incomplete and its ΔAIC lies within
/// `within`; an incomplete coarse fit beyond it is returned marked so. An
/// infinite `within` (no screen, or a screen that cannot be trusted) would
/// pass every coarse fit on: the form is then fitted in full at once. A coarse fit
/// stands for its form in the book only when complete: a later use of the
/// form (adopted as better, a removal test) otherwise fits it in full.
fn fit_swap(
    book: &mut FitBook<'_>,
    swapped: &crate::model_spec::ModelSpec,
    change: String,
    coarse: Option<usize>,
    best_aic: f64,
    within: f64,
) -> Result<(Rival, FitReport), DiscoveryError> {
    let Some(iterations) = coarse.filter(|_| within.is_finite()) else {
        let f = book.fit(swapped)?;
        return Ok((Rival::of(&f, change), f));
    };
    let (c, complete) = book.coarse_fit(swapped, iterations)?;
    let rival = Rival::of(&c, change.clone());
    if complete {
        return Ok((rival, c));
    }
    if rival.aic - best_aic > within {
        return Ok((Rival { coarse: true, ..rival }, c));
    }
    let f = book.fit(&c.model)?;
    Ok((Rival::of(&f, change), f))
}

fn conclusion(
    best: &Rival,
    rivals: &[Rival],
    established: &[String],
    open: &[String],
    margin: f64,
) -> String {
    if rivals.is_empty() {
        return format!(
            "No other form comes within {margin} AIC of {}: every swap or removal of an added effect fits \
             worse{}.",
            describe(&best.effects),
            if established.is_empty() {
                String::new()
            } else {
                format!(" (established: {})", established.join(", "))
            }
        );
    }
    let list: Vec<String> =
        rivals.iter().map(|r| format!("{} (ΔAIC {:+.1})", describe(&r.effects), r.delta_aic)).collect();
    format!(
        "Not distinguishable with these experiments: {} and {}. Established (in every one of them): {}. Open: {}.",
        describe(&best.effects),
        list.join(", "),
        if established.is_empty() { "none".into() } else { established.join(", ") },
        open.join(", ")
    )
}
