//! Drag laws: the force of the fluid on one grain from the slip between them.
//!
//! Every law is written for the same inputs, in SI units: the fluid ([`Fluid`]: density ρ_f and
//! dynamic viscosity μ), the grain diameter d, the porosity ε (fluid volume fraction) around
//! the grain, and the slip w = u − v of the intrinsic fluid velocity u over the grain velocity
//! v. The force is along w. The superficial slip is U_s = ε w (Robinson et al. 2014, and
//! `coupling-and-dem.md` §1.3, which gives each law as the original code has it).

mod di_felice;
mod ergun;
mod gidaspow;
mod stokes;

pub use di_felice::DiFelice;
pub use ergun::Ergun;
pub use gidaspow::{Gidaspow, WenYu};
pub use stokes::Stokes;

use glam::DVec3;

/// The fluid a drag law acts in.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Fluid {
    /// Density ρ_f (kg/m³).
    pub density: f64,
    /// Dynamic viscosity μ (Pa s).
    pub viscosity: f64,
}

impl Fluid {
    /// The kinematic viscosity ν = μ/ρ_f (m²/s).
    pub fn kinematic_viscosity(&self) -> f64 {
        self.viscosity / self.density
    }
}

/// A drag law: the force on one grain of diameter `d` at porosity `eps` with slip `slip` = u − v
/// (N, along the slip; zero for zero slip).
pub trait DragLaw: Copy + Send + Sync + 'static {
    /// The drag force on the grain.
    fn force(&self, fluid: &Fluid, d: f64, eps: f64, slip: DVec3) -> DVec3;
}

/// The volume π d³/6 of a sphere of diameter d.
#[inline]
pub fn sphere_volume(d: f64) -> f64 {
    std::f64::consts::PI / 6.0 * d * d * d
}

/// The particle Reynolds number Re_p = ρ_f |U| d/μ of a speed |U|.
#[inline]
pub fn reynolds(fluid: &Fluid, d: f64, speed: f64) -> f64 {
    fluid.density * speed * d / fluid.viscosity
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Water (ρ_f = 1000 kg/m³, μ = 8.9e-4 Pa s) and the paper's grain, d = 100 µm.
    pub const WATER: Fluid = Fluid {
        density: 1000.0,
        viscosity: 8.9e-4,
    };
    pub const D: f64 = 100e-6;

    /// The relative difference of a and b.
    pub fn rel(a: f64, b: f64) -> f64 {
        (a / b - 1.0).abs()
    }

    /// Every law gives a force along the slip, and none at zero slip.
    pub fn along_the_slip(law: impl DragLaw, eps: f64) {
        let slip = DVec3::new(1e-3, -2e-3, 4e-3);
        let f = law.force(&WATER, D, eps, slip);
        assert!(f.cross(slip).length() < 1e-12 * f.length() * slip.length());
        assert!(f.dot(slip) > 0.0);
        assert_eq!(law.force(&WATER, D, eps, DVec3::ZERO), DVec3::ZERO);
    }
}
