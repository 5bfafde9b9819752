//! Viscosity terms (original-behaviour.md section 2.3), one file per model.

mod artificial;
mod cleary;
mod monaghan;
mod morris;

pub use artificial::{Additive, Artificial};
pub use cleary::{cleary_factor, Cleary};
pub use monaghan::Monaghan;
pub use morris::Morris;

use super::Pair;
use crate::kernel::{radial_moment, Normalised};
use crate::lanes::PairVector;
use crate::vector::Vector;

/// The constants shared by the viscosity models of one simulation.
#[derive(Copy, Clone, Debug)]
pub struct ViscConsts {
    /// Kinematic viscosity ν (VISCOSITY).
    pub nu: f64,
    /// Speed of sound c (SPSOUND).
    pub c: f64,
    /// K_M = 2d(d+2)/((d+1)⟨q⟩), the factor relating Monaghan's α to ν for the chosen kernel and
    /// dimension: α = K_M ν/(c h̄) (see [`Monaghan`]).
    pub monaghan_k: f64,
    /// α of the artificial viscosity (`ALPHA_ARTIFICIAL`, [`crate::scheme::Scheme`]), used only
    /// by [`Artificial`].
    pub alpha_artificial: f64,
}

impl ViscConsts {
    /// The constants for kernel `K` in the dimension of `V`.
    pub fn new<K: Normalised<V>, V: Vector>(nu: f64, c: f64) -> Self {
        let d = V::NDIM as f64;
        let mean_q = radial_moment::<K, V>(1);
        ViscConsts {
            nu,
            c,
            monaghan_k: 2.0 * d * (d + 2.0) / ((d + 1.0) * mean_q),
            alpha_artificial: 0.0,
        }
    }

    /// These constants with the artificial viscosity's α.
    pub fn with_alpha_artificial(self, alpha: f64) -> Self {
        ViscConsts {
            alpha_artificial: alpha,
            ..self
        }
    }
}

/// A viscosity model: the acceleration b exerts on a, and the pair's signal velocity.
pub trait Viscosity<V: Vector>: Send + Sync + 'static {
    /// Name for reports.
    const NAME: &'static str;
    /// The viscous timestep limit is dt ≤ DIFFUSION_FACTOR·h̄²/ν.
    const DIFFUSION_FACTOR: f64;
    /// (acceleration on a due to b, signal velocity v_sig for the CFL limit 0.6·h̄/v_sig), for
    /// one pair or several side by side.
    fn accel<W: PairVector>(
        pair: &Pair<W>,
        rho_a: W::R,
        rho_b: W::R,
        m_b: W::R,
        k: &ViscConsts,
    ) -> (W, W::R);
}
