//! Stokes drag (creeping flow, Re_p ≪ 1), as the original codes it: f = 3π μ d ε w, i.e.
//! 3π μ d times the superficial slip U_s = ε w (`coupling-and-dem.md` §1.3).

use super::{DragLaw, Fluid};
use glam::DVec3;

/// Stokes drag on the superficial slip: f = 3π μ d ε (u − v).
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct Stokes;

impl DragLaw for Stokes {
    #[inline]
    fn force(&self, fluid: &Fluid, d: f64, eps: f64, slip: DVec3) -> DVec3 {
        slip * (3.0 * std::f64::consts::PI * fluid.viscosity * d * eps)
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{along_the_slip, rel, D, WATER};
    use super::*;

    #[test]
    fn hand_value() {
        // 3π · 8.9e-4 Pa s · 1e-4 m · 0.8 · 5e-3 m/s = 3.35522e-9 N
        let f = Stokes.force(&WATER, D, 0.8, DVec3::new(0.0, 0.0, 5e-3));
        assert!(rel(f.z, 3.355_220_954e-9) < 1e-9, "{f}");
        along_the_slip(Stokes, 0.7);
    }
}
