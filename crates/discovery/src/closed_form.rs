//! A closed-form stand-in for the engine: smooth, cheap formulas that give
//! every scenario's observables from the parameters, with seeded scatter.
//!
//! It exists to test the statistics (fit, score tests, the discover loop,
//! false-alarm rates) on many data sets in milliseconds, where the truth
//! is known exactly, as `calibration::SyntheticAngle` does for the
//! calibration pipeline. Its formulas are not a soil model to trust; they
//! are chosen so that each effect leaves the kind of signature the real
//! one does (documented per effect in `docs/guides/discover.md`):
//!
//! * friction μ raises the internal friction everywhere,
//!   tan φ = 0.3 + 0.5μ/(1 + μ); rolling friction μ_r mostly steepens
//!   free-surface flow, +1.2μ_r/(1 + 3μ_r) in a heap but +0.2μ_r/(1 + 3μ_r)
//!   in the shear box, and makes the heap surface concave;
//! * JKR (γ) adds a cohesion that grows with the normal stress,
//!   c_J = 6 kPa·γ·(σ/100 kPa)^{1/2}, so it is weak in a heap and strong
//!   in the shear box, and a little friction (0.04γ);
//! * EEPA (Δγ) adds a cohesion c_E = 2 kPa·Δγ·(σ/100 kPa)^{1/3}: its
//!   pull-off grows as √(R δ_max) with the largest overlap, and a Hertz
//!   overlap as σ^{2/3}; so it bends the shear box's yield line less than
//!   JKR's √σ and is relatively stronger in a heap; its contacts are
//!   plastic at `eepa_plasticity_ratio` whenever it is on (a step at its
//!   off value, as on the engine);
//! * a liquid bridge (v) adds a cohesion independent of stress,
//!   c_B = 3 kPa·(v/0.02)/(1 + v/0.02), strong in a heap (steep convex
//!   crest, short run-out) as well as in the shear box;
//! * wall friction (Δμ_w) steepens a heap in proportion to 1/box width and
//!   adds steel-soil drag on the opener; on the wall friction test's plate
//!   the mobilised coefficient is 0.8(μ + Δμ_w)(1 + 0.5μ_r)/1.05 (spheres
//!   partly roll), with a third of the bridge's cohesion as adhesion;
//! * polydispersity (s) packs the soil denser (packing 0.6 + 0.12s): a
//!   heavier bulk, more draught, a shorter run-out, and interlocking in
//!   the shear box (+0.25s on tan φ there);
//! * elongated grains (dimer spacing s) interlock: +0.8s/(1 + 2s) on the
//!   heap's slope and +0.3s/(1 + 2s) on tan φ in the shear box (rolling
//!   resistance's share in the box is a sixth, the grains' three eighths);
//! * plasticity (λ_p) dissipates: shorter run-out, a furrow that keeps its
//!   shape (deeper), more draught, and friction growing with stress;
//! * in confined compression the strain is a Hertzian elastic part,
//!   1.5(σ/E*)^{2/3} with E* = G/(1 − ν), ν = 0.2, and a rearrangement
//!   part, 2 %·σ/(σ + 20 kPa)·(1 − 0.6 tan φ), less where cohesion holds
//!   the packing; plasticity gives back only (1 − λ_p) of the elastic part
//!   on unloading (and adds 0.3λ_p of it on loading), friction and
//!   cohesion barely change the rebound;
//! * restitution lengthens the run-out; the shear modulus barely matters
//!   outside the compression test.

use seeded_rng::Rng;
use serde::{Deserialize, Serialize};

use crate::measurement::{Experiment, Measured};
use crate::model_spec::ParamSet;
use scenarios::ScenarioKind;

/// The scatter of the surrogate's "simulations" (one standard deviation).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct ClosedFormScatter {
    /// Angles (deg). Default: 0.4.
    pub angle_deg: f64,
    /// Relative scatter of everything else. Default: 0.015.
    pub relative: f64,
}

impl Default for ClosedFormScatter {
    fn default() -> Self {
        Self { angle_deg: 0.4, relative: 0.015 }
    }
}

/// The surrogate.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct ClosedForm {
    /// Seed-to-seed scatter.
    pub scatter: ClosedFormScatter,
}

struct Bulk {
    mu: f64,
    tan_phi: f64,
    tan_heap: f64,
    c_bridge: f64,
    gamma: f64,
    eepa: f64,
    wall: f64,
    packing: f64,
    plastic: f64,
    rolling: f64,
    restitution: f64,
    stiff: f64,
    modulus: f64,
}

const G: f64 = 9.81;

