//! The symmetric SPH pressure force (Monaghan 2005, eq. 3.2) with optional anti-clumping
//! (Monaghan 2000), original-behaviour.md section 2.2.

use super::Pair;
use crate::lanes::{PairVector, Real};

/// The contribution of b to a_a = −Σ_b m_b (P_a/ρ_a² + P_b/ρ_b² + A_ab) ∇_a W_ab.
///
/// `anticlumping` is Monaghan's (2000) term A_ab = ε|P_a/ρ_a² + P_b/ρ_b²| (W_ab/W(Δp))^n with
/// ε = 0.01, n = 4 and Δp the initial spacing, passed as the kernel ratio `w_ratio`. It multiplies
/// ∇W (the original broadcast it as a scalar into every component: bug 1 of section 7).
#[inline(always)]
pub fn pressure_term<V: PairVector>(
    pair: &Pair<V>,
    m_b: V::R,
    pdr2_a: V::R,
    pdr2_b: V::R,
    anticlumping: Option<V::R>,
) -> V {
    let mut s = pdr2_a + pdr2_b;
    if let Some(w_ratio) = anticlumping {
        let r2 = w_ratio * w_ratio;
        s += V::R::splat(0.01) * s.abs() * r2 * r2;
    }
    pair.grad_w * (-m_b * s)
}
