//! A user-defined contact effect, written outside our crates: a liquid
//! bridge of constant strength that forms when two particles touch and
//! ruptures when their gap exceeds a rupture distance.
//!
//! It shows the whole extension path: implement [`ContactLaw`], say how far
//! it reaches ([`ContactLaw::max_gap`], so the engine's broad phase finds
//! pairs across the gap), keep state in a user bit of the history, and stack
//! it after the standard model: `(HertzMindlinJkr, ConstantBridge)`.

use dem_contact::{ContactContext, ContactLaw, PairConstants, FLAG_USER_FIRST};

/// History bit: the bridge exists.
pub const FLAG_BRIDGE: u32 = FLAG_USER_FIRST;

/// A bridge pulling with `force` newtons until the gap exceeds `rupture_gap`.
#[derive(Debug, Clone, Copy)]
pub struct ConstantBridge {
    /// Attraction (N).
    pub force: f64,
    /// Gap at which the bridge breaks (m).
    pub rupture_gap: f64,
}

impl ContactLaw for ConstantBridge {
    fn max_gap(&self, _pair: &PairConstants, _r_eff: f64) -> f64 {
        self.rupture_gap
    }

    fn evaluate(&self, ctx: &mut ContactContext<'_>) {
        let delta = ctx.geometry.overlap;
        if delta >= 0.0 {
            ctx.history.flags |= FLAG_BRIDGE;
        } else if delta < -self.rupture_gap {
            ctx.history.flags &= !FLAG_BRIDGE;
        }
        if ctx.history.flags & FLAG_BRIDGE != 0 {
            ctx.forces.normal_elastic -= self.force;
            ctx.forces.interacting = true;
        }
    }
}

use dem_contact::{HertzMindlinJkr, Material, PairCoefficients, Vec3};
use dem_engine::{Domain, EngineError, MaterialTable, ParticleSpec, SimConfig, Simulation};

/// Two touching spheres flying apart at 5 cm/s each, no gravity; returns
/// their gap after 0.05 s, with the bridge stacked on the standard model
/// or without it.
pub fn separation_after(bridge: Option<ConstantBridge>) -> Result<f64, EngineError> {
    let config = SimConfig {
        domain: Domain { min: [-0.05; 3], max: [0.05; 3], periodic: [false; 3] },
        gravity: Vec3::zeros(),
        ..SimConfig::default()
    };
    let table = MaterialTable::single(Material::default(), PairCoefficients::default());
    let r = 2.5e-3;
    let mut a = ParticleSpec::at_rest(Vec3::new(-r, 0.0, 0.0), r, 0);
    let mut b = ParticleSpec::at_rest(Vec3::new(r, 0.0, 0.0), r, 0);
    a.velocity = Vec3::new(-0.05, 0.0, 0.0);
    b.velocity = Vec3::new(0.05, 0.0, 0.0);
    let gap = |p: &dem_engine::Particles| (p.position[0] - p.position[1]).norm() - 2.0 * r;
    match bridge {
        Some(bridge) => {
            let mut sim = Simulation::new(config, (HertzMindlinJkr::default(), bridge), table)?;
            sim.add_particles(&[a, b])?;
            sim.run_until(0.05)?;
            Ok(gap(sim.particles()))
        }
        None => {
            let mut sim = Simulation::new(config, HertzMindlinJkr::default(), table)?;
            sim.add_particles(&[a, b])?;
            sim.run_until(0.05)?;
            Ok(gap(sim.particles()))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bridge_holds_particles_together_below_rupture() {
        let free = separation_after(None).unwrap();
        // Without the bridge they separate at 0.1 m/s: about 5 mm in 0.05 s.
        assert!(free > 4e-3, "free gap {free}");
        // A 2 mN bridge on 0.11 g particles stops 5 cm/s within the rupture
        // gap (energy: ½·m*·v² = 6.8e-8 J < F·d = 1e-6 J), so they stay bound.
        let bound = separation_after(Some(ConstantBridge { force: 2e-3, rupture_gap: 5e-4 })).unwrap();
        assert!(bound < 5e-4, "bound gap {bound}");
        // A weak bridge ruptures and lets them go.
        let weak = separation_after(Some(ConstantBridge { force: 1e-5, rupture_gap: 5e-4 })).unwrap();
        assert!(weak > 3e-3, "weak gap {weak}");
    }
}
