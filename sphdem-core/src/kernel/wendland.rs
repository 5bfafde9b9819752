//! The Wendland C2 kernel (Wendland 1995; Dehnen & Aly 2012), seed option `WENDLAND`.
//!
//! K(q) = (1 − q/2)⁴ (1 + 2q) for 0 ≤ q ≤ 2, i.e. (2 − q)⁴(1 + 2q)/16;
//! written here as the original's σ(2 − q)⁴(1 + 2q) with σ_2 = 7/(64π), σ_3 = 21/(256π).
//! This form is positive definite only for d ≤ 3 and is not the 1D Wendland function,
//! so it is not implemented for 1D.

use super::{KernelShape, Normalised};
use crate::lanes::Real;
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

/// Wendland C2 kernel (2D and 3D).
#[derive(Copy, Clone, Debug, Default)]
pub struct Wendland;

impl KernelShape for Wendland {
    const SUPPORT: f64 = 2.0;
    const NAME: &'static str = "Wendland C2";
    #[inline(always)]
    fn k<R: Real>(q: R) -> R {
        let t = R::splat(2.0) - q;
        let t2 = t * t;
        q.select_lt(2.0, t2 * t2 * (R::splat(1.0) + q * 2.0), R::splat(0.0))
    }
    #[inline(always)]
    fn dk<R: Real>(q: R) -> R {
        // d/dq [(2-q)^4 (1+2q)] = -4(2-q)^3(1+2q) + 2(2-q)^4 = -10 q (2-q)^3
        let t = R::splat(2.0) - q;
        q.select_lt(2.0, R::splat(-10.0) * q * t * t * t, R::splat(0.0))
    }
    #[inline(always)]
    fn dk_over_q<R: Real>(q: R) -> R {
        let t = R::splat(2.0) - q;
        q.select_lt(2.0, R::splat(-10.0) * t * t * t, R::splat(0.0))
    }
}

impl Normalised<DVec2> for Wendland {
    const SIGMA: f64 = 7.0 / (64.0 * PI);
}
impl Normalised<DVec3> for Wendland {
    const SIGMA: f64 = 21.0 / (256.0 * PI);
}
