//! Fickian particle shifting (Xu, Stansby & Laurence 2009; Lind et al. 2012), seed option
//! `PARTICLE_SHIFTING`, applied through v̂'s role as the transport velocity of the seed.
//!
//! A Lagrangian lattice is strained without limit at hyperbolic stagnation points, where particles
//! line up and the SPH sums lose consistency (the Taylor–Green vortex of standard WCSPH loses most
//! of its energy by t = 2). After each step every fluid particle is moved down the gradient of the
//! particle concentration C_a = Σ_b V_b W_ab,
//!
//! δr_a = −D h_a² ∇C_a,  ∇C_a = Σ_b V_b ∇_a W_ab,  |δr_a| ≤ 0.2 PSEP,
//!
//! and its velocity and density are carried to the new position by a first-order Taylor
//! expansion, φ_a ← φ_a + δr_a·∇φ_a with ∇φ_a = Σ_b V_b (φ_b − φ_a) ∇_a W_ab, so the shift
//! re-samples the fields instead of moving fluid.

use super::Pair;
use crate::lanes::{Lanes, PairVector, Wide};
use crate::vector::Vector;

/// The sums one particle needs: ∇C, ∇ρ and the gradient of each velocity component (summed
/// over one pair at a time, or on several lanes).
#[derive(Copy, Clone, Debug, Default)]
pub struct ShiftSums<V: PairVector> {
    /// ∇C_a = Σ_b V_b ∇W_ab.
    pub grad_c: V,
    /// ∇ρ_a.
    pub grad_dens: V,
    /// ∇(v_a)_i for i < NDIM.
    pub grad_v: [V; 3],
}

impl<V: PairVector> ShiftSums<V> {
    /// Add the contribution of neighbour b (volume `vol_b`) to particle a, with
    /// v_ab = v_a − v_b and ρ_ab = ρ_a − ρ_b.
    #[inline(always)]
    pub fn add(&mut self, pair: &Pair<V>, vol_b: V::R, v_ab: V, dens_ab: V::R) {
        let g = pair.grad_w * vol_b;
        self.grad_c += g;
        // φ_b − φ_a = −(φ_a − φ_b)
        self.grad_dens -= g * dens_ab;
        for d in 0..V::NDIM {
            self.grad_v[d] -= g * v_ab.component(d);
        }
    }
}

impl<V: Vector, R: Wide> ShiftSums<Lanes<V, R>> {
    /// The sums of the lanes added ([`Wide::sum`]).
    #[inline(always)]
    pub fn sum(&self) -> ShiftSums<V> {
        ShiftSums {
            grad_c: self.grad_c.sum(),
            grad_dens: self.grad_dens.sum(),
            grad_v: self.grad_v.map(|g| g.sum()),
        }
    }
}

impl<V: Vector> ShiftSums<V> {
    /// The shift δr = −D h² ∇C, limited to `max_len`.
    #[inline(always)]
    pub fn displacement(&self, coeff: f64, h: f64, max_len: f64) -> V {
        let dr = self.grad_c * (-coeff * h * h);
        let len = dr.norm();
        if len > max_len {
            dr * (max_len / len)
        } else {
            dr
        }
    }

    /// The change of velocity δr·∇v carried by the shift `dr`.
    #[inline(always)]
    pub fn velocity_change(&self, dr: V) -> V {
        let mut dv = V::ZERO;
        for d in 0..V::NDIM {
            dv.set(d, dr.dot(self.grad_v[d]));
        }
        dv
    }
}
