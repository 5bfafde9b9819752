//! Variable smoothing length with the grad-h correction (Springel & Hernquist 2002, MNRAS 333,
//! 649; Monaghan 2002, MNRAS 335, 843; in the notation of Price 2012, J. Comput. Phys. 231, 759),
//! scheme option `VAR_H` (original-behaviour.md section 2.5).
//!
//! Each particle's smoothing length follows its density,
//!
//! h_a = HFAC (m_a/ρ_a)^{1/d},
//!
//! set again after every half update of ρ, so h_a ρ_a^{1/d} = HFAC m_a^{1/d} at all times. A
//! Lagrangian derivation with this constraint gives the grad-h factor
//!
//! Ω_a = 1 − (∂h_a/∂ρ_a) Σ_b m_b ∂W_ab(h_a)/∂h_a = 1 + h_a/(d ρ_a) Σ_b m_b ∂W_ab(h_a)/∂h_a
//!
//! (∂h/∂ρ = −h/(dρ); the sum includes b = a, whose ∂W/∂h = −dσ_d h^{-(d+1)} K(0)), and the
//! momentum and continuity equations
//!
//! a_a = −Σ_b m_b [P_a/(Ω_a ρ_a²) ∇_a W_ab(h_a) + P_b/(Ω_b ρ_b²) ∇_a W_ab(h_b)],
//! dρ_a/dt = (1/Ω_a) Σ_b m_b v̂_ab·∇_a W_ab(h_a).
//!
//! Each particle's own Ω goes with its own kernel: the pair force is antisymmetric in (a, b)
//! whatever the Ω's, so momentum is conserved exactly. The original divided the b term by Ω_a
//! too, which leaves m_a m_b (1/Ω_a − 1/Ω_b)[P_a/ρ_a² ∇W(h_a) + P_b/ρ_b² ∇W(h_b)] unbalanced in
//! every pair whose Ω's differ (fixed here). The viscous terms keep the symmetrised gradient
//! ½[∇W(h_a) + ∇W(h_b)], symmetric as before, and so does the anti-clumping term.
//!
//! Here Ω is computed in a sweep of its own before the force sum (the neighbours' Ω_b enter it)
//! and within the continuity sum, from the positions and h of that sweep; it is never carried
//! from one sweep to the next, so a restart needs none (the `omega` field in a restart is the
//! value of the last sweep, for output). The density itself is the evolved one, not the summed
//! Σ_b m_b W_ab(h_a), so h and ρ need no iteration (as in the original).

use super::Pair;
use crate::kernel::{KernelShape, ScaledKernel};
use crate::lanes::{PairVector, Real};
use crate::vector::Vector;

/// h = HFAC (m/ρ)^{1/d} in `ndim` dimensions.
#[inline(always)]
pub fn smoothing_length(hfac: f64, mass: f64, dens: f64, ndim: usize) -> f64 {
    let volume = mass / dens;
    hfac * match ndim {
        1 => volume,
        2 => volume.sqrt(),
        _ => volume.cbrt(),
    }
}

/// The contribution of b to Σ_b m_b ∂W_ab(h_a)/∂h_a (for one pair or several side by side), with
/// a's kernel factors `ka`.
#[inline(always)]
pub fn omega_term<K: KernelShape, V: Vector, R: Real>(ka: &ScaledKernel<R>, r: R, m_b: R) -> R {
    m_b * ka.dw_dh::<K, V>(r)
}

/// Ω_a = 1 + h_a/(d ρ_a) (m_a ∂W(0, h_a)/∂h + `sum`), with `sum` = Σ_{b≠a} m_b ∂W_ab(h_a)/∂h_a.
#[inline(always)]
pub fn omega<K: KernelShape, V: Vector>(ka: &ScaledKernel, mass: f64, dens: f64, sum: f64) -> f64 {
    let own = mass * ka.dw_dh::<K, V>(0.0);
    1.0 + ka.h / (V::NDIM as f64 * dens) * (own + sum)
}

