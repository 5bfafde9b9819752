//! The Wendland C2 kernel (Wendland 1995; Dehnen & Aly 2012), seed option `WENDLAND`.
//!
//! K(q) = (1 − q/2)⁴ (1 + 2q) for 0 ≤ q ≤ 2, i.e. (2 − q)⁴(1 + 2q)/16;
//! written here as the original's σ(2 − q)⁴(1 + 2q) with σ_2 = 7/(64π), σ_3 = 21/(256π).
//! This form is positive definite only for d ≤ 3 and is not the 1D Wendland function,
//! so it is not implemented for 1D.

use super::{KernelShape, Normalised};
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

/// Wendland C2 kernel (2D and 3D).
#[derive(Copy, Clone, Debug, Default)]
pub struct Wendland;

impl KernelShape for Wendland {
    const SUPPORT: f64 = 2.0;
    const NAME: &'static str = "Wendland C2";
    #[inline(always)]
    fn k(q: f64) -> f64 {
        if q < 2.0 {
            let t = 2.0 - q;
            let t2 = t * t;
            t2 * t2 * (1.0 + 2.0 * q)
        } else {
            0.0
        }
    }
    #[inline(always)]
    fn dk(q: f64) -> f64 {
        // d/dq [(2-q)^4 (1+2q)] = -4(2-q)^3(1+2q) + 2(2-q)^4 = -10 q (2-q)^3
        if q < 2.0 {
            let t = 2.0 - q;
            -10.0 * q * t * t * t
        } else {
            0.0
        }
    }
    #[inline(always)]
    fn dk_over_q(q: f64) -> f64 {
        if q < 2.0 {
            let t = 2.0 - q;
            -10.0 * t * t * t
        } else {
            0.0
        }
    }
}

impl Normalised<DVec2> for Wendland {
    const SIGMA: f64 = 7.0 / (64.0 * PI);
}
impl Normalised<DVec3> for Wendland {
    const SIGMA: f64 = 21.0 / (256.0 * PI);
}
