//! The constants of a coupled run and their checks (seed section 6.2.2): the fluid, the
//! coupling length h_c of the porosity and reaction sums (`LIQ_DEM_COUPLING_RADIUS` = the
//! kernel support · h_c), and the porosity floor; and the coupling time-step limit
//! Δt ≤ τ_p/5, with τ_p = ρ_p d²/(18 μ) the Stokes relaxation time of the lightest-smallest
//! grain (Robinson et al. 2014; `coupling-and-dem.md` §1.4).

use super::drag::Fluid;
use super::terminal::stokes_relaxation_time;
use crate::error::SimError;

/// The constants of the coupling.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct CouplingConstants {
    /// The fluid the drag laws see.
    pub fluid: Fluid,
    /// The coupling radius `LIQ_DEM_COUPLING_RADIUS`: the reach of the porosity and reaction
    /// sums (the coupling kernel's support times h_c).
    pub radius: f64,
    /// The porosity floor, in (0, 1) (0.37 in the seed).
    pub floor: f64,
    /// The lattice spacing (BFAC·PSEP) of the fluid's wall particles, which the grains collide
    /// with ([`crate::dem::scheme::DemScheme::WALL_PARTICLE_CONTACTS`]); `None` if the fluid has
    /// no wall particles.
    pub wall_spacing: Option<f64>,
}

impl CouplingConstants {
    /// The coupling time-step limit τ_p/5 for grains of diameter `d` and density `density`.
    pub fn time_step_limit(&self, d: f64, density: f64) -> f64 {
        stokes_relaxation_time(&self.fluid, d, density) / 5.0
    }

    /// Check the constants for grains of diameter `d` and density `density` stepped at
    /// `dem_dt`, each failure one line naming the value and the fix: the fluid's density and
    /// viscosity positive; the floor inside (0, 1); a coupling radius at least the grain's
    /// diameter (a shorter one sees a grain as a spike, not a volume fraction); and a DEM step
    /// within the coupling limit τ_p/5 (a fluid step cannot resolve the drag of a grain whose own
    /// step is longer).
    pub fn check(&self, d: f64, density: f64, dem_dt: f64) -> Result<(), SimError> {
        let bad = |msg: String| Err(SimError::Config(msg));
        let Fluid {
            density: rho_f,
            viscosity: mu,
        } = self.fluid;
        if !(rho_f > 0.0 && mu > 0.0 && rho_f.is_finite() && mu.is_finite()) {
            return bad(format!(
                "the fluid's density {rho_f} kg/m³ and viscosity {mu} Pa s must be positive"
            ));
        }
        if !(self.floor > 0.0 && self.floor < 1.0) {
            return bad(format!(
                "the porosity floor {} must lie in (0, 1); the seed's is 0.37",
                self.floor
            ));
        }
        // NaN fails too
        if self.radius.is_nan() || self.radius < d {
            return bad(format!(
                "LIQ_DEM_COUPLING_RADIUS = {:.4e} m is smaller than the grain diameter {d:.4e} m; \
                 use at least the diameter (the seed's is about 2 h, h = 1.5 PSEP)",
                self.radius
            ));
        }
        let limit = self.time_step_limit(d, density);
        // (a step set to the limit itself passes, whatever the rounding of either)
        if dem_dt.is_nan() || dem_dt > limit * (1.0 + 1e-12) {
            return bad(format!(
                "the DEM time step {dem_dt:.4e} s is above the coupling limit τ_p/5 = {limit:.4e} s \
                 (τ_p = ρ_p d²/(18 μ)); use DEM_DT ≤ {limit:.4e} s, e.g. a stiffer spring"
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's column: water, d = 100 µm, ρ_p = 2500 kg/m³, coupling radius 2 h = 1.2 mm.
    fn paper() -> CouplingConstants {
        CouplingConstants {
            fluid: Fluid {
                density: 1000.0,
                viscosity: 8.9e-4,
            },
            radius: 1.2e-3,
            floor: 0.37,
            wall_spacing: None,
        }
    }

    fn message(r: Result<(), SimError>) -> String {
        r.expect_err("refused").to_string()
    }

    #[test]
    fn the_paper_passes_and_its_limit_is_tau_over_5() {
        // τ_p = 2500 · (1e-4)² / (18 · 8.9e-4) = 1.5605e-3 s; /5 = 3.1211e-4 s
        let c = paper();
        assert!((c.time_step_limit(1e-4, 2500.0) / 3.121_098_6e-4 - 1.0).abs() < 1e-7);
        // the paper's DEM step, t_c/50 = 51 µs
        assert_eq!(c.check(1e-4, 2500.0, 51e-6), Ok(()));
    }

    #[test]
    fn bad_input_is_one_line_naming_the_value_and_the_fix() {
        let floor = message(
            CouplingConstants {
                floor: 1.2,
                ..paper()
            }
            .check(1e-4, 2500.0, 5e-5),
        );
        assert!(
            floor.contains("floor 1.2") && floor.contains("(0, 1)"),
            "{floor}"
        );
        let zero = message(
            CouplingConstants {
                floor: 0.0,
                ..paper()
            }
            .check(1e-4, 2500.0, 5e-5),
        );
        assert!(zero.contains("floor 0 "), "{zero}");
        let radius = message(
            CouplingConstants {
                radius: 5e-5,
                ..paper()
            }
            .check(1e-4, 2500.0, 5e-5),
        );
        assert!(
            radius.contains("LIQ_DEM_COUPLING_RADIUS = 5.0000e-5") && radius.contains("at least"),
            "{radius}"
        );
        let dt = message(paper().check(1e-4, 2500.0, 1e-3));
        assert!(
            dt.contains("1.0000e-3 s is above the coupling limit") && dt.contains("3.1211e-4"),
            "{dt}"
        );
        for m in [floor, zero, radius, dt] {
            assert!(!m.contains('\n'), "{m}");
        }
    }
}
