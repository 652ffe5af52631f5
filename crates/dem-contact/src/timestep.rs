//! The Rayleigh time step and the stable step derived from it.

use crate::error::{positive, ContactError};
use crate::material::Material;

/// Rayleigh time step `T_R = πR·√(ρ/G)/(0.1631ν + 0.8766)` (s) for a sphere
/// of radius `radius` (m): the time a Rayleigh wave takes to cross it.
///
/// Reference: EDEM Theory Reference Guide; Li, Xu & Thornton (2005).
pub fn rayleigh_time_step(material: &Material, radius: f64) -> Result<f64, ContactError> {
    material.validate()?;
    positive("radius", radius)?;
    let nu = material.poisson_ratio;
    Ok(std::f64::consts::PI * radius * (material.density / material.shear_modulus).sqrt()
        / (0.1631 * nu + 0.8766))
}

/// Default fraction of the Rayleigh step used as the time step: 0.2 (20 %).
pub const DEFAULT_RAYLEIGH_FRACTION: f64 = 0.2;

/// A stable time step: `fraction · T_R` of the smallest, softest particle.
///
/// `fraction` must lie in (0, 1]; EDEM recommends 0.2-0.4.
pub fn stable_time_step(material: &Material, radius: f64, fraction: f64) -> Result<f64, ContactError> {
    if !(fraction > 0.0 && fraction <= 1.0) {
        return Err(ContactError::InvalidParameter {
            field: "rayleigh_fraction",
            value: fraction,
            reason: "must lie in (0, 1]",
        });
    }
    Ok(fraction * rayleigh_time_step(material, radius)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn rayleigh_step_of_paper_soil() {
        // R = 2.5 mm, ρ = 1661, G = 1.2 MPa, ν = 0.2:
        // π·0.0025·√(1661/1.2e6)/(0.03262 + 0.8766).
        let m = Material::default();
        let t = rayleigh_time_step(&m, 2.5e-3).unwrap();
        let expected = std::f64::consts::PI * 0.0025 * (1661.0f64 / 1.2e6).sqrt() / 0.90922;
        assert_relative_eq!(t, expected, max_relative = 1e-12);
        assert!(t > 3.2e-4 && t < 3.3e-4, "{t}");
        assert_relative_eq!(stable_time_step(&m, 2.5e-3, 0.2).unwrap(), 0.2 * t);
    }

    #[test]
    fn bad_fraction_and_radius_are_named() {
        let m = Material::default();
        let e = stable_time_step(&m, 2.5e-3, 1.5).unwrap_err();
        assert!(e.to_string().contains("rayleigh_fraction"));
        let e = rayleigh_time_step(&m, -1.0).unwrap_err();
        assert!(e.to_string().contains("radius"));
    }
}
