//! The soil grain's shape: a sphere, or a clump of equal overlapping
//! spheres (the shape convention of EDEM and LIGGGHTS), of the same volume
//! as the sphere of the scenario's particle radius.
//!
//! A clump's `spacing` is the distance between neighbouring sphere centres
//! over the sphere diameter, in (0, 1): 0 would be one sphere, 1 spheres
//! that only touch. A dimer of spacing s has the aspect ratio 1 + s.
//! Scaling the clump to the sphere's volume keeps the soil's mass, the
//! number of grains and the grain weight of the Bond number as they are
//! for spheres, so that a change of shape changes the shape only.

use dem_contact::{ContactLaw, Vec3};
use dem_engine::{
    random_orientation, ClumpShape, ClumpSpec, ClumpSphere, EngineError, ParticleSpec, Rng, Simulation,
};
use serde::{Deserialize, Serialize};

/// The shape of a soil grain. Default: a sphere.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum GrainShape {
    /// One sphere (the paper's grain).
    #[default]
    Sphere,
    /// Two equal overlapping spheres: an elongated grain of aspect ratio
    /// 1 + spacing.
    Dimer {
        /// Centre distance over sphere diameter, in (0, 0.9].
        spacing: f64,
    },
    /// Three equal spheres on a line: aspect ratio 1 + 2·spacing.
    Trimer {
        /// Centre distance of neighbours over sphere diameter, in (0, 0.9].
        spacing: f64,
    },
    /// Four equal spheres at the corners of a regular tetrahedron: a
    /// compact, angular grain.
    Tetrahedron {
        /// Edge over sphere diameter, in (0, 0.9].
        spacing: f64,
    },
}

impl GrainShape {
    /// Whether the grain is one sphere.
    pub fn is_sphere(&self) -> bool {
        matches!(self, GrainShape::Sphere)
    }

    /// A short name for reports (`sphere`, `dimer 0.5`, …).
    pub fn label(&self) -> String {
        match self {
            GrainShape::Sphere => "sphere".into(),
            GrainShape::Dimer { spacing } => format!("dimer {spacing}"),
            GrainShape::Trimer { spacing } => format!("trimer {spacing}"),
            GrainShape::Tetrahedron { spacing } => format!("tetrahedron {spacing}"),
        }
    }

    /// Checks the spacing; `field` names the grain in the config. A clump
    /// grain needs mono-sized soil (`radius_spread` 0).
    pub fn validate(&self, field: &str, radius_spread: f64) -> Result<(), EngineError> {
        let spacing = match self {
            GrainShape::Sphere => return Ok(()),
            GrainShape::Dimer { spacing }
            | GrainShape::Trimer { spacing }
            | GrainShape::Tetrahedron { spacing } => *spacing,
        };
        if !(spacing > 0.0 && spacing <= 0.9) {
            return Err(EngineError::config(
                format!("{field}.spacing"),
                format!("{spacing} must be in (0, 0.9] (centre distance over sphere diameter)"),
            ));
        }
        if radius_spread != 0.0 {
            return Err(EngineError::config(
                field,
                format!("a clump grain needs mono-sized soil, but radius_spread is {radius_spread}"),
            ));
        }
        Ok(())
    }

    /// The clump of spheres of radius 1 (none for a sphere).
    fn unit_clump(&self) -> Option<ClumpShape> {
        let (centres, s): (Vec<Vec3>, f64) = match *self {
            GrainShape::Sphere => return None,
            GrainShape::Dimer { spacing } => {
                (vec![Vec3::new(-0.5, 0.0, 0.0), Vec3::new(0.5, 0.0, 0.0)], spacing)
            }
            GrainShape::Trimer { spacing } => (vec![-Vec3::x(), Vec3::zeros(), Vec3::x()], spacing),
            GrainShape::Tetrahedron { spacing } => {
                // Unit edge: alternate corners of a cube of side 1/√2.
                let a = 0.5 / std::f64::consts::SQRT_2;
                (
                    vec![
                        Vec3::new(a, a, a),
                        Vec3::new(a, -a, -a),
                        Vec3::new(-a, a, -a),
                        Vec3::new(-a, -a, a),
                    ],
                    spacing,
                )
            }
        };
        let d = 2.0 * s;
        Some(ClumpShape {
            spheres: centres.into_iter().map(|c| ClumpSphere { centre: c * d, radius: 1.0 }).collect(),
        })
    }

    /// The clump whose volume equals the sphere of radius `r`, and the
    /// radius of the sphere that holds it (none for a sphere).
    pub fn clump(&self, r: f64) -> Result<Option<(ClumpShape, f64)>, EngineError> {
        let Some(unit) = self.unit_clump() else { return Ok(None) };
        let props = unit.mass_properties("grain")?;
        let scale = r * (4.0 / 3.0 * std::f64::consts::PI / props.volume).cbrt();
        let bound = unit.bounding_radius(&props) * scale;
        let shape = ClumpShape {
            spheres: unit
                .spheres
                .iter()
                .map(|s| ClumpSphere { centre: s.centre * scale, radius: scale })
                .collect(),
        };
        Ok(Some((shape, bound)))
    }
}

/// Adds the soil at `sites`: the spheres themselves, or for a clump grain
/// one clump centred at each site (a fill made at the clump's bounding
/// radius, so that clumps do not overlap) in an orientation drawn from
/// `seed`.
pub(crate) fn add_soil<L: ContactLaw>(
    sim: &mut Simulation<L>,
    grain: &GrainShape,
    r: f64,
    sites: &[ParticleSpec],
    seed: u64,
) -> Result<(), EngineError> {
    let Some((shape, _)) = grain.clump(r)? else {
        sim.add_particles(sites)?;
        return Ok(());
    };
    let k = sim.add_clump_shape(shape)?;
    // A stream of its own: the fill's positions stay those of `seed`.
    let mut rng = Rng::new(seed ^ 0x9e37_79b9_7f4a_7c15);
    let specs: Vec<ClumpSpec> = sites
        .iter()
        .map(|s| ClumpSpec {
            shape: k,
            position: s.position,
            orientation: random_orientation(&mut rng),
            velocity: s.velocity,
            omega: s.omega,
            material: s.material,
        })
        .collect();
    sim.add_clumps(&specs)?;
    Ok(())
}
