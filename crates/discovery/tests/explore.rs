use discovery::*;
use std::path::Path;

#[test]
fn explore() {
    let reg = Registry::new();
    let plan: synth::Plan =
        calibration::read_json(Path::new("../../data/discovery/plan_example.json")).unwrap();
    let base = ModelSpec::load(Path::new("../../data/discovery/base_model.json"), &reg).unwrap();
    let sim = ClosedForm::default();
    let truths = [
        ("rolling_resistance", 0.15),
        ("jkr", 2.0),
        ("wall_friction", 0.25),
        ("polydispersity", 0.3),
        ("capillary_bridge", 0.03),
        ("plasticity", 0.4),
    ];
    for seed in 0..3u64 {
        let set = synth::synth(&sim, &base, &plan, seed, &Noise::default(), &reg).unwrap();
        let f = fit(&sim, &set, &base, &reg, &FitOptions::default()).unwrap();
        let d = diagnose::diagnose(
            &sim,
            &set,
            &diagnose::Baseline::from_fit(&f),
            &reg,
            &DiagnoseOptions::default(),
        )
        .unwrap();
        println!(
            "null seed {seed}: chi2/dof {:.2} detected {:?} top {} p {:.3}",
            f.comparison.chi2_per_dof, d.detected, d.ranked[0].effect.name, d.ranked[0].p_adjusted
        );
    }
    for (name, v) in truths {
        let e = reg.effect(name).unwrap();
        let mut truth = base.with_effect(&e, v).unwrap();
        truth.parameters.insert("static_friction".into(), 0.5);
        let set = synth::synth(&sim, &truth, &plan, 7, &Noise::default(), &reg).unwrap();
        let r = discover(&sim, &set, &base, &reg, &DiscoverOptions::default()).unwrap();
        let s0 = &r.steps[0];
        println!(
            "{name}: base chi2/dof {:.2}; ranked {:?}",
            s0.fit.comparison.chi2_per_dof,
            s0.diagnosis
                .ranked
                .iter()
                .map(|t| format!(
                    "{} {:.1} p{:.1e} d{:.2}",
                    t.effect.name, t.statistic, t.p_adjusted, t.distinct_fraction
                ))
                .collect::<Vec<_>>()
        );
        for s in &r.steps {
            println!(
                "   effects {:?} chi2/dof {:.2} added {:?} free {:?}",
                s.effects,
                s.fit.comparison.chi2_per_dof,
                s.added,
                s.fit
                    .free
                    .iter()
                    .map(|p| format!("{}={:.3}±{:.3}", p.parameter, p.value, p.se))
                    .collect::<Vec<_>>()
            );
        }
    }
}
