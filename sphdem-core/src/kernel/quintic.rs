//! The M6 quintic B-spline (Morris 1996), seed option `QUINTIC`.
//!
//! K(q) = (3 − q)⁵ − 6(2 − q)⁵ + 15(1 − q)⁵, each bracket taken only where positive, support 3h;
//! σ_1 = 1/120, σ_2 = 7/(478π), σ_3 = 1/(120π). (The original had the 2D value only.)

use super::{KernelShape, Normalised};
use crate::vector::Vec1;
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

/// Quintic spline kernel (1D, 2D, 3D).
#[derive(Copy, Clone, Debug, Default)]
pub struct Quintic;

#[inline(always)]
fn pos5(x: f64) -> f64 {
    if x > 0.0 {
        let x2 = x * x;
        x2 * x2 * x
    } else {
        0.0
    }
}

#[inline(always)]
fn pos4(x: f64) -> f64 {
    if x > 0.0 {
        let x2 = x * x;
        x2 * x2
    } else {
        0.0
    }
}

impl KernelShape for Quintic {
    const SUPPORT: f64 = 3.0;
    const NAME: &'static str = "quintic spline";
    #[inline(always)]
    fn k(q: f64) -> f64 {
        pos5(3.0 - q) - 6.0 * pos5(2.0 - q) + 15.0 * pos5(1.0 - q)
    }
    #[inline(always)]
    fn dk(q: f64) -> f64 {
        -5.0 * (pos4(3.0 - q) - 6.0 * pos4(2.0 - q) + 15.0 * pos4(1.0 - q))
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
