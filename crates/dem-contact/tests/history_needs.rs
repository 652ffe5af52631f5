//! Each law's `history_needs` is what it really uses: a contact history
//! with the undeclared optional parts wiped after every step gives the same
//! forces, bit for bit, as a full one; wiping a declared part changes them
//! (so the comparison can fail).

mod common;

use common::{soil_pair, two_spheres};
use dem_contact::*;

/// Forces of a loading-unloading cycle with sliding and rolling, the history
/// passed through `wipe` after each step.
fn cycle<L: ContactLaw>(law: &L, wipe: impl Fn(&mut ContactHistory)) -> Vec<[f64; 7]> {
    let pair = soil_pair(PairCoefficients {
        restitution: 0.3,
        static_friction: 0.5,
        rolling_friction: 0.3,
        surface_energy: 0.5,
    });
    let r = 0.0025;
    let mut h = ContactHistory::default();
    let mut out = Vec::new();
    for k in 0..400 {
        // Overlap up to 0.1 mm and back, sliding sideways, rolling about y.
        let phase = k as f64 / 400.0 * std::f64::consts::PI;
        let delta = 1e-4 * phase.sin() - 1e-6;
        let kin = ContactKinematics {
            v_rel: Vec3::new(0.01 * phase.cos(), 0.002, -1e-4 * phase.cos()),
            omega_rel: Vec3::new(0.0, 2.0 * phase.cos(), 0.1),
        };
        let f = evaluate(law, &pair, two_spheres(r, delta), kin, 1e-5, &mut h);
        wipe(&mut h);
        out.push([
            f.normal_elastic,
            f.normal_damping,
            f.tangential.x,
            f.tangential.y,
            f.torque_i.x,
            f.torque_i.y,
            f.torque_i.z,
        ]);
    }
    out
}

fn keep_only(needs: HistoryNeeds) -> impl Fn(&mut ContactHistory) {
    move |h: &mut ContactHistory| {
        if !needs.rolling {
            h.rolling = Vec3::zeros();
        }
        if !needs.max_overlap {
            h.max_overlap = 0.0;
        }
    }
}

fn check<L: ContactLaw>(name: &str, law: L) {
    let needs = law.history_needs();
    let full = cycle(&law, |_| {});
    assert_eq!(full, cycle(&law, keep_only(needs)), "{name}: declared {needs:?} but uses more");
    if needs.rolling {
        let wiped = cycle(&law, keep_only(HistoryNeeds { rolling: false, ..needs }));
        assert_ne!(full, wiped, "{name}: declares a rolling spring it does not use");
    }
    if needs.max_overlap {
        let wiped = cycle(&law, keep_only(HistoryNeeds { max_overlap: false, ..needs }));
        assert_ne!(full, wiped, "{name}: declares a largest overlap it does not use");
    }
}

#[test]
fn every_built_in_law_declares_what_it_uses() {
    check("Hertz-Mindlin + JKR + constant torque", HertzMindlinJkr::default());
    check("no rolling", HertzMindlinJkr { rolling: RollingResistance::None, ..Default::default() });
    let epsd =
        HertzMindlinJkr { rolling: RollingResistance::Epsd(EpsdParams::default()), ..Default::default() };
    assert!(epsd.history_needs().rolling);
    check("EPSD rolling", epsd);
    let plastic = HertzMindlinJkr { plastic: PlasticUnloading { ratio: 0.5 }, ..Default::default() };
    assert!(plastic.history_needs().max_overlap);
    check("plastic unloading", plastic);
    check(
        "capillary bridge",
        HertzMindlinJkr {
            capillary: CapillaryBridge { volume_ratio: 0.01, ..Default::default() },
            ..Default::default()
        },
    );
    check("a tuple stack", (HertzNormal, Jkr::default(), PlasticUnloading { ratio: 0.3 }, MindlinTangential));
    assert_eq!(HertzMindlinJkr::default().history_needs(), HistoryNeeds::NONE);
}

#[test]
fn a_law_that_does_not_say_gets_everything() {
    struct Quiet;
    impl ContactLaw for Quiet {
        fn evaluate(&self, _ctx: &mut ContactContext<'_>) {}
    }
    assert_eq!(Quiet.history_needs(), HistoryNeeds::ALL);
    assert_eq!((HertzNormal, Quiet).history_needs(), HistoryNeeds::ALL);
}
