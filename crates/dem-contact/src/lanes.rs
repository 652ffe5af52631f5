//! Four lanes of `f64`, the number type of the four-contact kernel
//! ([`crate::standard_x4`]).
//!
//! Every operation is the scalar IEEE operation applied lane by lane, so a
//! kernel written with these types gives in each lane exactly the bits
//! that the scalar code written in the same order gives: no fused
//! multiply-add, no reassociation, no reciprocal approximations. The types
//! are plain arrays; inside a function compiled for AVX2 the compiler
//! turns the lane loops into vector instructions (four contacts per
//! instruction), and elsewhere they still compute the same numbers.
//!
//! Masks hold all ones or all zeros per lane (as a vector compare
//! produces them), so a select is three bitwise operations and never
//! rounds.

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// Four `f64` lanes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct F4(pub [f64; 4]);

/// Four lane masks: `u64::MAX` (true) or 0 (false) each.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct M4(pub [u64; 4]);

#[inline(always)]
fn mask(b: bool) -> u64 {
    (b as u64).wrapping_neg()
}

impl F4 {
    /// All four lanes `x`.
    #[inline(always)]
    pub fn splat(x: f64) -> Self {
        Self([x; 4])
    }

    /// Lane-wise square root.
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        Self(self.0.map(f64::sqrt))
    }

    /// Lane-wise absolute value.
    #[inline(always)]
    pub fn abs(self) -> Self {
        Self(self.0.map(f64::abs))
    }

    /// Lane-wise `f64::max(self, 0.0)` for lanes that are not NaN and not
    /// −0 (+0 where `self` is not above zero).
    #[inline(always)]
    pub fn max_zero(self) -> Self {
        let z = F4::splat(0.0);
        self.gt(z).select(self, z)
    }

    /// Lane-wise minimum of two lanes that are not NaN: `self` where it is
    /// not greater, as `f64::min`.
    #[inline(always)]
    pub fn min(self, o: Self) -> Self {
        o.lt(self).select(o, self)
    }

    /// Lane-wise `<`.
    #[inline(always)]
    pub fn lt(self, o: Self) -> M4 {
        M4(std::array::from_fn(|k| mask(self.0[k] < o.0[k])))
    }

    /// Lane-wise `<=`.
    #[inline(always)]
    pub fn le(self, o: Self) -> M4 {
        M4(std::array::from_fn(|k| mask(self.0[k] <= o.0[k])))
    }

    /// Lane-wise `>`.
    #[inline(always)]
    pub fn gt(self, o: Self) -> M4 {
        o.lt(self)
    }

    /// Lane-wise `>=`.
    #[inline(always)]
    pub fn ge(self, o: Self) -> M4 {
        o.le(self)
    }

    /// Lane-wise `==`.
    #[inline(always)]
    pub fn eq(self, o: Self) -> M4 {
        M4(std::array::from_fn(|k| mask(self.0[k] == o.0[k])))
    }
}

impl M4 {
    /// All lanes `b`.
    #[inline(always)]
    pub fn splat(b: bool) -> Self {
        Self([mask(b); 4])
    }

    /// From four booleans.
    #[inline(always)]
    pub fn from_bools(b: [bool; 4]) -> Self {
        Self(b.map(mask))
    }

    /// Lane `k`.
    #[inline(always)]
    pub fn get(self, k: usize) -> bool {
        self.0[k] != 0
    }

    /// Whether some lane is true.
    #[inline(always)]
    pub fn any(self) -> bool {
        (self.0[0] | self.0[1] | self.0[2] | self.0[3]) != 0
    }

    /// `a` in the true lanes, `b` in the others (bits copied, not
    /// rounded).
    #[inline(always)]
    pub fn select(self, a: F4, b: F4) -> F4 {
        F4(std::array::from_fn(|k| {
            f64::from_bits((a.0[k].to_bits() & self.0[k]) | (b.0[k].to_bits() & !self.0[k]))
        }))
    }
}

impl F4 {
    /// `v` where `m` is true, `self` elsewhere.
    #[inline(always)]
    pub fn or_where(self, m: M4, v: F4) -> F4 {
        m.select(v, self)
    }
}

macro_rules! lane_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for F4 {
            type Output = F4;
            #[inline(always)]
            fn $f(self, o: F4) -> F4 {
                F4(std::array::from_fn(|k| self.0[k] $op o.0[k]))
            }
        }
    };
}

lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl Neg for F4 {
    type Output = F4;
    #[inline(always)]
    fn neg(self) -> F4 {
        F4(self.0.map(|x| -x))
    }
}

impl BitAnd for M4 {
    type Output = M4;
    #[inline(always)]
    fn bitand(self, o: M4) -> M4 {
        M4(std::array::from_fn(|k| self.0[k] & o.0[k]))
    }
}

impl BitOr for M4 {
    type Output = M4;
    #[inline(always)]
    fn bitor(self, o: M4) -> M4 {
        M4(std::array::from_fn(|k| self.0[k] | o.0[k]))
    }
}

impl Not for M4 {
    type Output = M4;
    #[inline(always)]
    fn not(self) -> M4 {
        M4(self.0.map(|m| !m))
    }
}

macro_rules! vec_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for V4 {
            type Output = V4;
            #[inline(always)]
            fn $f(self, o: V4) -> V4 {
                V4 { x: self.x $op o.x, y: self.y $op o.y, z: self.z $op o.z }
            }
        }
    };
}

