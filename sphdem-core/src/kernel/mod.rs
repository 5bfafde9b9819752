//! SPH smoothing kernels (seed section 3.1.4; original-behaviour.md section 2.1).
//!
//! Every kernel is written as a dimensionless shape K(q), q = r/h, with compact support
//! `SUPPORT`·h, and a normalisation σ_d per dimension:
//!
//! W(r, h) = σ_d h^{-d} K(r/h),  ∇_a W = r_ab F(r, h),  F = σ_d h^{-(d+2)} K'(q)/q.
//!
//! The normalisation is the trait [`Normalised<V>`], implemented only for the dimensions a kernel
//! supports, so using a kernel in a dimension it lacks is a compile error:
//!
//! ```compile_fail
//! use sphdem_core::kernel::{Normalised, Wendland};
//! use sphdem_core::vector::Vec1;
//! // Wendland C2 (2-q)^4(1+2q) is defined for 2D and 3D only.
//! let _ = <Wendland as Normalised<Vec1>>::SIGMA;
//! ```

mod cubic_spline;
mod hann;
mod quintic;
mod wendland;

pub use cubic_spline::CubicSpline;
pub use hann::Hann;
pub use quintic::Quintic;
pub use wendland::Wendland;

use crate::lanes::Real;
use crate::vector::Vector;

/// The dimensionless shape K(q) of a kernel with compact support `SUPPORT` (in units of h).
pub trait KernelShape: Send + Sync + 'static {
    /// Radius of the support in units of h (2 for cubic, Wendland, Hann; 3 for quintic).
    const SUPPORT: f64;
    /// Human-readable name, written to file headers and reports.
    const NAME: &'static str;
    /// Unnormalised shape K(q) for q ≥ 0 (zero beyond the support), for one q or several
    /// ([`Real`]: every branch is a lane-wise select).
    fn k<R: Real>(q: R) -> R;
    /// Derivative K'(q) (zero beyond the support).
    fn dk<R: Real>(q: R) -> R;
    /// K'(q)/q for q > 0, which kernels with a closed form override to avoid the division.
    #[inline(always)]
    fn dk_over_q<R: Real>(q: R) -> R {
        Self::dk(q) / q
    }
}

/// A kernel shape together with its normalisation σ_d in the dimension of `V`.
pub trait Normalised<V: Vector>: KernelShape {
    /// σ_d such that ∫ σ_d h^{-d} K(|r|/h) dV = 1 in d = `V::NDIM` dimensions.
    const SIGMA: f64;

    /// W(r, h) = σ_d h^{-d} K(r/h).
    #[inline(always)]
    fn w(r: f64, h: f64) -> f64 {
        let hinv = 1.0 / h;
        Self::SIGMA * hinv.powi(V::NDIM as i32) * Self::k(r * hinv)
    }

    /// F(r, h) = σ_d h^{-(d+2)} K'(q)/q, so that ∇_a W(r_ab, h) = r_ab F (F = 0 at r = 0).
    #[inline(always)]
    fn f(r: f64, h: f64) -> f64 {
        if r <= 0.0 {
            return 0.0;
        }
        let hinv = 1.0 / h;
        Self::SIGMA * hinv.powi(V::NDIM as i32 + 2) * Self::dk_over_q(r * hinv)
    }

    /// ∂W/∂h(r, h) = −σ_d h^{-(d+1)} (d K(q) + q K'(q)), used by the grad-h (Ω) correction
    /// ([`ScaledKernel::dw_dh`]).
    #[inline(always)]
    fn dw_dh(r: f64, h: f64) -> f64
    where
        Self: Sized,
    {
        ScaledKernel::new::<Self, V>(h).dw_dh::<Self, V>(r)
    }
}

/// The kernel of one smoothing length with its factors precomputed, so a pair sum evaluates
/// F(r, h) = σ_d h^{-(d+2)} K'(q)/q with no division or power; for one h, or for several
/// ([`Real`] lanes).
#[derive(Copy, Clone, Debug)]
pub struct ScaledKernel<R = f64> {
    /// h.
    pub h: R,
    /// 1/h.
    pub inv_h: R,
    /// σ_d h^{-(d+2)}.
    pub f_scale: R,
}

