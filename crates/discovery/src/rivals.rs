//! Other model forms that explain the data as well: each effect the
//! search added, swapped for each candidate the model lacks, and removed;
//! every form within a stated evidence margin of the best is reported as
//! not distinguishable with these experiments.
//!
//! An effect that replaces several others (`EffectInfo::excludes`: EEPA
//! replaces JKR and plastic unloading) is also swapped for all of them at
//! once.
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
        }
    }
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

/// The alternatives to `best`: each effect of `under_test` removed, and
/// swapped for each of `candidates` the form lacks. Returns the report,
/// and a fit of lower AIC than `best` when the search found one.
pub(crate) fn search_rivals(
    book: &mut FitBook<'_>,
    best: &FitReport,
    under_test: &[String],
    candidates: &[String],
    registry: &Registry,
    margin: f64,
) -> Result<(RivalReport, Option<FitReport>), DiscoveryError> {
    let points_before = book.points();
    let mut found: Vec<(Rival, FitReport)> = Vec::new();
    let mut skipped = Vec::new();
    for name in under_test {
        let info = registry
            .effect(name)
            .ok_or_else(|| DiscoveryError::Refused(format!("unknown effect \"{name}\"")))?;
        let reduced = book.fit(&best.model.without_effect(&info)?)?;
        found.push((Rival::of(&reduced, format!("without {name}")), reduced.clone()));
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
            let f = book.fit(&swapped)?;
            found.push((Rival::of(&f, format!("{c} in place of {name}")), f));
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
                    None => {
                        let f = book.fit(&m)?;
                        found.push((Rival::of(&f, change), f));
                    }
                }
            }
        }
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
    let rule = format!(
        "AIC = χ² + 2k with the uncertainties known; forms within ΔAIC ≤ {margin} of the best are not \
         distinguishable with these experiments"
    );
    Ok((
        RivalReport {
            rule,
            margin,
            best: me,
            rivals,
            rejected,
            skipped,
            established,
            open,
            conclusion,
            points_evaluated: book.points() - points_before,
        },
        better,
    ))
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
