//! The M6 quintic B-spline (Morris 1996), seed option `QUINTIC`.
//!
//! K(q) = (3 − q)⁵ − 6(2 − q)⁵ + 15(1 − q)⁵, each bracket taken only where positive, support 3h;
//! σ_1 = 1/120, σ_2 = 7/(478π), σ_3 = 1/(120π). (The original had the 2D value only.)

use super::{KernelShape, Normalised};
use crate::lanes::Real;
use crate::vector::Vec1;
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

/// Quintic spline kernel (1D, 2D, 3D).
#[derive(Copy, Clone, Debug, Default)]
pub struct Quintic;

#[inline(always)]
fn pos5<R: Real>(x: R) -> R {
    let x2 = x * x;
    x.select_le(0.0, R::splat(0.0), x2 * x2 * x)
}

#[inline(always)]
fn pos4<R: Real>(x: R) -> R {
    let x2 = x * x;
    x.select_le(0.0, R::splat(0.0), x2 * x2)
}

impl KernelShape for Quintic {
    const SUPPORT: f64 = 3.0;
    const NAME: &'static str = "quintic spline";
    #[inline(always)]
    fn k<R: Real>(q: R) -> R {
        let s = |a: f64| R::splat(a) - q;
        pos5(s(3.0)) - R::splat(6.0) * pos5(s(2.0)) + R::splat(15.0) * pos5(s(1.0))
    }
    #[inline(always)]
    fn dk<R: Real>(q: R) -> R {
        let s = |a: f64| R::splat(a) - q;
        R::splat(-5.0)
            * (pos4(s(3.0)) - R::splat(6.0) * pos4(s(2.0)) + R::splat(15.0) * pos4(s(1.0)))
    }
}

impl Normalised<Vec1> for Quintic {
    const SIGMA: f64 = 1.0 / 120.0;
}
impl Normalised<DVec2> for Quintic {
    const SIGMA: f64 = 7.0 / (478.0 * PI);
}
impl Normalised<DVec3> for Quintic {
    const SIGMA: f64 = 1.0 / (120.0 * PI);
}
