//! Di Felice drag (R. Di Felice, "The voidage function for fluid–particle interaction
//! systems", Int. J. Multiphase Flow 20, 153–159, 1994), as the original codes it
//! (`coupling-and-dem.md` §1.3): on the superficial slip U_s = ε w,
//!
//! f = ½ ρ_f C_d (π d²/4) |U_s| U_s ε^(−χ), C_d = (0.63 + 4.8/√Re_p)², Re_p = ρ_f |U_s| d/μ,
//! χ = 3.7 − 0.65 exp(−(1.5 − log₁₀ Re_p)²/2).

use super::{reynolds, DragLaw, Fluid};
use glam::DVec3;

/// Di Felice drag with the Dallavalle drag coefficient and the voidage exponent χ(Re_p).
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct DiFelice;

impl DiFelice {
    /// The drag coefficient C_d = (0.63 + 4.8/√Re)² of a single sphere (Dallavalle).
    #[inline]
    pub fn drag_coefficient(re: f64) -> f64 {
        let c = 0.63 + 4.8 / re.sqrt();
        c * c
    }

    /// The voidage exponent χ = 3.7 − 0.65 exp(−(1.5 − log₁₀ Re)²/2).
    #[inline]
    pub fn chi(re: f64) -> f64 {
        let x = 1.5 - re.log10();
        3.7 - 0.65 * (-0.5 * x * x).exp()
    }
}

impl DragLaw for DiFelice {
    #[inline]
    fn force(&self, fluid: &Fluid, d: f64, eps: f64, slip: DVec3) -> DVec3 {
        let us = slip * eps;
        let speed = us.length();
        if speed == 0.0 {
            return DVec3::ZERO;
        }
        let re = reynolds(fluid, d, speed);
        let area = 0.25 * std::f64::consts::PI * d * d;
        us * (0.5
            * fluid.density
            * Self::drag_coefficient(re)
            * area
            * speed
            * eps.powf(-Self::chi(re)))
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{along_the_slip, rel, D, WATER};
    use super::*;

    #[test]
    fn hand_value() {
        // ε = 0.8, w = 5 mm/s: U_s = 4 mm/s, Re = 1000 · 4e-3 · 1e-4 / 8.9e-4 = 0.449438,
        // C_d = (0.63 + 4.8/√0.449438)² = 60.6824, χ = 3.582003,
        // f = ½ · 1000 · 60.6824 · π (1e-4)²/4 · (4e-3)² · 0.8^(−3.582003) = 8.479579e-9 N
        assert!(rel(DiFelice::drag_coefficient(0.449_438_202_247), 60.682_359_2) < 1e-8);
        assert!(rel(DiFelice::chi(0.449_438_202_247), 3.582_003_110) < 1e-9);
        let f = DiFelice.force(&WATER, D, 0.8, DVec3::new(0.0, 0.0, 5e-3));
        assert!(rel(f.z, 8.479_579_052e-9) < 1e-9, "{f}");
        along_the_slip(DiFelice, 0.6);
    }
}
