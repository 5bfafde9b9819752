//! Monaghan's viscosity (Monaghan 1997, 2005 eq. 4.7), seed option `VISC_MONAGHAN`.

use super::{ViscConsts, Viscosity};
use crate::lanes::{PairVector, Real};
use crate::sph::Pair;
use crate::vector::Vector;

/// a_a = Σ_b m_b α v_sig w_ab /(ρ_a + ρ_b) ∇_a W_ab, w_ab = v̂_ab·r̂_ab, v_sig = 2c.
///
/// The original used v_sig = 2c + 2|w_ab| inside the term as well, which adds a viscosity
/// proportional to the local strain rate (about 2 % at the Taylor–Green vortex's initial state);
/// as a model of a Newtonian fluid the term is kept linear, and 2c + 2|w_ab| is used only for the
/// CFL limit.
///
/// α is set from the kinematic viscosity so that the continuum limit of the sum is ν∇²v (+2ν∇∇·v):
/// expanding v_b to second order gives ν = α v_sig h (d+1)⟨q⟩/(4d(d+2)) with ⟨q⟩ the kernel's first
/// radial moment, so with v_sig → 2c, α = 2d(d+2)ν/((d+1)⟨q⟩ c h̄). For the 2D cubic spline this is
/// the original's α = (112/15)ν/(cH); the original used that 2D-cubic value for every kernel and
/// dimension (bug 5 of section 7), here it follows the kernel.
#[derive(Copy, Clone, Debug, Default)]
pub struct Monaghan;

impl<V: Vector> Viscosity<V> for Monaghan {
    const NAME: &'static str = "Monaghan";
    const DIFFUSION_FACTOR: f64 = 0.06;
    #[inline(always)]
    fn accel<W: PairVector>(
        pair: &Pair<W>,
        rho_a: W::R,
        rho_b: W::R,
        m_b: W::R,
        k: &ViscConsts,
    ) -> (W, W::R) {
        // α v_sig w/(ρ_a + ρ_b) with α = K_M ν/(c h̄), v_sig = 2c, w = v̂_ab·r_ab/r: one division;
        // 2 K_M ν is the same for every pair (computed once per loop)
        let vr = pair.dv.dot(pair.dr);
        let s = pair.hbar * (rho_a + rho_b);
        let inv = W::R::splat(1.0) / (s * pair.r);
        let coeff = W::R::splat(2.0 * k.monaghan_k * k.nu) * m_b * vr * inv;
        let w_abs = (vr * inv * s).abs();
        (pair.grad_w * coeff, W::R::splat(2.0 * k.c) + w_abs * 2.0)
    }
}
