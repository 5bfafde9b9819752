//! The corrected kernel gradient (Bonet & Lok 1999, Comput. Methods Appl. Mech. Eng. 180, 97,
//! section 4; seed option `CORRECTED_GRADIENT`, original-behaviour.md section 2.5), here in the
//! continuity equation.
//!
//! ∇̃_a W_ab = L_a ∇_a W_ab,
//! L_a = [Σ_b V_b ∇_a W_ab ⊗ (r_b − r_a)]⁻¹ = [−Σ_b V_b ∇_a W_ab ⊗ r_ab]⁻¹,
//!
//! so that Σ_b V_b (f_b − f_a) ∇̃_a W_ab is the exact gradient of any linear field f, and
//! Σ_b V_b (v_b − v_a)·∇̃_a W_ab the exact divergence of any linear velocity, also at a free
//! surface where the neighbours are one-sided. The continuity equation then reads
//! dρ_a/dt = Σ_b m_b v̂_ab·∇̃_a W_ab, which for a uniform density and a linear velocity is −ρ∇·v̂
//! to round-off, where the plain sum is off by up to 68 % at the corner of a free patch
//! (h = 2 PSEP, `tests/tests/corrected_gradient.rs`).
//!
//! L_a is built from the same symmetrised pair gradient the continuity sum uses, in a sweep of
//! its own before it (over the end-of-step neighbours). Where the matrix is singular (a pivot
//! below 1e-10 of its largest entry: an isolated particle, or all neighbours on a line) L_a is
//! the identity, as in the original.
//!
//! Differences from the original: the original corrected every gradient of the step (pressure and
//! viscous forces too) and used Bonet and Lok's mixed form, the gradient of the Shepard-normalised
//! kernel W/S, S = V_a W_0 + Σ_b V_b W_ab, with γ = Σ_b V_b ∇W in place of the W_ab-weighted
//! γ of the paper. Here the correction is the paper's plain gradient correction, in the
//! continuity equation only: a corrected ∇W is no longer antisymmetric in (a, b), so in the
//! momentum equation it would give up the exact conservation of momentum that the pressure and
//! viscous sums have.

use crate::lanes::{PairVector, Real};

/// The sums of one particle's correction matrix, M = −Σ_b V_b ∇_a W_ab ⊗ r_ab, for one pair or
/// several side by side.
#[derive(Copy, Clone, Debug, Default)]
pub struct CorrectionSums<W: PairVector> {
    m: [[W::R; 3]; 3],
}

impl<W: PairVector> CorrectionSums<W> {
    /// Add neighbour b (or several side by side, [`crate::lanes::Lanes`]) with r_ab = `dr`,
    /// ∇_a W_ab = `grad_w` and volume `vol`.
    #[inline(always)]
    pub fn add(&mut self, dr: W, grad_w: W, vol: W::R) {
        for i in 0..W::NDIM {
            let g = grad_w.component(i) * vol;
            for j in 0..W::NDIM {
                self.m[i][j] -= g * dr.component(j);
            }
        }
    }
}

impl<V: crate::vector::Vector, R: crate::lanes::Wide> CorrectionSums<crate::lanes::Lanes<V, R>> {
    /// The sums of the lanes added ([`crate::lanes::Wide::sum`]).
    pub fn sum(&self) -> CorrectionSums<V> {
        let mut m = [[0.0; 3]; 3];
        for (row, lanes) in m.iter_mut().zip(&self.m) {
            for (x, l) in row.iter_mut().zip(lanes) {
                *x = l.sum();
            }
        }
        CorrectionSums { m }
    }
}

/// The correction matrix L_a of one particle.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct GradientCorrection {
    l: [[f64; 3]; 3],
}

impl Default for GradientCorrection {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl GradientCorrection {
    /// No correction.
    pub const IDENTITY: Self = GradientCorrection {
        l: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
    };

    /// L = M⁻¹ for the sums `s` in `ndim` dimensions, or the identity where M is singular.
    pub fn of<V: crate::vector::Vector>(s: &CorrectionSums<V>) -> Self {
        invert(s.m, V::NDIM).map_or(Self::IDENTITY, |l| GradientCorrection { l })
    }

