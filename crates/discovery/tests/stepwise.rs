//! Stepwise selection both ways, rival forms and the experiment that tells
//! them apart, on the closed-form surrogate (`discovery::closed_form`),
//! where the truth is exact and a whole `discover` costs milliseconds.
//! The full study behind these checks (ten pairs, twenty seeds) is in
//! `docs/guides/discover.md`.

use std::path::Path;

use discovery::synth::{synth, Plan};
use discovery::*;
use statrs::distribution::{Binomial, DiscreteCDF};

fn plan(file: &str) -> Plan {
    let p: Plan = calibration::read_json(Path::new(&format!("../../data/discovery/{file}"))).unwrap();
    p.validate(file).unwrap();
    p
}

fn base(reg: &Registry) -> ModelSpec {
    ModelSpec::load(Path::new("../../data/discovery/base_model_soft_fit.json"), reg).unwrap()
}

fn sorted(mut v: Vec<String>) -> Vec<String> {
    v.sort();
    v
}

/// Two effects hidden at once in the five-experiment plan (two collapse
/// boxes, a shear box, a wall friction test, an oedometer): the final set
/// of effects equals the truth in at least 9 of 10 noise seeds for every
/// pair, and no final model keeps an effect at its off value. The JKR and
/// bridge pair is the one whose signatures resemble each other (both are
/// cohesion: the base fit scores them T = 193 and 190 in seed 6), and EEPA
/// a third.
#[test]
fn two_hidden_effects_are_both_found_and_nothing_else_kept() {
    let reg = Registry::new();
    let (plan, base) = (plan("plan_five_test.json"), base(&reg));
    let sim = ClosedForm::default();
    // JKR with plasticity: EEPA, plastic adhesion in one law, comes in
    // first; the rival search's two-for-one swap puts the pair back.
    let pairs = [
        (("jkr", 2.0), ("plasticity", 0.4)),
        (("wall_friction", -0.25), ("plasticity", 0.4)),
        (("jkr", 2.0), ("capillary_bridge", 0.03)),
        (("wall_friction", -0.25), ("capillary_bridge", 0.03)),
    ];
    for ((a, va), (b, vb)) in pairs {
        let truth = base
            .with_effect(&reg.effect(a).unwrap(), va)
            .unwrap()
            .with_effect(&reg.effect(b).unwrap(), vb)
            .unwrap();
        let mut right = 0;
        let mut misses = Vec::new();
        for seed in 500..510 {
            let data = synth(&sim, &truth, &plan, seed, &Noise::default(), &reg).unwrap();
            let r = discover(&sim, &data, &base, &reg, &DiscoverOptions::default()).unwrap();
            if sorted(r.model.effects.clone()) == sorted(truth.effects.clone()) {
                right += 1;
            } else {
                misses.push(format!("seed {seed}: {:?} ({:?})", r.model.effects, r.moves()));
            }
            let last = r.steps.last().unwrap();
            for p in &last.fit.free {
                let effect = reg.effects().into_iter().find(|e| e.parameter == p.parameter);
                if effect.is_some_and(|e| !base.effects.contains(&e.name)) {
                    assert!(
                        p.value.abs() > 1e-3 * (p.range.1 - p.range.0),
                        "{a}+{b}, seed {seed}: {} kept at its off value ({})",
                        p.parameter,
                        p.value
                    );
                }
            }
            // Each true effect's presence is stated in σ, and it is large.
            for e in [a, b] {
                if let Some(t) = r.presence.iter().find(|t| t.effect == e) {
                    assert!(t.sigma > 3.0 && t.needed, "{a}+{b}, seed {seed}: {t:?}");
                }
            }
        }
        assert!(right >= 9, "{a}+{b}: {right}/10 right; {misses:?}");
    }
}

