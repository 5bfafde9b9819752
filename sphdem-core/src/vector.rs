//! Spatial vectors behind one trait, so that the method is written once for NDIM = 1, 2 and 3.
//!
//! 2D and 3D use glam's `DVec2` / `DVec3` (f64); 1D uses the newtype [`Vec1`]. The dimension is the
//! associated constant [`Vector::NDIM`], known at compile time, so `powi(NDIM)` and loops over
//! components are resolved by the compiler.

use glam::{DVec2, DVec3};
use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// A point or displacement in NDIM-dimensional space (f64 components).
pub trait Vector:
    Copy
    + Clone
    + Send
    + Sync
    + Default
    + Debug
    + PartialEq
    + Add<Output = Self>
    + Sub<Output = Self>
    + Neg<Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign<f64>
    + 'static
{
    /// Number of spatial dimensions (seed section 3.1.1, `NDIM`).
    const NDIM: usize;
    /// The zero vector.
    const ZERO: Self;
    /// Scalar product a·b.
    fn dot(self, other: Self) -> f64;
    /// Component `i` (0-based).
    fn get(self, i: usize) -> f64;
    /// Set component `i` (0-based).
    fn set(&mut self, i: usize, value: f64);
    /// Squared length |a|².
    #[inline(always)]
    fn norm2(self) -> f64 {
        self.dot(self)
    }
    /// Length |a|.
    #[inline(always)]
    fn norm(self) -> f64 {
        self.norm2().sqrt()
    }
    /// Build from the first NDIM entries of `c`.
    fn from_slice(c: &[f64]) -> Self {
        let mut v = Self::ZERO;
        for (i, x) in c.iter().take(Self::NDIM).enumerate() {
            v.set(i, *x);
        }
        v
    }
    /// The three components written to VTK files (z = 0 in 2D, y = z = 0 in 1D).
    fn to_xyz(self) -> [f64; 3] {
        let mut out = [0.0; 3];
        for (i, o) in out.iter_mut().enumerate().take(Self::NDIM) {
            *o = self.get(i);
        }
        out
    }
    /// The component-wise product (a_d b_d).
    #[inline(always)]
    fn mul_elem(self, other: Self) -> Self {
        let mut out = self;
        for d in 0..Self::NDIM {
            out.set(d, self.get(d) * other.get(d));
        }
        out
    }
    /// True if every component is finite.
    fn is_finite(self) -> bool {
        (0..Self::NDIM).all(|i| self.get(i).is_finite())
    }
}

/// A one-dimensional vector.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct Vec1(pub f64);

impl Add for Vec1 {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Vec1(self.0 + o.0)
    }
}
impl Sub for Vec1 {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Vec1(self.0 - o.0)
    }
}
impl Neg for Vec1 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Vec1(-self.0)
    }
}
impl Mul<f64> for Vec1 {
    type Output = Self;
    #[inline(always)]
    fn mul(self, s: f64) -> Self {
        Vec1(self.0 * s)
    }
}
impl Div<f64> for Vec1 {
    type Output = Self;
    #[inline(always)]
    fn div(self, s: f64) -> Self {
        Vec1(self.0 / s)
    }
}
impl AddAssign for Vec1 {
    #[inline(always)]
    fn add_assign(&mut self, o: Self) {
        self.0 += o.0;
    }
}
impl SubAssign for Vec1 {
    #[inline(always)]
    fn sub_assign(&mut self, o: Self) {
        self.0 -= o.0;
    }
}
impl MulAssign<f64> for Vec1 {
    #[inline(always)]
    fn mul_assign(&mut self, s: f64) {
        self.0 *= s;
    }
}

impl Vector for Vec1 {
    const NDIM: usize = 1;
    const ZERO: Self = Vec1(0.0);
    #[inline(always)]
    fn dot(self, o: Self) -> f64 {
        self.0 * o.0
    }
    #[inline(always)]
    fn get(self, _i: usize) -> f64 {
        self.0
    }
    #[inline(always)]
    fn set(&mut self, _i: usize, value: f64) {
        self.0 = value;
    }
}

impl Vector for DVec2 {
    const NDIM: usize = 2;
    const ZERO: Self = DVec2::ZERO;
    #[inline(always)]
    fn dot(self, o: Self) -> f64 {
        DVec2::dot(self, o)
    }
    #[inline(always)]
    fn get(self, i: usize) -> f64 {
        self[i]
    }
    #[inline(always)]
    fn set(&mut self, i: usize, value: f64) {
        self[i] = value;
    }
}

impl Vector for DVec3 {
    const NDIM: usize = 3;
    const ZERO: Self = DVec3::ZERO;
    #[inline(always)]
    fn dot(self, o: Self) -> f64 {
        DVec3::dot(self, o)
    }
    #[inline(always)]
    fn get(self, i: usize) -> f64 {
        self[i]
    }
    #[inline(always)]
    fn set(&mut self, i: usize, value: f64) {
        self[i] = value;
    }
}
