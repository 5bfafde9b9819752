//! The weakly compressible SPH terms (original-behaviour.md section 2.2–2.3), each as a pure
//! function of one particle pair, so the loops that apply them are written once (see `data`).

pub mod continuity;
pub mod corrected_gradient;
pub mod density_diffusion;
pub mod eos;
pub mod grad_h;
pub mod pair_state;
pub mod pressure;
pub mod reinit;
pub mod shifting;
pub mod viscosity;

use crate::lanes::PairVector;

/// What every pair term needs about a pair (a, b): r_ab, |r_ab|, v̂_ab, the symmetrised kernel
/// gradient ∇_a W_ab = ½[∇W(h_a) + ∇W(h_b)] and h̄ = (h_a + h_b)/2. For one pair (`V` a spatial
/// vector) or several side by side (`V` = [`crate::lanes::Lanes`]).
#[derive(Copy, Clone, Debug)]
pub struct Pair<V: PairVector> {
    /// r_ab = r_a − r_b.
    pub dr: V,
    /// |r_ab|.
    pub r: V::R,
    /// v̂_ab = v̂_a − v̂_b.
    pub dv: V,
    /// ∇_a W_ab (symmetrised in h).
    pub grad_w: V,
    /// h̄ = (h_a + h_b)/2.
    pub hbar: V::R,
}