impl Bulk {
    fn new(p: &ParamSet) -> Self {
        let g = |k: &str| p.get(k).copied().unwrap_or(0.0);
        let mu = g("static_friction").max(0.0);
        let mr = g("rolling_friction").max(0.0);
        let v = g("bridge_volume_ratio").max(0.0) / 0.02;
        let gamma = g("surface_energy").max(0.0);
        let eepa = g("eepa_surface_energy").max(0.0);
        // EEPA's contacts are plastic whenever its adhesion is on.
        let plastic = g("plasticity_ratio").max(0.0)
            + if eepa > 0.0 { p.get("eepa_plasticity_ratio").copied().unwrap_or(0.5) } else { 0.0 };
        let spread = g("radius_spread").max(0.0);
        // Elongated grains interlock: steeper heaps, as rolling resistance
        // gives, but a larger share of it in the shear box.
        let grains = g("grain_spacing").max(0.0);
        let interlock = grains / (1.0 + 2.0 * grains);
        let common = 0.3 + 0.5 * mu / (1.0 + mu) + 0.04 * gamma;
        Self {
            mu,
            tan_phi: common + 0.2 * mr / (1.0 + 3.0 * mr) + 0.25 * spread + 0.3 * interlock,
            tan_heap: common + 1.2 * mr / (1.0 + 3.0 * mr) + 0.8 * interlock,
            c_bridge: 3000.0 * v / (1.0 + v) * g("bridge_surface_tension") / 0.072,
            gamma,
            eepa,
            wall: g("wall_friction_offset"),
            packing: 0.6 + 0.12 * spread,
            plastic,
            rolling: mr,
            restitution: g("restitution"),
            stiff: (g("shear_modulus").max(1e3) / 5e7).log10(),
            modulus: g("shear_modulus").max(1e3),
        }
    }

    fn cohesion(&self, sigma: f64) -> f64 {
        let s = sigma.max(0.0) / 1e5;
        self.c_bridge + 6000.0 * self.gamma * s.sqrt() + 2000.0 * self.eepa * s.cbrt()
    }

    fn shear_peak(&self, sigma: f64) -> f64 {
        let tan = self.tan_phi + 0.25 * self.plastic * sigma / 2e5 + 0.05 * self.wall + 0.01 * self.stiff;
        self.cohesion(sigma) + sigma * tan
    }
}

/// The experiment's applied stresses (Pa), or the preset's `default_kpa`.
fn applied_stresses(e: &Experiment, default_kpa: &[f64]) -> Vec<f64> {
    e.conditions.normal_stresses_kpa.as_deref().unwrap_or(default_kpa).iter().map(|s| s * 1e3).collect()
}

/// Confined compression: the elastic and the rearrangement strain at σ.
fn compression_strain(b: &Bulk, sigma: f64) -> (f64, f64) {
    let e_star = b.modulus / (1.0 - 0.2);
    let elastic = 1.5 * (sigma / e_star).powf(2.0 / 3.0);
    let held = 1.0 + b.cohesion(sigma) / sigma.max(1.0);
    let rearranged = 0.02 * sigma / (sigma + 2e4) * (1.0 - 0.6 * b.tan_phi).max(0.05) / held
        * (1.0 - 2.0 * (b.packing - 0.6));
    (elastic, rearranged)
}

/// A heap: crest height, slope, the exponent of its shape.
struct Heap {
    height: f64,
    tan: f64,
    shape: f64,
    runout: f64,
}

fn heap(b: &Bulk, box_width: f64) -> Heap {
    let height = 0.1;
    let weight = b.packing * 1661.0 * G * height;
    let c = b.cohesion(0.5 * weight);
    let tan = b.tan_heap + 1.2 * c / weight + 0.3 * b.wall * (0.1 / box_width) + 0.01 * b.stiff;
    let shape = (1.0 + 0.6 * b.rolling) / (1.0 + 1.5 * b.c_bridge / weight);
    let runout = (height / tan - 0.04).max(0.005)
        * (1.0 + 0.3 * (b.restitution - 0.3))
        * (1.0 - 0.5 * b.plastic)
        * (1.0 - 2.0 * (b.packing - 0.6));
    Heap { height, tan, shape, runout }
}

/// A seed stream per (seed, experiment, observable, station).
fn stream(seed: u64, experiment: &str, observable: &str, station: usize) -> Rng {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in experiment.bytes().chain([0]).chain(observable.bytes()) {
        h = (h ^ b as u64).wrapping_mul(0x1000_0000_01b3);
    }
    Rng::new(seed ^ h ^ (station as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15))
}

impl ClosedForm {
    /// The values of `m` (its stations for a profile) in experiment `e` for
    /// parameters `p` and a seed.
    pub fn observe(&self, p: &ParamSet, e: &Experiment, m: &Measured, seed: u64) -> Vec<f64> {
        let b = Bulk::new(p);
        let stations: Vec<f64> = if m.x.is_empty() { vec![f64::NAN] } else { m.x.clone() };
        let mut out = Vec::with_capacity(stations.len());
        for (k, &x) in stations.iter().enumerate() {
            let exact = self.exact(&b, e, &m.name, x);
            let mut rng = stream(seed, &e.name, &m.name, k);
            let z = rng.normal();
            let sd =
                if m.unit == "deg" { self.scatter.angle_deg } else { self.scatter.relative * exact.abs() };
            out.push(exact + sd * z);
        }
        out
    }