/// An effect added on the way that the data no longer need is removed,
/// with its reason. Slick walls and plasticity hidden together: in these
/// two seeds a third effect passes the score test at the 5 % level after
/// both true ones are in (a chance the level allows), is added, and its
/// removal test takes it out again.
#[test]
fn an_effect_the_data_no_longer_need_is_removed_with_its_reason() {
    let reg = Registry::new();
    let (plan, base) = (plan("plan_five_test.json"), base(&reg));
    let sim = ClosedForm::default();
    let truth = base
        .with_effect(&reg.effect("wall_friction").unwrap(), -0.25)
        .unwrap()
        .with_effect(&reg.effect("plasticity").unwrap(), 0.4)
        .unwrap();
    for (seed, spurious) in [(1390, "jkr"), (3075, "capillary_bridge")] {
        let data = synth(&sim, &truth, &plan, seed, &Noise::default(), &reg).unwrap();
        let r = discover(&sim, &data, &base, &reg, &DiscoverOptions::default()).unwrap();
        let moves = r.moves();
        assert!(
            moves.contains(&format!("+{spurious}")) && moves.contains(&format!("-{spurious}")),
            "{moves:?}"
        );
        assert_eq!(sorted(r.model.effects.clone()), sorted(truth.effects.clone()), "{moves:?}");
        let step = r.steps.iter().find(|s| s.removed.as_deref() == Some(spurious)).unwrap();
        let t = step.removal.iter().find(|t| t.effect == spurious).unwrap();
        assert!(!t.needed && t.p_adjusted >= 0.05 || t.at_off, "{t:?}");
        assert!(step.why.contains("no longer needed"), "{}", step.why);
        // The true effects were tested in the same round and kept.
        assert!(step.removal.iter().filter(|t| t.effect != spurious).all(|t| t.needed), "{:?}", step.removal);
        // It never came back.
        assert_eq!(moves.iter().filter(|m| **m == format!("+{spurious}")).count(), 1, "{moves:?}");
    }
}

/// Two rival explanations that fit equally: a heap read as two numbers
/// (angle and run-out), where a liquid bridge and JKR each reproduce both
/// exactly (EEPA does not: its plastic contacts dissipate, and the run-out
/// shows it). The report lists both as not distinguishable, names neither as
/// established, and proposes an experiment; synthetic data for the
/// proposed experiment, added to the set, resolve the tie to the truth.
#[test]
fn rivals_are_listed_and_the_proposed_experiment_resolves_them() {
    let reg = Registry::new();
    let base = base(&reg);
    let sim = ClosedForm::default();
    let truth = base.with_effect(&reg.effect("capillary_bridge").unwrap(), 0.03).unwrap();
    let data = synth(&sim, &truth, &plan("plan_heap_scalars_test.json"), 1, &Noise::default(), &reg).unwrap();
    let opts = DiscoverOptions::default();
    let r = discover(&sim, &data, &base, &reg, &opts).unwrap();
    let rv = r.rivals.as_ref().expect("rivals searched");
    let forms: Vec<Vec<String>> =
        std::iter::once(&rv.best).chain(&rv.rivals).map(|x| sorted(x.effects.clone())).collect();
    for e in ["capillary_bridge", "jkr"] {
        assert!(
            forms.iter().any(|f| f.contains(&e.to_string())),
            "{e} among the indistinguishable forms: {}",
            rv.conclusion
        );
        assert!(rv.open.contains(&e.to_string()), "{e} open: {}", rv.conclusion);
    }
    assert!(rv.established.is_empty(), "{}", rv.conclusion);
    assert!(rv.conclusion.starts_with("Not distinguishable"), "{}", rv.conclusion);
    assert!(rv.rivals.iter().all(|x| x.delta_aic <= rv.margin));
    // The proposals: the top one separates the pair by several σ, and its
    // refitted separation never exceeds the one at fixed parameters.
    let top = r.proposals.first().expect("an experiment proposed");
    assert!(top.sigma > 3.0, "{top:?}");
    assert!(r.proposals.iter().flat_map(|p| &p.pairs).all(|q| q.sigma <= q.fixed_sigma + 1e-9));
    assert!(r.proposals.windows(2).all(|w| w[0].sigma >= w[1].sigma));
    // Measure it (synthetically, from the truth) and search again.
    let extra =
        synth(&sim, &truth, &Plan { experiments: vec![top.experiment.clone()] }, 2, &Noise::default(), &reg)
            .unwrap();
    let mut both = data.clone();
    both.experiments.extend(extra.experiments);
    let r2 = discover(&sim, &both, &base, &reg, &opts).unwrap();
    assert_eq!(sorted(r2.model.effects.clone()), sorted(truth.effects.clone()), "{:?}", r2.moves());
    let rv2 = r2.rivals.as_ref().unwrap();
    assert!(rv2.rivals.is_empty(), "{}", rv2.conclusion);
    assert_eq!(rv2.established, vec!["capillary_bridge".to_string()]);
    assert!(r2.proposals.is_empty());
}

