//! The two-hidden-effects study of `docs/guides/discover.md`: every pair of the
//! built-in candidates hidden at once in the five-experiment plan, twenty
//! noise seeds each, on the closed-form surrogate; prints one markdown row
//! per pair (how often the final set of effects equals the truth, and what
//! the misses ended with), then the false-alarm and power counts.
//!
//! Run: `cargo run --release -p discovery --example two_effects_study`.

use std::path::Path;

use discovery::synth::{synth, Plan};
use discovery::{discover, ClosedForm, DiscoverOptions, ModelSpec, Noise, Registry};

fn main() {
    let reg = Registry::new();
    let plan: Plan = calibration::read_json(Path::new("data/discovery/plan_five_test.json")).expect("plan");
    let base = ModelSpec::load(Path::new("data/discovery/base_model_soft_fit.json"), &reg).expect("base");
    let sim = ClosedForm::default();
    let hidden = [
        ("jkr", 2.0),
        ("wall_friction", -0.25),
        ("polydispersity", 0.3),
        ("capillary_bridge", 0.03),
        ("plasticity", 0.4),
    ];
    let sorted = |mut v: Vec<String>| {
        v.sort();
        v
    };
    let start = std::time::Instant::now();
    println!("| hidden | right (of 20) | rivals reported | misses (seed: final added effects) |\n|---|---|---|---|");
    for i in 0..hidden.len() {
        for j in (i + 1)..hidden.len() {
            let ((a, va), (b, vb)) = (hidden[i], hidden[j]);
            let truth = base
                .with_effect(&reg.effect(a).expect("a"), va)
                .and_then(|m| m.with_effect(&reg.effect(b).expect("b"), vb))
                .expect("truth");
            let (mut right, mut rivals, mut misses) = (0, 0, Vec::new());
            for seed in 500..520 {
                let data = synth(&sim, &truth, &plan, seed, &Noise::default(), &reg).expect("synth");
                let r = discover(&sim, &data, &base, &reg, &DiscoverOptions::default()).expect("discover");
                rivals += r.rivals.as_ref().is_some_and(|x| !x.rivals.is_empty()) as u32;
                if sorted(r.model.effects.clone()) == sorted(truth.effects.clone()) {
                    right += 1;
                } else {
                    let added: Vec<String> =
                        r.model.effects.iter().filter(|e| !base.effects.contains(e)).cloned().collect();
                    misses.push(format!("{seed}: {}", added.join("+")));
                }
            }
            println!("| {a} {va} + {b} {vb} | {right} | {rivals} | {} |", misses.join("; "));
        }
    }
    let count = |truth: &ModelSpec, n: u64| {
        (0..n)
            .filter(|k| {
                let data = synth(&sim, truth, &plan, 2000 + k, &Noise::default(), &reg).expect("synth");
                let r = discover(&sim, &data, &base, &reg, &DiscoverOptions::default()).expect("discover");
                r.model.effects.len() > base.effects.len()
            })
            .count()
    };
    println!("\nnull: {} of 400 data sets gained an effect", count(&base, 400));
    for (e, v) in [("plasticity", 0.05), ("wall_friction", -0.05), ("jkr", 0.2)] {
        let weak = base.with_effect(&reg.effect(e).expect("e"), v).expect("weak");
        println!("weak {e} {v}: found in {} of 200", count(&weak, 200));
    }
    println!("\n{:.1} s", start.elapsed().as_secs_f64());
}