    fn exact(&self, b: &Bulk, e: &Experiment, name: &str, x: f64) -> f64 {
        match e.scenario {
            ScenarioKind::Collapse => {
                let width = e.conditions.box_width_mm.unwrap_or(100.0) * 1e-3;
                let h = heap(b, width);
                match name {
                    "angle_of_repose" => h.tan.atan().to_degrees().min(89.0),
                    "runout_length" => h.runout,
                    _ => {
                        // Surface: crest at the back wall x = 0, toe at the
                        // length the slope reaches.
                        let toe = h.height / h.tan + h.runout;
                        let u = (x / toe).clamp(0.0, 1.0);
                        h.height * (1.0 - u).powf(h.shape)
                    }
                }
            }
            ScenarioKind::Shear => {
                let stresses = applied_stresses(e, &[100.0, 200.0, 300.0, 400.0]);
                let fit = || {
                    let n = stresses.len() as f64;
                    let mx = stresses.iter().sum::<f64>() / n;
                    let taus: Vec<f64> = stresses.iter().map(|&s| b.shear_peak(s)).collect();
                    let my = taus.iter().sum::<f64>() / n;
                    let sxy: f64 = stresses.iter().zip(&taus).map(|(s, t)| (s - mx) * (t - my)).sum();
                    let sxx: f64 = stresses.iter().map(|s| (s - mx).powi(2)).sum();
                    let slope = if sxx > 0.0 { sxy / sxx } else { b.tan_phi };
                    (slope, my - slope * mx)
                };
                match name {
                    "friction_angle" => fit().0.atan().to_degrees(),
                    "cohesion" => fit().1,
                    "cohesion_force" => fit().1 * std::f64::consts::PI * 0.0309 * 0.0309,
                    _ => b.shear_peak(x),
                }
            }
            ScenarioKind::Compression => {
                let stresses = applied_stresses(e, &[50.0, 100.0, 200.0, 400.0]);
                let seat = 0.25 * stresses.iter().copied().fold(f64::INFINITY, f64::min);
                let top = stresses.iter().copied().fold(0.0, f64::max);
                let loading = |s: f64| {
                    let (el, re) = compression_strain(b, s);
                    let (el0, re0) = compression_strain(b, seat);
                    (el - el0) * (1.0 + 0.3 * b.plastic) + (re - re0)
                };
                let rebound = {
                    let (el, _) = compression_strain(b, top);
                    let (el0, _) = compression_strain(b, seat);
                    (el - el0) * (1.0 - b.plastic.min(1.0))
                };
                match name {
                    "max_loading_strain" => loading(top),
                    "rebound_strain" => rebound,
                    "rebound_ratio" => rebound / loading(top),
                    _ => loading(x),
                }
            }
            ScenarioKind::WallFriction => {
                // Spheres partly roll on the plate: the mobilised wall
                // coefficient is below the contact's, less so where rolling
                // resistance locks them.
                let tan_w = 0.8 * (b.mu + b.wall).max(0.0) * (1.0 + 0.5 * b.rolling) / (1.0 + 0.5 * 0.1);
                let adhesion = 0.3 * b.c_bridge;
                match name {
                    "wall_friction_angle" => tan_w.atan().to_degrees(),
                    "wall_adhesion" => adhesion,
                    _ => adhesion + tan_w * x,
                }
            }
            ScenarioKind::Furrow => {
                let d0 = e.conditions.furrow_depth_mm.unwrap_or(90.0) * 1e-3;
                let speed = e.conditions.opener_speed.unwrap_or(1.0);
                let weight = b.packing * 1661.0 * G * d0;
                let c = b.cohesion(weight);
                let depth =
                    d0 * (0.7 + 0.15 * b.tan_phi + 0.1 * c / (c + weight) + 0.15 * b.plastic).min(1.0);
                let width = 0.02 + 2.0 * depth / (b.tan_phi + c / weight).max(0.2) * 0.5;
                match name {
                    "furrow_depth_mean" | "furrow_depth" => depth,
                    "furrow_width_mean" | "furrow_width" => width,
                    "draught_force_mean" => {
                        40.0 * (1.0 + 1.5 * b.tan_phi)
                            * (1.0 + c / 10_000.0)
                            * (1.0 + 0.8 * b.plastic)
                            * (1.0 + 1.2 * b.wall).max(0.1)
                            * (b.packing / 0.6)
                            * speed.powf(0.3)
                    }
                    _ => 10.0 * (1.0 + b.tan_phi) * (b.packing / 0.6) * (1.0 + 0.5 * b.wall).max(0.1),
                }
            }
        }
    }
}
