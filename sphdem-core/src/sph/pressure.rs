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

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    /// A pair with ∇_a W = (1, −2, 0.5) (the rest does not enter the pressure term).
    fn pair() -> Pair<DVec3> {
        Pair {
            dr: DVec3::X,
            r: 1.0,
            dv: DVec3::ZERO,
            grad_w: DVec3::new(1.0, -2.0, 0.5),
            hbar: 1.0,
        }
    }

    /// Both forms against the hand values: m_b = 2, P_a = 3, P_b = 5, ρ_a = 2, ρ_b = 4 give
    /// s = 3/4 + 5/16 = 17/16 (Monaghan) and (3 + 5)/8 = 1 (density ratio), a_a = −m_b s ∇W.
    #[test]
    fn hand_values() {
        let (m, pa, pb, ra, rb) = (2.0, 3.0, 5.0, 2.0, 4.0);
        let grad = pair().grad_w;
        for (ratio, s) in [(false, 17.0 / 16.0), (true, 1.0)] {
            let (own_a, own_b) = (own_factor(pa, ra, ratio), own_factor(pb, rb, ratio));
            let a = pressure_term(&pair(), m, own_a, own_b, ra, rb, ratio, None);
            assert!((a + grad * (m * s)).length() < 1e-14, "{ratio}: {a}");
        }
    }

    /// A constant pressure pushes a particle whose neighbours' density differs from its own in
    /// Monaghan's form, and not in the density-ratio form when the neighbours stand for equal
    /// volumes (m_b/ρ_b the same) on both sides: the term that made the porous block unstable.
    #[test]
    fn constant_pressure_at_a_density_jump() {
        let p = 10.0;
        // a at density 1 between b (density 1, at −x) and c (density 0.8, at +x), volumes 1
        let (left, right) = (
            Pair {
                grad_w: DVec3::X,
                ..pair()
            },
            Pair {
                grad_w: -DVec3::X,
                ..pair()
            },
        );
        let total = |ratio: bool| {
            let own = |rho: f64| own_factor(p, rho, ratio);
            pressure_term(&left, 1.0, own(1.0), own(1.0), 1.0, 1.0, ratio, None)
                + pressure_term(&right, 0.8, own(1.0), own(0.8), 1.0, 0.8, ratio, None)
        };
        // Monaghan: −(10 + 10) + 0.8 (10 + 10/0.64) = 0.5 along x
        assert!(
            (total(false) - 0.5 * DVec3::X).length() < 1e-12,
            "Monaghan: {}",
            total(false)
        );
        assert!(
            total(true).length() < 1e-14,
            "density ratio: {}",
            total(true)
        );
    }
}
