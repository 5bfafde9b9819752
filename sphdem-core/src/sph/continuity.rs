//! The SPH continuity equation (Monaghan 2005, eq. 2.29; original-behaviour.md section 2.2).

use super::Pair;
use crate::lanes::PairVector;

/// The contribution of b to dρ_a/dt = Σ_b m_b v̂_ab·∇_a W_ab (b ∈ sph, sphBoundary).
#[inline(always)]
pub fn dddt_term<V: PairVector>(pair: &Pair<V>, m_b: V::R) -> V::R {
    m_b * pair.dv.dot(pair.grad_w)
}
