//! Morris' viscosity (Morris, Fox & Zhu 1997, eq. 8), seed option `VISC_MORRIS`.

use super::{ViscConsts, Viscosity};
use crate::lanes::{PairVector, Real};
use crate::sph::Pair;
use crate::vector::Vector;

/// a_a = Σ_b m_b ν(ρ_a + ρ_b)/(ρ_a ρ_b) (r_ab·∇_a W_ab)/(r_ab² + 0.01h̄²) v̂_ab, v_sig = 2c.
#[derive(Copy, Clone, Debug, Default)]
pub struct Morris;

impl<V: Vector> Viscosity<V> for Morris {
    const NAME: &'static str = "Morris";
    const DIFFUSION_FACTOR: f64 = 0.125;
    #[inline(always)]
    fn accel<W: PairVector>(
        pair: &Pair<W>,
        rho_a: W::R,
        rho_b: W::R,
        m_b: W::R,
        k: &ViscConsts,
    ) -> (W, W::R) {
        let coeff = m_b * k.nu * (rho_a + rho_b) * pair.dr.dot(pair.grad_w)
            / (rho_a * rho_b * (pair.r * pair.r + W::R::splat(0.01) * pair.hbar * pair.hbar));
        (pair.dv * coeff, W::R::splat(2.0 * k.c))
    }
}
