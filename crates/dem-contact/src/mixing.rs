//! Mixing rules: effective radius, mass and moduli of a contact pair.
//!
//! These are the rules of EDEM's Hertz-Mindlin (no slip) model:
//!
//! * `1/R* = 1/R₁ + 1/R₂`, `1/m* = 1/m₁ + 1/m₂`;
//! * `1/E* = (1−ν₁²)/E₁ + (1−ν₂²)/E₂`;
//! * `1/G* = 2(2−ν₁)(1+ν₁)/E₁ + 2(2−ν₂)(1+ν₂)/E₂`.
//!
//! The paper's Eq. 3 writes `1/E* = (1−ν₁)/(2G₁) + (1−ν₂)/(2G₂)`. It looks
//! like a misprint of the EDEM rule but is not one: with `E = 2G(1+ν)`,
//! `(1−ν²)/E = (1−ν)/(2G)`, so the two forms agree (the test
//! `paper_eq3_form_is_equivalent` checks it). What the paper does misprint
//! around it: it calls R* an "equivalent diameter" (it is a radius), calls
//! the contact radius a "tangential overlap", drops the minus sign in Eq. 2,
//! and writes the pull-off of Eq. 6 without its sign. We implement the rule
//! in the `E` form.
//!
//! A wall is a partner of infinite radius and mass: `R* = R₁`, `m* = m₁`.

use crate::material::Material;

/// One side of a contact: a sphere or a wall (infinite radius and mass).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Partner {
    /// A sphere of this radius (m) and mass (kg).
    Sphere {
        /// Radius in m.
        radius: f64,
        /// Mass in kg.
        mass: f64,
    },
    /// A wall: infinite radius and mass.
    Wall,
}

impl Partner {
    /// Radius, `f64::INFINITY` for a wall.
    pub fn radius(&self) -> f64 {
        match *self {
            Partner::Sphere { radius, .. } => radius,
            Partner::Wall => f64::INFINITY,
        }
    }

    /// Mass, `f64::INFINITY` for a wall.
    pub fn mass(&self) -> f64 {
        match *self {
            Partner::Sphere { mass, .. } => mass,
            Partner::Wall => f64::INFINITY,
        }
    }
}

/// Harmonic combination `1/(1/a + 1/b)`, where an infinite partner drops out.
#[inline]
pub fn harmonic(a: f64, b: f64) -> f64 {
    if a.is_infinite() {
        b
    } else if b.is_infinite() {
        a
    } else {
        a * b / (a + b)
    }
}

/// Effective radius R* of two partners.
pub fn effective_radius(a: Partner, b: Partner) -> f64 {
    harmonic(a.radius(), b.radius())
}

/// Effective mass m* of two partners.
pub fn effective_mass(a: Partner, b: Partner) -> f64 {
    harmonic(a.mass(), b.mass())
}

/// Effective Young's modulus E* (Pa).
pub fn effective_youngs_modulus(a: &Material, b: &Material) -> f64 {
    let term = |m: &Material| (1.0 - m.poisson_ratio * m.poisson_ratio) / m.youngs_modulus();
    1.0 / (term(a) + term(b))
}

/// Effective shear modulus G* (Pa), EDEM's form in terms of E and ν.
pub fn effective_shear_modulus(a: &Material, b: &Material) -> f64 {
    let term = |m: &Material| {
        let nu = m.poisson_ratio;
        2.0 * (2.0 - nu) * (1.0 + nu) / m.youngs_modulus()
    };
    1.0 / (term(a) + term(b))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn equal_materials_give_half_modulus() {
        let m = Material { shear_modulus: 1.2e6, poisson_ratio: 0.2, density: 1661.0 };
        let e = m.youngs_modulus();
        assert_relative_eq!(e, 2.88e6);
        assert_relative_eq!(effective_youngs_modulus(&m, &m), e / (2.0 * (1.0 - 0.04)));
        // G* for equal materials: E / (4 (2-ν)(1+ν)) = G / (2 (2-ν)).
        assert_relative_eq!(effective_shear_modulus(&m, &m), 1.2e6 / (2.0 * 1.8), max_relative = 1e-14);
    }

    #[test]
    fn wall_partner_drops_out() {
        let s = Partner::Sphere { radius: 2.5e-3, mass: 1e-4 };
        assert_eq!(effective_radius(s, Partner::Wall), 2.5e-3);
        assert_eq!(effective_mass(Partner::Wall, s), 1e-4);
        assert_relative_eq!(effective_radius(s, s), 1.25e-3);
    }

    #[test]
    fn paper_eq3_form_is_equivalent() {
        // (1-ν)/(2G) summed equals the E-form (1-ν²)/E summed.
        let a = Material { shear_modulus: 1.2e6, poisson_ratio: 0.2, density: 1.0 };
        let b = Material::pmma();
        let paper = 1.0
            / ((1.0 - a.poisson_ratio) / (2.0 * a.shear_modulus)
                + (1.0 - b.poisson_ratio) / (2.0 * b.shear_modulus));
        assert_relative_eq!(paper, effective_youngs_modulus(&a, &b), max_relative = 1e-14);
    }
}
