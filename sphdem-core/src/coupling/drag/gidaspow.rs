//! Gidaspow drag (Gidaspow, "Multiphase flow and fluidization", 1994): the textbook
//! [`Ergun`] law in dense beds (ε ≤ 0.8) and the Wen–Yu law (Wen & Yu, Chem. Eng. Prog. Symp.
//! Ser. 62, 100–111, 1966) in dilute ones,
//!
//! β = ¾ C_d ρ_f |w| (1 − ε) ε^(−2.65)/d, C_d = 24/Re (1 + 0.15 Re^0.687) (Re < 1000, else
//! 0.44), Re = ε ρ_f |w| d/μ,
//!
//! with the force on one grain f = β w V_p/(1 − ε). Beyond the seed, which has it only in a
//! comparison script (`coupling-and-dem.md` §1.3).

use super::{reynolds, sphere_volume, DragLaw, Ergun, Fluid};
use glam::DVec3;

/// The Wen–Yu law on its own.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct WenYu;

impl WenYu {
    /// The Schiller–Naumann drag coefficient C_d = 24/Re (1 + 0.15 Re^0.687), 0.44 from
    /// Re = 1000 on.
    #[inline]
    pub fn drag_coefficient(re: f64) -> f64 {
        if re < 1000.0 {
            24.0 / re * (1.0 + 0.15 * re.powf(0.687))
        } else {
            0.44
        }
    }
}

impl DragLaw for WenYu {
    #[inline]
    fn force(&self, fluid: &Fluid, d: f64, eps: f64, slip: DVec3) -> DVec3 {
        let speed = slip.length();
        if speed == 0.0 {
            return DVec3::ZERO;
        }
        let re = reynolds(fluid, d, eps * speed);
        // β/(1 − ε) written out
        let per_grain =
            0.75 * Self::drag_coefficient(re) * fluid.density * speed * eps.powf(-2.65) / d;
        slip * (sphere_volume(d) * per_grain)
    }
}

/// Gidaspow: [`Ergun`] for ε ≤ 0.8, [`WenYu`] above.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct Gidaspow;

impl DragLaw for Gidaspow {
    #[inline]
    fn force(&self, fluid: &Fluid, d: f64, eps: f64, slip: DVec3) -> DVec3 {
        if eps <= 0.8 {
            Ergun.force(fluid, d, eps, slip)
        } else {
            WenYu.force(fluid, d, eps, slip)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{along_the_slip, rel, D, WATER};
    use super::*;

    #[test]
    fn hand_value() {
        // ε = 0.9, w = 5 mm/s: Re = 0.9 · 1000 · 5e-3 · 1e-4/8.9e-4 = 0.505618,
        // C_d = 24/0.505618 (1 + 0.15 · 0.505618^0.687) = 51.92329,
        // f = π/6 (1e-4)³ · ¾ · 51.92329 · 1000 · 5e-3 · 0.9^(−2.65)/1e-4 · 5e-3 = 6.739372e-9 N
        assert!(rel(WenYu::drag_coefficient(0.505_617_977_528), 51.923_291_3) < 1e-8);
        let w = DVec3::new(0.0, 0.0, 5e-3);
        let f = Gidaspow.force(&WATER, D, 0.9, w);
        assert!(rel(f.z, 6.739_372_445e-9) < 1e-9, "{f}");
        // the dense side is Ergun's
        assert_eq!(
            Gidaspow.force(&WATER, D, 0.8, w),
            Ergun.force(&WATER, D, 0.8, w)
        );
        along_the_slip(Gidaspow, 0.85);
        along_the_slip(WenYu, 0.95);
    }
}
