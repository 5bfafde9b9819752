//! The Hann (raised cosine) kernel, seed option `HANN`.
//!
//! K(q) = 1 + cos(πq/2) for 0 ≤ q ≤ 2, 0 beyond;
//! σ_1 = 1/4, σ_2 = 1/(4π − 16/π), σ_3 = 1/(32π/3 − 64/π) (from ∫_0^2 q²cos(πq/2) dq = −16/π²).

use super::{KernelShape, Normalised};
use crate::lanes::Real;
use crate::vector::Vec1;
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

/// Hann kernel (1D, 2D, 3D).
#[derive(Copy, Clone, Debug, Default)]
pub struct Hann;

impl KernelShape for Hann {
    const SUPPORT: f64 = 2.0;
    const NAME: &'static str = "Hann";
    #[inline(always)]
    fn k<R: Real>(q: R) -> R {
        let value = q.map(|q| 1.0 + (0.5 * PI * q).cos());
        q.select_lt(2.0, value, R::splat(0.0))
    }
    #[inline(always)]
    fn dk<R: Real>(q: R) -> R {
        let value = q.map(|q| -0.5 * PI * (0.5 * PI * q).sin());
        q.select_lt(2.0, value, R::splat(0.0))
    }
}

impl Normalised<Vec1> for Hann {
    const SIGMA: f64 = 0.25;
}
impl Normalised<DVec2> for Hann {
    const SIGMA: f64 = 1.0 / (4.0 * PI - 16.0 / PI);
}
impl Normalised<DVec3> for Hann {
    const SIGMA: f64 = 1.0 / (32.0 * PI / 3.0 - 64.0 / PI);
}