/// The first-order screen and the coarse fit of the rival search cost
/// less and lose no rival: on the two-effect data of the five-experiment
/// plan and on the tie of the heap scalars, the default search (screen
/// and coarse fits), the screen alone and the search that fits every swap
/// in full report the same rivals (within the margin); the screen costs
/// fewer simulation points than the full search, and the coarse fits
/// fewer than the screen alone where they reject a swap (two-effect data:
/// 113, 145 and 378 points); every form screened out or rejected on its
/// coarse fit is beyond the margin when fitted in full.
#[test]
fn the_rival_screen_loses_no_rival_and_costs_less() {
    let reg = Registry::new();
    let base = base(&reg);
    let sim = ClosedForm::default();
    let two = base
        .with_effect(&reg.effect("jkr").unwrap(), 2.0)
        .unwrap()
        .with_effect(&reg.effect("capillary_bridge").unwrap(), 0.03)
        .unwrap();
    let tie = base.with_effect(&reg.effect("capillary_bridge").unwrap(), 0.03).unwrap();
    let cases = [(two, "plan_five_test.json", 503), (tie, "plan_heap_scalars_test.json", 1)];
    let mut screened_total = 0;
    let mut coarse_total = 0;
    for (truth, file, seed) in cases {
        let data = synth(&sim, &truth, &plan(file), seed, &Noise::default(), &reg).unwrap();
        let screened = discover(&sim, &data, &base, &reg, &DiscoverOptions::default()).unwrap();
        let no_coarse = DiscoverOptions { rival_coarse_iterations: None, ..Default::default() };
        let screen_only = discover(&sim, &data, &base, &reg, &no_coarse).unwrap();
        let full_opts =
            DiscoverOptions { rival_screen: None, rival_coarse_iterations: None, ..Default::default() };
        let full = discover(&sim, &data, &base, &reg, &full_opts).unwrap();
        let (a, b) = (screened.rivals.as_ref().unwrap(), full.rivals.as_ref().unwrap());
        let c = screen_only.rivals.as_ref().unwrap();
        let forms = |r: &RivalReport| -> Vec<Vec<String>> {
            let mut v: Vec<Vec<String>> = r.rivals.iter().map(|x| sorted(x.effects.clone())).collect();
            v.sort();
            v
        };
        assert_eq!(forms(a), forms(b), "{file}: {} / {}", a.conclusion, b.conclusion);
        assert_eq!(forms(c), forms(b), "{file}: {} / {}", c.conclusion, b.conclusion);
        assert!(b.screened.is_empty());
        assert!(b.rejected.iter().chain(&c.rejected).all(|r| !r.coarse));
        assert!(
            c.points_evaluated < b.points_evaluated,
            "{file}: {} vs {}",
            c.points_evaluated,
            b.points_evaluated
        );
        // The coarse fits pay where they reject: a swap they pass costs its
        // coarse fit more (the tie's EEPA swap, within the tolerance).
        let coarse_rejections = a.rejected.iter().filter(|r| r.coarse).count();
        if coarse_rejections > 0 {
            assert!(
                a.points_evaluated < c.points_evaluated,
                "{file}: {} (coarse) vs {} (screen)",
                a.points_evaluated,
                c.points_evaluated
            );
        }
        for r in a.rejected.iter().filter(|r| r.coarse) {
            let full_fit = b
                .rejected
                .iter()
                .find(|x| sorted(x.effects.clone()) == sorted(r.effects.clone()))
                .unwrap_or_else(|| panic!("{file}: {:?} fitted by the full search", r.effects));
            assert!(
                full_fit.delta_aic > b.margin,
                "{file}: {:?} coarse at ΔAIC {}",
                r.effects,
                full_fit.delta_aic
            );
            coarse_total += 1;
        }
        for s in &a.screened {
            let refitted = b
                .rejected
                .iter()
                .find(|r| sorted(r.effects.clone()) == sorted(s.effects.clone()))
                .unwrap_or_else(|| panic!("{file}: {:?} refitted by the full search", s.effects));
            assert!(
                refitted.delta_aic > b.margin,
                "{file}: {:?} screened at ΔAIC {}",
                s.effects,
                refitted.delta_aic
            );
        }
        screened_total += a.screened.len();
    }
    assert!(screened_total > 0, "the screen ruled nothing out");
    assert!(coarse_total > 0, "the coarse fits rejected nothing");
}