    /// L·g, for one vector or several side by side.
    #[inline(always)]
    pub fn apply<W: PairVector>(&self, g: W) -> W {
        let mut c = [W::R::splat(0.0); 3];
        for (i, ci) in c.iter_mut().enumerate().take(W::NDIM) {
            for j in 0..W::NDIM {
                *ci += g.component(j) * self.l[i][j];
            }
        }
        W::from_components(c)
    }
}

/// The inverse of the leading n×n block of `m` (Gauss–Jordan with partial pivoting), or `None` if
/// a pivot falls below 1e-10 of the largest entry.
fn invert(mut m: [[f64; 3]; 3], n: usize) -> Option<[[f64; 3]; 3]> {
    let scale = m[..n]
        .iter()
        .flat_map(|row| row[..n].iter())
        .fold(0.0_f64, |s, x| s.max(x.abs()));
    let mut inv = GradientCorrection::IDENTITY.l;
    for k in 0..n {
        let p = (k..n).max_by(|&i, &j| m[i][k].abs().total_cmp(&m[j][k].abs()))?;
        let pivot = m[p][k];
        if pivot.is_nan() || pivot.abs() <= 1e-10 * scale {
            return None;
        }
        m.swap(k, p);
        inv.swap(k, p);
        for j in 0..n {
            m[k][j] /= pivot;
            inv[k][j] /= pivot;
        }
        for i in (0..n).filter(|&i| i != k) {
            let f = m[i][k];
            let (mk, ik) = (m[k], inv[k]);
            for j in 0..n {
                m[i][j] -= f * mk[j];
                inv[i][j] -= f * ik[j];
            }
        }
    }
    Some(inv)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DVec2, DVec3};

    /// L·M = I for a 3×3 matrix that needs a row swap; a singular one gives the identity.
    #[test]
    fn inverts_and_falls_back_to_the_identity() {
        let m = [[0.0, 2.0, 1.0], [1.0, 1.0, 0.0], [2.0, 0.0, 3.0]];
        let l = invert(m, 3).unwrap();
        let lm = |i: usize, j: usize| (0..3).map(|k| l[i][k] * m[k][j]).sum::<f64>();
        for (i, j) in (0..3).flat_map(|i| (0..3).map(move |j| (i, j))) {
            let id = if i == j { 1.0 } else { 0.0 };
            assert!((lm(i, j) - id).abs() < 1e-15, "({i}, {j}): {}", lm(i, j));
        }
        let s = CorrectionSums::<DVec3> {
            m: [[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 1.0, 1.0]],
        };
        assert_eq!(GradientCorrection::of(&s), GradientCorrection::IDENTITY);
    }

    /// The matrix of one particle and its neighbours, applied to the gradients, makes
    /// Σ_b V_b (f_b − f_a)∇̃W the gradient of a linear f for arbitrary (one-sided) neighbours.
    #[test]
    fn corrected_gradient_of_a_linear_field_is_exact() {
        let grad_f = DVec2::new(0.7, -1.3);
        let nb = [(0.1, 0.02), (0.05, 0.08), (0.12, -0.03), (0.02, 0.11)]
            .map(|(x, y)| (DVec2::new(x, y), 1e-3 * (1.0 + x)));
        // a made-up but fixed "kernel gradient" per neighbour, pointing from b to a
        let grad = |r_ab: DVec2| r_ab * -(1.0 + r_ab.length());
        let mut s = CorrectionSums::<DVec2>::default();
        for &(rb, vol) in &nb {
            s.add(-rb, grad(-rb), vol);
        }
        let l = GradientCorrection::of(&s);
        let g: DVec2 = nb
            .iter()
            .map(|&(rb, vol)| l.apply(grad(-rb)) * (vol * grad_f.dot(rb)))
            .fold(DVec2::ZERO, |a, b| a + b);
        assert!((g - grad_f).length() < 1e-14, "{g}");
    }
}