impl<R: Real> ScaledKernel<R> {
    /// The factors of kernel `K` in the dimension of `V` for smoothing length `h` (lane by lane).
    #[inline(always)]
    pub fn new<K: Normalised<V>, V: Vector>(h: R) -> Self {
        let inv_h = R::splat(1.0) / h;
        ScaledKernel {
            h,
            inv_h,
            f_scale: inv_h.map(|x| K::SIGMA * x.powi(V::NDIM as i32 + 2)),
        }
    }

    /// F(r, h), so that ∇_a W = r_ab F.
    #[inline(always)]
    pub fn f<K: KernelShape>(&self, r: R) -> R {
        self.f_scale * K::dk_over_q(r * self.inv_h)
    }

    /// ∂W/∂h(r, h) = −σ_d h^{-(d+1)} (d K(q) + q K'(q)), q = r/h, in d = `V::NDIM` dimensions:
    /// W = σ_d h^{-d} K(r/h) differentiated at fixed r, for every kernel from its K and K'
    /// (σ_d h^{-(d+1)} is `f_scale`·h). Zero beyond the support, and −dσ_d h^{-(d+1)} K(0) at
    /// r = 0, the self term of the grad-h Ω ([`crate::sph::grad_h`]).
    #[inline(always)]
    pub fn dw_dh<K: KernelShape, V: Vector>(&self, r: R) -> R {
        let q = r * self.inv_h;
        let d = R::splat(V::NDIM as f64);
        -(self.f_scale * self.h) * (d * K::k(q) + q * K::dk(q))
    }
}

impl ScaledKernel<f64> {
    /// The same factors in every lane of `R`.
    #[inline(always)]
    pub fn splat<R: Real>(&self) -> ScaledKernel<R> {
        ScaledKernel {
            h: R::splat(self.h),
            inv_h: R::splat(self.inv_h),
            f_scale: R::splat(self.f_scale),
        }
    }
}

/// The value W(r, h) = σ_d h^(−d) K(r/h) of a kernel at one smoothing length, its factors
/// computed once (for sums at a fixed h, or stored with a particle): no division per pair.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct KernelValue {
    /// 1/h.
    pub inv_h: f64,
    /// σ_d h^(−d).
    pub w_scale: f64,
}

impl KernelValue {
    /// The factors of kernel `K` in the dimension of `V` at smoothing length `h`.
    #[inline(always)]
    pub fn new<K: Normalised<V>, V: Vector>(h: f64) -> Self {
        let inv_h = 1.0 / h;
        KernelValue {
            inv_h,
            w_scale: K::SIGMA * inv_h.powi(V::NDIM as i32),
        }
    }

    /// W(r, h) of kernel `K` (the one the factors were made for), lane by lane.
    #[inline(always)]
    pub fn w<K: KernelShape, R: Real>(&self, r: R) -> R {
        R::splat(self.w_scale) * K::k(r * self.inv_h)
    }
}

/// Surface measure of the unit sphere in d dimensions: S_1 = 2, S_2 = 2π, S_3 = 4π.
pub fn unit_sphere_surface(ndim: usize) -> f64 {
    match ndim {
        1 => 2.0,
        2 => 2.0 * std::f64::consts::PI,
        _ => 4.0 * std::f64::consts::PI,
    }
}

/// Radial moment M_n = S_d σ_d ∫_0^SUPPORT q^{d-1+n} K(q) dq, by composite Simpson with 20 000
/// intervals. M_0 = 1 for a correctly normalised kernel; M_1 = ⟨q⟩ enters the Monaghan viscosity
/// coefficient (see `sph::viscosity::monaghan`).
pub fn radial_moment<K: Normalised<V>, V: Vector>(n: i32) -> f64 {
    let steps = 20_000;
    let dq = K::SUPPORT / steps as f64;
    let d = V::NDIM as i32;
    let g = |q: f64| q.powi(d - 1 + n) * K::k(q);
    let mut sum = g(0.0) + g(K::SUPPORT);
    for i in 1..steps {
        let q = i as f64 * dq;
        sum += if i % 2 == 1 { 4.0 } else { 2.0 } * g(q);
    }
    unit_sphere_surface(V::NDIM) * K::SIGMA * sum * dq / 3.0
}
