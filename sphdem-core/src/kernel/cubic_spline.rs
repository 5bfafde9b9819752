//! The M4 cubic B-spline (Monaghan & Lattanzio 1985), the default kernel of the seed.
//!
//! K(q) = 2/3 − q² + q³/2 for 0 ≤ q ≤ 1, (2 − q)³/6 for 1 < q ≤ 2, 0 beyond;
//! σ_1 = 1, σ_2 = 15/(7π), σ_3 = 3/(2π).

use super::{KernelShape, Normalised};
use crate::lanes::Real;
use crate::vector::Vec1;
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

/// Cubic spline kernel (default when no kernel feature is chosen).
#[derive(Copy, Clone, Debug, Default)]
pub struct CubicSpline;

impl KernelShape for CubicSpline {
    const SUPPORT: f64 = 2.0;
    const NAME: &'static str = "cubic spline";
    #[inline(always)]
    fn k<R: Real>(q: R) -> R {
        let t = R::splat(2.0) - q;
        let inner = R::splat(2.0 / 3.0) - q * q + R::splat(0.5) * q * q * q;
        let outer = q.select_le(2.0, t * t * t / R::splat(6.0), R::splat(0.0));
        q.select_le(1.0, inner, outer)
    }
    #[inline(always)]
    fn dk<R: Real>(q: R) -> R {
        let t = R::splat(2.0) - q;
        let inner = R::splat(-2.0) * q + R::splat(1.5) * q * q;
        let outer = q.select_le(2.0, R::splat(-0.5) * t * t, R::splat(0.0));
        q.select_le(1.0, inner, outer)
    }
    #[inline(always)]
    fn dk_over_q<R: Real>(q: R) -> R {
        let t = R::splat(2.0) - q;
        let inner = R::splat(-2.0) + R::splat(1.5) * q;
        let outer = q.select_le(2.0, R::splat(-0.5) * t * t / q, R::splat(0.0));
        q.select_le(1.0, inner, outer)
    }
}

impl Normalised<Vec1> for CubicSpline {
    const SIGMA: f64 = 1.0;
}
impl Normalised<DVec2> for CubicSpline {
    const SIGMA: f64 = 15.0 / (7.0 * PI);
}
impl Normalised<DVec3> for CubicSpline {
    const SIGMA: f64 = 3.0 / (2.0 * PI);
}
