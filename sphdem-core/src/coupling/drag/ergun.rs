//! Ergun drag in its textbook two-fluid form (Gidaspow, "Multiphase flow and fluidization",
//! 1994): the interphase momentum coefficient of a dense bed,
//!
//! β = 150 (1 − ε)² μ/(ε d²) + 1.75 (1 − ε) ρ_f |w|/d,
//!
//! per unit bed volume, so the force on one grain is f = β w V_p/(1 − ε) with V_p = π d³/6.
//! This is the textbook form, not the original code's (which writes β on the superficial slip
//! and differs from it by powers of ε, `coupling-and-dem.md` §1.3): it is the pressure drop of
//! the packed beds the law was fitted to, shared among the grains of the bed.

use super::{sphere_volume, DragLaw, Fluid};
use glam::DVec3;

/// Textbook Ergun drag: f = V_p β (u − v)/(1 − ε).
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct Ergun;

impl Ergun {
    /// The coefficient β of the textbook Ergun law at porosity ε and slip speed |w|.
    #[inline]
    pub fn beta(fluid: &Fluid, d: f64, eps: f64, speed: f64) -> f64 {
        let solid = 1.0 - eps;
        150.0 * solid * solid * fluid.viscosity / (eps * d * d)
            + 1.75 * solid * fluid.density * speed / d
    }
}

impl DragLaw for Ergun {
    #[inline]
    fn force(&self, fluid: &Fluid, d: f64, eps: f64, slip: DVec3) -> DVec3 {
        // β/(1 − ε) written out, so ε → 1 has no 0/0
        let per_grain = 150.0 * (1.0 - eps) * fluid.viscosity / (eps * d * d)
            + 1.75 * fluid.density * slip.length() / d;
        slip * (sphere_volume(d) * per_grain)
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{along_the_slip, rel, D, WATER};
    use super::*;

    #[test]
    fn hand_value() {
        // ε = 0.8, w = 5 mm/s: β = 150 · 0.04 · 8.9e-4/(0.8 · 1e-8) + 1.75 · 0.2 · 1000 · 5e-3/1e-4
        // = 667 500 + 17 500 = 685 000 kg/(m³ s); f = π/6 (1e-4)³ · 685 000 · 5e-3/0.2
        // = 8.966629e-9 N
        assert!(rel(Ergun::beta(&WATER, D, 0.8, 5e-3), 685_000.0) < 1e-12);
        let f = Ergun.force(&WATER, D, 0.8, DVec3::new(0.0, 0.0, 5e-3));
        assert!(rel(f.z, 8.966_629_032e-9) < 1e-9, "{f}");
        along_the_slip(Ergun, 0.5);
    }
}
