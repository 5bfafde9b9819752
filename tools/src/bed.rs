//! `validate ergun`: water driven through the fixed periodic bed (projects/ergun) by an imposed
//! pressure drop; the measured superficial velocity against the target, and the pressure
//! gradient against Ergun's equation and Darcy's law at the measured velocity.

use crate::figures;
use ergun::{driving_gradient, ergun_gradient, flow, Case, Drag};
use sphdem_mpi::driver::DriverError;
use std::path::Path;

/// `validate ergun`: the bed of `case` in `dir`; the table, the plot; PASS when the superficial
/// velocity is within `bound` (relative) of the target and the fluid's pressure gradient within
/// `bound` of the bed's balance with this build's drag law at the measured velocity (with the
/// default ERGUN build, Ergun's equation).
pub fn validate(case: &Case, dir: &Path, bound: f64) -> Result<bool, DriverError> {
    let dir = dir.join(format!(
        "ergun_re{}_e{}_nx{}",
        case.re, case.porosity, case.nx
    ));
    let (n, s, eps) = case.lattice();
    let run = flow(case, &dir)?;
    let target = case.target_velocity();
    println!(
        "fixed bed: {n}³ grains (d = 200 µm) on a lattice of spacing {:.4} mm (ε = {eps:.4}), \
         water, NX = {}, target Re = {}, ΔP = {:.4e} Pa over L",
        1e3 * s,
        case.nx,
        case.re,
        case.pressure_drop()
    );
    println!("   t (s)        U (m/s)      -dP/dx (Pa/m)");
    for p in &run.samples {
        println!("   {:.4e}   {:.5e}   {:.5e}", p.t, p.u, p.gradient);
    }
    let png = dir.join("ergun_velocity.png");
    let samples: Vec<_> = run.samples.iter().map(|p| (p.t, p.u, target)).collect();
    figures::measured_against(
        &png,
        &format!(
            "Fixed bed, ε = {eps:.3}, Re = {}, NX = {}",
            case.re, case.nx
        ),
        ["time (ms)", "superficial velocity (mm/s)"],
        ["target", "sphdem"],
        &samples,
    )?;
    println!("   plot: {}", png.display());
    let (ergun, darcy) = ergun_gradient(eps, run.velocity);
    let model = driving_gradient(&Drag::default(), eps, run.velocity);
    let imposed = case.pressure_drop() / ergun::custom_constants::L;
    let velocity_error = run.velocity / target - 1.0;
    let gradient_error = run.gradient / model - 1.0;
    println!(
        "   superficial velocity {:.5e} m/s against the target {target:.5e}: {:+.2} % (Re = {:.4})",
        run.velocity,
        100.0 * velocity_error,
        case.re * (1.0 + velocity_error)
    );
    println!(
        "   pressure gradient in the fluid {:.5e} Pa/m (imposed ΔP/L {imposed:.5e}): against this \
         build's drag law at the measured U {model:.5e}: {:+.2} %; against Ergun's equation \
         {ergun:.5e}: {:+.2} %; against Darcy {darcy:.5e}: {:+.2} %",
        run.gradient,
        100.0 * gradient_error,
        100.0 * (run.gradient / ergun - 1.0),
        100.0 * (run.gradient / darcy - 1.0)
    );
    println!("{}", crate::coupled_speed(&run.report, n * n * n));
    let ok = velocity_error.abs() < bound && gradient_error.abs() < bound;
    println!(
        "   {} (velocity and pressure gradient within {:.1} %)",
        if ok { "PASS" } else { "FAIL" },
        100.0 * bound
    );
    Ok(ok)
}