/// The contribution of b to the grad-h pressure acceleration of a,
/// −m_b [own_a F(r, h_a) + own_b F(r, h_b)] r_ab with own = P/(Ω ρ²) and ∇_a W_ab(h) = r_ab F(r, h)
/// (`f_a`, `f_b`), plus, with `anticlumping` (the kernel ratio (W_ab/W(Δp)) of
/// [`crate::sph::pressure::pressure_term`]), Monaghan's term in the symmetrised gradient,
/// −m_b ε|own_a + own_b| (W_ab/W(Δp))^4 ∇_a W_ab, ε = 0.01.
#[inline(always)]
pub fn pressure_term<V: PairVector>(
    pair: &Pair<V>,
    f_a: V::R,
    f_b: V::R,
    m_b: V::R,
    own_a: V::R,
    own_b: V::R,
    anticlumping: Option<V::R>,
) -> V {
    let main = pair.dr * (-m_b * (own_a * f_a + own_b * f_b));
    match anticlumping {
        Some(w_ratio) => {
            let r2 = w_ratio * w_ratio;
            main + pair.grad_w * (-m_b * V::R::splat(0.01) * (own_a + own_b).abs() * r2 * r2)
        }
        None => main,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::{CubicSpline, Normalised, Quintic, Wendland};
    use glam::{DVec2, DVec3};

    /// ∂W/∂h against a central difference of W in h, for three kernels, inside the support, at
    /// its edge region and at r = 0: agreement to 1e-7 of the largest |∂W/∂h| (the difference's
    /// truncation and round-off at a step of 1e-5 h).
    #[test]
    fn dw_dh_is_the_derivative_of_w() {
        fn check<K: Normalised<V>, V: Vector>() {
            let h = 0.13;
            let scale = K::dw_dh(0.0, h).abs();
            for q in [0.0, 0.3, 0.9, 1.1, 1.7, 2.5] {
                let r = q * h;
                let eps = 1e-5 * h;
                let fd = (K::w(r, h + eps) - K::w(r, h - eps)) / (2.0 * eps);
                let exact = K::dw_dh(r, h);
                assert!(
                    (exact - fd).abs() < 1e-7 * scale,
                    "{} {}D q = {q}: {exact} against {fd}",
                    K::NAME,
                    V::NDIM
                );
            }
        }
        check::<CubicSpline, DVec2>();
        check::<Wendland, DVec3>();
        check::<Quintic, DVec2>();
    }

    /// h = HFAC (m/ρ)^{1/d}: 1.5·(8/1000)^{1/3} = 0.3 in 3D, 2·(0.01/1000)^{1/2} = 0.0063246 in 2D.
    #[test]
    fn smoothing_length_by_hand() {
        assert!((smoothing_length(1.5, 8.0, 1000.0, 3) - 0.3).abs() < 1e-15);
        assert!((smoothing_length(2.0, 0.01, 1000.0, 2) - 2.0 * 1e-5f64.sqrt()).abs() < 1e-15);
        assert!((smoothing_length(2.0, 0.01, 1000.0, 1) - 2e-5).abs() < 1e-18);
    }

    /// The pair terms of (a, b) and (b, a) with any Ω's cancel, m_a a_ab + m_b a_ba = 0:
    /// r_ab, F and the own factors as seen from b are those from a, swapped and mirrored. The
    /// original's form, the b term divided by Ω_a (a's sum) or Ω_b (b's), leaves a fraction
    /// 1 − Ω_a/Ω_b of a's pair force unbalanced (6.7 % for Ω_a = 0.97, Ω_b = 1.04).
    #[test]
    fn pair_forces_balance() {
        let dr = DVec2::new(0.03, -0.02);
        let (f_a, f_b) = (-120.0, -95.0);
        let (m_a, m_b) = (1.2e-3, 0.9e-3);
        // P/(Ω ρ²) with different Ω's
        let (omega_a, omega_b) = (0.97, 1.04);
        let (p_a, p_b) = (2.0e3 / 1010.0f64.powi(2), 1.5e3 / 990.0f64.powi(2));
        let (own_a, own_b) = (p_a / omega_a, p_b / omega_b);
        let pair = |dr: DVec2, g: f64| Pair {
            dr,
            r: dr.length(),
            dv: DVec2::ZERO,
            grad_w: dr * g,
            hbar: 0.05,
        };
        let g = 0.5 * (f_a + f_b);
        for ratio in [None, Some(0.7)] {
            let ab = pressure_term(&pair(dr, g), f_a, f_b, m_b, own_a, own_b, ratio);
            let ba = pressure_term(&pair(-dr, g), f_b, f_a, m_a, own_b, own_a, ratio);
            let net = ab * m_a + ba * m_b;
            assert!(
                net.length() < 1e-15 * (ab * m_a).length(),
                "{ratio:?}: {net}"
            );
        }
        // the original: a's sum divides P_b/ρ_b² by Ω_a, b's sum P_a/ρ_a² by Ω_b
        let ab = pressure_term(&pair(dr, g), f_a, f_b, m_b, own_a, p_b / omega_a, None);
        let ba = pressure_term(&pair(-dr, g), f_b, f_a, m_a, own_b, p_a / omega_b, None);
        let unbalanced = (ab * m_a + ba * m_b).length() / (ab * m_a).length();
        let expected = 1.0 - omega_a / omega_b;
        assert!(
            (unbalanced - expected).abs() < 1e-12,
            "the original's form: {unbalanced} against {expected}"
        );
    }
}
