//! The SPH pressure force in its two symmetric, momentum-conserving forms, with optional
//! anti-clumping (Monaghan 2000), original-behaviour.md section 2.2:
//!
//! - Monaghan's (2005, eq. 3.2): a_a = −Σ_b m_b (P_a/ρ_a² + P_b/ρ_b²) ∇_a W_ab, the fluid's;
//! - the density-ratio form of Colagrossi & Landrini (2003, eq. 11):
//!   a_a = −Σ_b m_b (P_a + P_b)/(ρ_a ρ_b) ∇_a W_ab, the form for a density that jumps at fixed
//!   particle volume, used with `LIQ_DEM`.
//!
//! Why `LIQ_DEM` needs the second: there ρ is the superficial density ρ̂ = ερ, which follows the
//! porosity (ρ̂ = 0.8ρ inside a block of ε = 0.8) while every particle keeps the volume PSEP^d, and
//! the pressure P(ρ̂/ε) depends on the particle's own position through ε. In Monaghan's form a
//! particle's own pressure multiplies Σ_b m_b ∇W_ab = ∇ρ̂ = ρ∇ε, so a particle displaced by ξ
//! along ∇ε (its pressure falls by c²ρ ∇ε·ξ/ε) is pushed on by c²(∇ε·ξ)∇ε/ε³: the particle-scale
//! mode that SPH does not resist grows at about c|∇ε|/ε^(3/2) (measured: ≈ 1.5e3 1/s at the faces
//! of the porous block at NX = 20, a blow-up within 10 ms). In the density-ratio form the own
//! pressure multiplies Σ_b (m_b/ρ̂_b) ∇W_ab, the gradient of one, which vanishes.

use super::Pair;
use crate::lanes::{PairVector, Real};

/// The factor of a particle's own pressure P that the pair sums read: P/ρ² in Monaghan's form,
/// P itself in the density-ratio form (`density_ratio`).
#[inline(always)]
pub fn own_factor(press: f64, dens: f64, density_ratio: bool) -> f64 {
    if density_ratio {
        press
    } else {
        press / (dens * dens)
    }
}

/// The contribution of b to a_a = −Σ_b m_b (s_ab + A_ab) ∇_a W_ab, with s_ab = P_a/ρ_a² + P_b/ρ_b²
/// (Monaghan) or (P_a + P_b)/(ρ_a ρ_b) (`density_ratio`), from the [`own_factor`]s `own_a` and
/// `own_b`.
///
/// `anticlumping` is Monaghan's (2000) term A_ab = ε|s_ab| (W_ab/W(Δp))^n with ε = 0.01, n = 4 and
/// Δp the initial spacing, passed as the kernel ratio `w_ratio`. It multiplies ∇W (the original
/// broadcast it as a scalar into every component: bug 1 of section 7).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn pressure_term<V: PairVector>(
    pair: &Pair<V>,
    m_b: V::R,
    own_a: V::R,
    own_b: V::R,
    dens_a: V::R,
    dens_b: V::R,
    density_ratio: bool,
    anticlumping: Option<V::R>,
) -> V {
    let mut s = if density_ratio {
        (own_a + own_b) / (dens_a * dens_b)
    } else {
        own_a + own_b
    };
    if let Some(w_ratio) = anticlumping {
        let r2 = w_ratio * w_ratio;
        s += V::R::splat(0.01) * s.abs() * r2 * r2;
    }
    pair.grad_w * (-m_b * s)
}
