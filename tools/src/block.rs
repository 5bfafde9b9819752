//! `validate porous_block`: the rigid porous block (projects/porous_block) settling through the
//! closed column, its terminal speed against the Di Felice force balance at the block's
//! porosity (C_d Re² = (4/3) Ar ε^(1+χ)).

use crate::figures;
use porous_block::{reference_velocity, sink, Case};
use sphdem_mpi::driver::DriverError;
use std::path::Path;

/// `validate porous_block`: the block of `case` in `dir`; the table of its speed against the
/// reference and the plot; PASS when the terminal speed is within `bound` (relative) of the
/// reference at the block's porosity.
pub fn validate(case: &Case, dir: &Path, bound: f64) -> Result<bool, DriverError> {
    let name = format!("{:?}", case.fluid).to_lowercase();
    let dir = dir.join(format!(
        "porous_block_{name}_e{}_nx{}",
        case.porosity, case.nx
    ));
    let (n, s, eps) = case.lattice();
    let s_run = sink(case, &dir)?;
    let v_ref = reference_velocity(case, eps);
    println!(
        "porous block: {n} × {n} lattice of spacing {:.4} mm (ε = {eps:.4}), {} grains, in {name}, NX = {}",
        1e3 * s,
        porous_block::grains(case).len(),
        case.nx
    );
    println!("   t − t_release (s)   v (m/s)");
    for (t, v) in &s_run.samples {
        println!("   {t:.5e}         {v:.5e}");
    }
    let png = dir.join("porous_block_velocity.png");
    let samples: Vec<(f64, f64, f64)> = s_run.samples.iter().map(|&(t, v)| (t, v, v_ref)).collect();
    figures::measured_against(
        &png,
        &format!("Porous block, ε = {eps:.3}, {name}, NX = {}", case.nx),
        ["time after release (ms)", "block velocity (mm/s)"],
        ["Di Felice, ε^(1+χ)", "sphdem block"],
        &samples,
    )?;
    let error = s_run.terminal / v_ref - 1.0;
    let seen_ref = reference_velocity(case, s_run.seen);
    println!("   plot: {}", png.display());
    println!(
        "   terminal {:.5e} m/s against {v_ref:.5e} (Di Felice, ε^(1+χ), at ε = {eps:.4}): {:+.2} %",
        s_run.terminal,
        100.0 * error
    );
    println!(
        "   the fluid inside the block sees ε = {:.4} (reference there {seen_ref:.5e}: {:+.2} %)",
        s_run.seen,
        100.0 * (s_run.terminal / seen_ref - 1.0)
    );
    println!(
        "{}",
        crate::coupled_speed(&s_run.report, porous_block::grains(case).len())
    );
    let ok = error.abs() < bound;
    println!(
        "   {} (terminal speed within {:.1} %)",
        if ok { "PASS" } else { "FAIL" },
        100.0 * bound
    );
    Ok(ok)
}
