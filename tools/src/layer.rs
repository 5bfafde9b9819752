//! `validate rayleigh_taylor`: the grain layer above clear fluid (projects/rayleigh_taylor); the
//! growth rate of its lower face's mode against Chandrasekhar's viscous estimate and the inviscid
//! √(Agk), reported as ratios.

use crate::figures;
use rayleigh_taylor::{grow, Case};
use sphdem_mpi::driver::DriverError;
use std::path::Path;

/// `validate rayleigh_taylor`: the layer of `case` in `dir`; the amplitude table, the plot (the
/// measured amplitude against the fitted growth); PASS when the measured rate lies between
/// `1 − bound` times the viscous estimate and `1 + bound` times the inviscid one (the reference's
/// acceptance: between the two, reported as ratios).
pub fn validate(case: &Case, dir: &Path, bound: f64) -> Result<bool, DriverError> {
    let name = format!("{:?}", case.fluid).to_lowercase();
    let dir = dir.join(format!(
        "rayleigh_taylor_{name}_e{}_nx{}",
        case.porosity, case.nx
    ));
    let (n, s, eps) = case.lattice();
    let g = grow(case, &dir)?;
    println!(
        "grain layer: {n} × {n} lattice of spacing {:.4} mm (ε = {eps:.4}), {} grains, in {name}, \
         NX = {}, k = {:.1} 1/m",
        1e3 * s,
        rayleigh_taylor::grains(case).len(),
        case.nx,
        case.wavenumber()
    );
    println!("   t − t_release (s)   amplitude (m)");
    for (t, a) in &g.samples {
        println!("   {t:.5e}         {a:.5e}");
    }
    // the fitted growth from the first amplitude, for the plot
    let a0 = g.samples[0].1;
    let fitted: Vec<(f64, f64, f64)> = g
        .samples
        .iter()
        .map(|&(t, a)| (t, a, a0 * (g.rate * t).cosh()))
        .collect();
    let png = dir.join("rayleigh_taylor_amplitude.png");
    figures::measured_against(
        &png,
        &format!("Grain layer, ε = {eps:.3}, {name}, NX = {}", case.nx),
        ["time after release (ms)", "amplitude (mm)"],
        ["a₀ cosh(bt), b fitted", "sphdem"],
        &fitted,
    )?;
    println!("   plot: {}", png.display());
    let e = g.estimates;
    println!(
        "   growth rate {:.3} 1/s: {:.3} × the viscous estimate {:.3} (Chandrasekhar, \
         Krieger–Dougherty suspension), {:.3} × the inviscid √(Agk) = {:.3}",
        g.rate,
        g.rate / e.viscous,
        e.viscous,
        g.rate / e.inviscid,
        e.inviscid
    );
    println!(
        "{}",
        crate::coupled_speed(&g.report, rayleigh_taylor::grains(case).len())
    );
    let ok = g.rate > (1.0 - bound) * e.viscous && g.rate < (1.0 + bound) * e.inviscid;
    println!(
        "   {} (between the viscous and the inviscid estimate, within {:.0} %)",
        if ok { "PASS" } else { "FAIL" },
        100.0 * bound
    );
    Ok(ok)
}