vec_op!(Add, add, +);
vec_op!(Sub, sub, -);

/// Each component times the lane's scalar (nalgebra's `v * s`).
impl Mul<F4> for V4 {
    type Output = V4;
    #[inline(always)]
    fn mul(self, s: F4) -> V4 {
        V4 { x: self.x * s, y: self.y * s, z: self.z * s }
    }
}

/// Each component divided by the lane's scalar (nalgebra's `v / s`).
impl Div<F4> for V4 {
    type Output = V4;
    #[inline(always)]
    fn div(self, s: F4) -> V4 {
        V4 { x: self.x / s, y: self.y / s, z: self.z / s }
    }
}

impl Neg for V4 {
    type Output = V4;
    #[inline(always)]
    fn neg(self) -> V4 {
        V4 { x: -self.x, y: -self.y, z: -self.z }
    }
}

/// Four 3-vectors, one per lane, stored by component.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct V4 {
    /// x components.
    pub x: F4,
    /// y components.
    pub y: F4,
    /// z components.
    pub z: F4,
}

impl V4 {
    /// The zero vector in every lane.
    #[inline(always)]
    pub fn zero() -> Self {
        let z = F4::splat(0.0);
        Self { x: z, y: z, z }
    }

    /// Lane-wise dot product, in nalgebra's order `(x·x + y·y) + z·z`.
    #[inline(always)]
    pub fn dot(self, o: Self) -> F4 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    /// Lane-wise squared norm, as nalgebra forms it: `0 + dot`.
    #[inline(always)]
    pub fn norm_squared(self) -> F4 {
        F4::splat(0.0) + self.dot(self)
    }

    /// Lane-wise cross product, in nalgebra's order.
    #[inline(always)]
    pub fn cross(self, b: Self) -> Self {
        Self {
            x: self.y * b.z - self.z * b.y,
            y: self.z * b.x - self.x * b.z,
            z: self.x * b.y - self.y * b.x,
        }
    }

    /// `a` in the true lanes of `m`, `self` elsewhere.
    #[inline(always)]
    pub fn or_where(self, m: M4, a: Self) -> Self {
        Self { x: m.select(a.x, self.x), y: m.select(a.y, self.y), z: m.select(a.z, self.z) }
    }

    /// Lane `k` as three components.
    #[inline(always)]
    pub fn lane(&self, k: usize) -> [f64; 3] {
        [self.x.0[k], self.y.0[k], self.z.0[k]]
    }

    /// From four vectors.
    #[inline(always)]
    pub fn from_lanes(v: [[f64; 3]; 4]) -> Self {
        Self {
            x: F4(std::array::from_fn(|k| v[k][0])),
            y: F4(std::array::from_fn(|k| v[k][1])),
            z: F4(std::array::from_fn(|k| v[k][2])),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn select_copies_bits_including_signed_zero_and_nan() {
        let a = F4([-0.0, 1.0, f64::NAN, 3.0]);
        let b = F4([0.0, -1.0, 2.0, f64::INFINITY]);
        let m = M4::from_bools([true, false, true, false]);
        let s = m.select(a, b);
        assert_eq!(s.0[0].to_bits(), (-0.0f64).to_bits());
        assert_eq!(s.0[1], -1.0);
        assert!(s.0[2].is_nan());
        assert_eq!(s.0[3], f64::INFINITY);
    }

    #[test]
    fn lane_ops_match_scalar_ops_bit_for_bit() {
        let xs = [0.1, -2.5e-3, 7.0e9, 1.0 / 3.0];
        let ys = [3.0, 1.7e-8, -0.5, 2.0f64.sqrt()];
        let (a, b) = (F4(xs), F4(ys));
        for k in 0..4 {
            assert_eq!((a + b).0[k].to_bits(), (xs[k] + ys[k]).to_bits());
            assert_eq!((a - b).0[k].to_bits(), (xs[k] - ys[k]).to_bits());
            assert_eq!((a * b).0[k].to_bits(), (xs[k] * ys[k]).to_bits());
            assert_eq!((a / b).0[k].to_bits(), (xs[k] / ys[k]).to_bits());
            assert_eq!(a.abs().sqrt().0[k].to_bits(), xs[k].abs().sqrt().to_bits());
            assert_eq!(a.min(b).0[k].to_bits(), xs[k].min(ys[k]).to_bits());
            assert_eq!(a.max_zero().0[k].to_bits(), xs[k].max(0.0).to_bits());
            assert_eq!(a.lt(b).get(k), xs[k] < ys[k]);
        }
        let u = V4::from_lanes([[1.0, 2.0, 3.0], [0.5, -0.25, 4.0], [1e-3, 2e-3, -5e-3], [7.0, 0.0, -1.0]]);
        let v = V4::from_lanes([[-3.0, 0.1, 2.0], [1.0, 1.0, 1.0], [4e-3, -1e-3, 2e-3], [0.0, 3.0, 0.5]]);
        for k in 0..4 {
            let (p, q) = (nalgebra::Vector3::from(u.lane(k)), nalgebra::Vector3::from(v.lane(k)));
            let c = p.cross(&q);
            assert_eq!(u.cross(v).lane(k), [c.x, c.y, c.z]);
            assert_eq!(u.dot(v).0[k].to_bits(), p.dot(&q).to_bits());
            assert_eq!(u.norm_squared().0[k].to_bits(), p.norm_squared().to_bits());
        }
    }
}