/// The false-alarm rate of the whole path (score tests, confirming refits,
/// removal and rival search) on 400 null data sets stays within the
/// nominal 5 %: the count of data sets whose final model gained an effect
/// is not above the 99 % point of Binomial(400, 0.05), and not zero (the
/// path is not blind). Its power on a weak hidden effect (plasticity 0.05,
/// an eighth of the engine demo's) is far above the level.
#[test]
fn the_whole_path_keeps_its_level_and_has_power() {
    let reg = Registry::new();
    let (plan, base) = (plan("plan_five_test.json"), base(&reg));
    let sim = ClosedForm::default();
    let rate = |truth: &ModelSpec, n: u64| {
        (0..n)
            .filter(|k| {
                let data = synth(&sim, truth, &plan, 2000 + k, &Noise::default(), &reg).unwrap();
                let r = discover(&sim, &data, &base, &reg, &DiscoverOptions::default()).unwrap();
                r.model.effects.len() > base.effects.len()
            })
            .count() as u64
    };
    let n = 400;
    let alarms = rate(&base, n);
    let null = Binomial::new(0.05, n).unwrap();
    let upper = (0..=n).find(|&k| null.cdf(k) >= 0.99).unwrap();
    assert!(alarms <= upper, "{alarms} false alarms in {n} null data sets (99 % point {upper})");
    assert!(alarms > 0, "no alarm at all in {n} null data sets: the path is blind");
    let weak = base.with_effect(&reg.effect("plasticity").unwrap(), 0.05).unwrap();
    let m = 200;
    let found = rate(&weak, m);
    // Under the level alone the count would be Binomial(200, 0.05);
    // its 99.9 % point is far below what the weak effect gives.
    let at_level = Binomial::new(0.05, m).unwrap();
    let bound = (0..=m).find(|&k| at_level.cdf(k) >= 0.999).unwrap();
    assert!(found > bound, "weak plasticity found in {found} of {m} (level's 99.9 % point {bound})");
}

/// A measurement set too small for the model: two free parameters and
/// one observation. The search refuses by name (the form, the counts),
/// never a panic or a silent fit of an undetermined model. (Rivals have at
/// most the best form's parameters, a swap as many and a removal fewer, so
/// a set that fits the start can refit every rival; a form that would not
/// is skipped by name in the rival report.)
#[test]
fn a_set_too_small_for_the_model_is_refused_by_name() {
    let reg = Registry::new();
    let sim = ClosedForm::default();
    let one: Plan = serde_json::from_value(serde_json::json!({
        "experiments": [{ "name": "repose", "scenario": "collapse",
                          "observables": [{ "name": "angle_of_repose" }] }]
    }))
    .unwrap();
    let mut base = base(&reg);
    base.free.push(FreeParameter { parameter: "rolling_friction".into(), low: 0.0, high: 0.6 });
    let data = synth(&sim, &base, &one, 4, &Noise::default(), &reg).unwrap();
    let e = discover(&sim, &data, &base, &reg, &DiscoverOptions::default()).unwrap_err().to_string();
    assert!(
        e.contains("starting model") && e.contains("2 free parameters") && e.contains("1 observations"),
        "{e}"
    );
}

/// With JKR and plastic unloading both in the best form, the rival search
/// also weighs EEPA in place of the pair (the law that replaces both): it
/// is listed, refitted or screened, and on data made with the pair it is
/// not a rival.
#[test]
fn eepa_is_weighed_in_place_of_jkr_and_plasticity() {
    let reg = Registry::new();
    let base = base(&reg);
    let sim = ClosedForm::default();
    let truth = base
        .with_effect(&reg.effect("jkr").unwrap(), 2.0)
        .unwrap()
        .with_effect(&reg.effect("plasticity").unwrap(), 0.4)
        .unwrap();
    let data = synth(&sim, &truth, &plan("plan_five_test.json"), 500, &Noise::default(), &reg).unwrap();
    let r = discover(&sim, &data, &base, &reg, &DiscoverOptions::default()).unwrap();
    assert_eq!(sorted(r.model.effects.clone()), sorted(truth.effects.clone()));
    let rv = r.rivals.as_ref().unwrap();
    let change = "eepa in place of jkr + plasticity";
    let listed = rv.rejected.iter().map(|x| &x.change).chain(rv.screened.iter().map(|x| &x.change));
    assert!(listed.clone().any(|c| c == change), "not weighed: {:?}", listed.collect::<Vec<_>>());
    assert!(rv.rivals.iter().all(|x| x.change != change), "{}", rv.conclusion);
}
