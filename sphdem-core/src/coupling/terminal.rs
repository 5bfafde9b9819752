//! Terminal velocities of the validation cases (Robinson et al. 2014, `coupling-and-dem.md`
//! §2.1–2.2): what a grain, or a rigid porous block of grains, settles at under gravity g in a
//! fluid at rest, given its diameter d and density ρ_p.

use super::drag::{sphere_volume, DiFelice, DragLaw, Fluid};
use glam::DVec3;

/// The Stokes relaxation time τ_p = ρ_p d²/(18 μ) of a grain.
pub fn stokes_relaxation_time(fluid: &Fluid, d: f64, density: f64) -> f64 {
    density * d * d / (18.0 * fluid.viscosity)
}

/// The Stokes terminal velocity v_t = (ρ_p − ρ_f) g d²/(18 μ) of a single grain; its transient
/// from rest is v(t) = v_t (1 − e^(−t/τ_p)).
pub fn stokes_terminal_velocity(fluid: &Fluid, d: f64, density: f64, g: f64) -> f64 {
    (density - fluid.density) * g * d * d / (18.0 * fluid.viscosity)
}

/// The Archimedes number Ar = d³ (ρ_p/ρ_f − 1) g/ν².
pub fn archimedes(fluid: &Fluid, d: f64, density: f64, g: f64) -> f64 {
    let nu = fluid.kinematic_viscosity();
    d * d * d * (density / fluid.density - 1.0) * g / (nu * nu)
}

/// The Di Felice settling velocity of grains at porosity ε: the slip Reynolds number Re that
/// solves C_d(Re) Re² = (4/3) Ar ε^(1+χ(Re)) (the force balance of a porous block, drag =
/// ε (ρ_p − ρ_f) V g, with the closed-column slip U_s = |v|), found by bisection on log Re, and
/// v = Re ν/d. At ε = 1 it is the single grain's terminal velocity (C_d Re² = (4/3) Ar).
pub fn di_felice_settling_velocity(fluid: &Fluid, d: f64, density: f64, g: f64, eps: f64) -> f64 {
    let ar = archimedes(fluid, d, density, g);
    let excess = |re: f64| {
        DiFelice::drag_coefficient(re) * re * re
            - 4.0 / 3.0 * ar * eps.powf(1.0 + DiFelice::chi(re))
    };
    let (mut lo, mut hi) = (1e-12f64.ln(), 1e6f64.ln());
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if excess(mid.exp()) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    (0.5 * (lo + hi)).exp() * fluid.kinematic_viscosity() / d
}

/// The settling speed of a single grain released from rest in still fluid at time `t`, with
/// drag law `law` (at ε = 1): the solution of m dv/dt = (ρ_p − ρ_f) V g − f_d(v) by fourth-order
/// Runge–Kutta in 2000 steps (the transient of the authors' `integrateVel.py`). Positive
/// downwards.
pub fn settling_transient(
    law: &impl DragLaw,
    fluid: &Fluid,
    d: f64,
    density: f64,
    g: f64,
    t: f64,
) -> f64 {
    let volume = sphere_volume(d);
    let mass = density * volume;
    let weight = (density - fluid.density) * volume * g;
    // the drag on a grain sinking at v: the slip of still fluid is −v (upwards)
    let accel = |v: f64| (weight - law.force(fluid, d, 1.0, DVec3::new(0.0, 0.0, v)).z) / mass;
    let n = 2000;
    let h = t / n as f64;
    let mut v = 0.0;
    for _ in 0..n {
        let k1 = accel(v);
        let k2 = accel(v + 0.5 * h * k1);
        let k3 = accel(v + 0.5 * h * k2);
        let k4 = accel(v + h * k3);
        v += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: f64 = 9.81;
    const D: f64 = 100e-6;
    const RHO_P: f64 = 2500.0;
    const WATER: Fluid = Fluid {
        density: 1000.0,
        viscosity: 8.9e-4,
    };
    const GLYCEROL: Fluid = Fluid {
        density: 1150.0,
        viscosity: 8.9e-3,
    };
    const AIR: Fluid = Fluid {
        density: 1.1839,
        viscosity: 1.86e-5,
    };

    fn within(x: f64, table: f64, tol: f64) {
        assert!((x / table - 1.0).abs() < tol, "{x:e} against {table:e}");
    }

    #[test]
    fn single_grain_table() {
        // coupling-and-dem.md §2.1: Stokes v_t and τ_p, Di Felice v_t (three figures)
        within(stokes_terminal_velocity(&WATER, D, RHO_P, G), 9.19e-3, 1e-3);
        within(
            stokes_terminal_velocity(&GLYCEROL, D, RHO_P, G),
            8.27e-4,
            1e-3,
        );
        within(stokes_relaxation_time(&WATER, D, RHO_P), 1.56e-3, 2e-3);
        within(archimedes(&WATER, D, RHO_P, G), 18.6, 2e-3);
        within(
            di_felice_settling_velocity(&WATER, D, RHO_P, G, 1.0),
            7.61e-3,
            1e-3,
        );
        within(
            di_felice_settling_velocity(&GLYCEROL, D, RHO_P, G, 1.0),
            8.38e-4,
            1e-3,
        );
        within(
            di_felice_settling_velocity(&AIR, D, RHO_P, G, 1.0),
            0.501,
            1e-3,
        );
    }

    #[test]
    fn porous_block_table() {
        // coupling-and-dem.md §2.2, the ε^(1+χ) convention
        for (eps, glycerol, water, air) in [
            (0.5, 3.30e-5, 3.52e-4, 2.73e-2),
            (0.6, 7.74e-5, 8.13e-4, 6.23e-2),
            (0.8, 2.97e-4, 2.96e-3, 0.213),
            (0.95, 6.61e-4, 6.16e-3, 0.415),
        ] {
            within(
                di_felice_settling_velocity(&GLYCEROL, D, RHO_P, G, eps),
                glycerol,
                2e-3,
            );
            within(
                di_felice_settling_velocity(&WATER, D, RHO_P, G, eps),
                water,
                2e-3,
            );
            within(
                di_felice_settling_velocity(&AIR, D, RHO_P, G, eps),
                air,
                2e-3,
            );
        }
    }

    #[test]
    fn the_transient_is_stokes_and_ends_at_the_terminal_velocity() {
        use crate::coupling::drag::Stokes;
        // Stokes: v(t) = v_t (1 − e^(−t/τ_p)) exactly
        let (vt, tau) = (
            stokes_terminal_velocity(&WATER, D, RHO_P, G),
            stokes_relaxation_time(&WATER, D, RHO_P),
        );
        for t in [0.3 * tau, tau, 3.0 * tau] {
            let v = settling_transient(&Stokes, &WATER, D, RHO_P, G, t);
            let exact = vt * (1.0 - (-t / tau).exp());
            assert!((v / exact - 1.0).abs() < 1e-9, "{v} against {exact}");
        }
        // Di Felice: it ends at the settling velocity of the force balance
        let v = settling_transient(&DiFelice, &WATER, D, RHO_P, G, 20.0 * tau);
        let vt = di_felice_settling_velocity(&WATER, D, RHO_P, G, 1.0);
        assert!((v / vt - 1.0).abs() < 1e-6, "{v} against {vt}");
    }
}
