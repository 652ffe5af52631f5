//! The tutorial's user effect (`docs/guides/user-effect.md`): soil
//! sticking to walls. Wet soil adheres to a steel opener or a PMMA floor
//! while the soil itself may be dry and loose, an effect none of the
//! built-in candidates has: they act between particles (JKR, liquid
//! bridges) or change the wall's friction, not its adhesion.
//!
//! Two steps make it a candidate of `discover`:
//! 1. the physics, a [`ContactLaw`]: a constant attraction `k·r` on a
//!    particle touching a wall (radius_j infinite), k in N/m;
//! 2. the description, a [`UserEffect`]: its name, its parameter, the
//!    probe size and range, and the law at a parameter value.
//!
//! Register it (`Registry::register`) and every comparison, fit, diagnosis
//! and discover run can use it; runs with it are cached under its name and
//! value like any other.

use dem_contact::{ContactContext, ContactLaw};
use discovery::{EffectInfo, UserEffect};

/// A particle touching a wall is pulled onto it with `k·r_i` newtons.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallAdhesion {
    /// Adhesion per unit particle radius (N/m); 0 is off.
    pub k: f64,
}

impl ContactLaw for WallAdhesion {
    fn evaluate(&self, ctx: &mut ContactContext<'_>) {
        let g = &ctx.geometry;
        if self.k <= 0.0 || g.radius_j.is_finite() || g.overlap <= 0.0 {
            return;
        }
        let f = self.k * g.radius_i;
        ctx.forces.normal_elastic -= f;
        // The adhesion presses the particle on the wall like a load.
        ctx.forces.friction_load += f;
        ctx.forces.interacting = true;
    }
}

/// [`WallAdhesion`] as a candidate effect.
#[derive(Debug, Clone, Copy, Default)]
pub struct WallAdhesionEffect;

impl UserEffect for WallAdhesionEffect {
    fn info(&self) -> EffectInfo {
        EffectInfo {
            name: "wall_adhesion".into(),
            parameter: "wall_adhesion".into(),
            unit: "N/m".into(),
            // Wet clay adheres to steel or PMMA with 1-5 kPa; over a
            // particle's cross-section πr² at r = 2.5 mm that is 20-100 mN,
            // k = F/r ≈ 8-40 N/m (a particle weighs ~1 mN, k ≈ 0.4 N/m).
            probe: 5.0,
            range: (0.0, 50.0),
            two_sided: false,
            about: "soil adhering to walls with a force k·r (user effect from the tutorial)".into(),
            // It adds to any other effect; it replaces none.
            excludes: Vec::new(),
        }
    }

    fn law(&self, value: f64) -> Box<dyn ContactLaw> {
        Box::new(WallAdhesion { k: value })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use dem_contact::{
        evaluate, ContactGeometry, ContactHistory, ContactKinematics, Material, PairCoefficients,
        PairConstants, Vec3,
    };

    #[test]
    fn pulls_only_on_walls_and_only_in_contact() {
        let pair = PairConstants::new(&Material::default(), &Material::pmma(), &PairCoefficients::default())
            .unwrap();
        let law = WallAdhesion { k: 0.4 };
        let r = 2.5e-3;
        let wall = ContactGeometry::new(1e-6, Vec3::z(), r, f64::INFINITY, 1e-4, f64::INFINITY);
        let f =
            evaluate(&law, &pair, wall, ContactKinematics::default(), 1e-6, &mut ContactHistory::default());
        assert_eq!(f.normal_elastic, -0.4 * r);
        let sphere = ContactGeometry::new(1e-6, Vec3::z(), r, r, 1e-4, 1e-4);
        let f =
            evaluate(&law, &pair, sphere, ContactKinematics::default(), 1e-6, &mut ContactHistory::default());
        assert_eq!(f.normal_elastic, 0.0);
        let gap = ContactGeometry::new(-1e-6, Vec3::z(), r, f64::INFINITY, 1e-4, f64::INFINITY);
        let f =
            evaluate(&law, &pair, gap, ContactKinematics::default(), 1e-6, &mut ContactHistory::default());
        assert!(!f.interacting);
    }
}
