//! `validate sediment`: one grain released in a settled column of fluid (projects/sediment),
//! its own settling velocity against the analytic transient of its drag law (Stokes:
//! v_t(1 − e^(−t/τ_p)); Di Felice: the integrated force balance), and the terminal velocity.

use crate::figures;
use sediment::{settle, Case, FluidName, SedimentWith, Settling};
use sphdem_core::coupling::drag::{DiFelice, Stokes};
use sphdem_mpi::driver::DriverError;
use std::path::Path;

/// The drag law and coupling of a validation run.
#[derive(Copy, Clone, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Model {
    /// Two-way, Di Felice drag (the project's default)
    #[value(name = "di-felice")]
    DiFelice,
    /// One-way (the fluid feels nothing), Stokes drag
    #[value(name = "one-way-stokes")]
    OneWayStokes,
    /// Two-way, Stokes drag
    #[value(name = "stokes")]
    Stokes,
}

/// Run the grain at `nx` fluid particles across the column in `fluid` with `model`, in `dir`.
pub fn run(nx: usize, fluid: FluidName, model: Model, dir: &Path) -> Result<Settling, DriverError> {
    let case = Case {
        nx,
        fluid,
        ..Default::default()
    };
    match model {
        Model::DiFelice => settle::<SedimentWith<DiFelice, false>>(&case, dir),
        Model::OneWayStokes => settle::<SedimentWith<Stokes, true>>(&case, dir),
        Model::Stokes => settle::<SedimentWith<Stokes, false>>(&case, dir),
    }
}

/// `validate sediment`: the run at `nx` in `fluid`, the table of v(t) against the analytic
/// transient and the plot; PASS when the terminal velocity is within `bound` (relative).
pub fn validate(
    nx: usize,
    fluid: FluidName,
    model: Model,
    dir: &Path,
    bound: f64,
) -> Result<bool, DriverError> {
    let name = format!("{fluid:?}").to_lowercase();
    let dir = dir.join(format!("sediment_{name}_{model:?}_nx{nx}").to_lowercase());
    let s = run(nx, fluid, model, &dir)?;
    println!("sediment: one grain (d = 100 µm, ρ_p = 2500) in {name}, NX = {nx}, {model:?}");
    println!("   t − t_release (s)   v (m/s)       analytic (m/s)   error");
    for (t, v, a) in &s.samples {
        println!(
            "   {t:.5e}         {v:.5e}   {a:.5e}      {:+.2} %",
            100.0 * (v / a - 1.0)
        );
    }
    let png = dir.join("sediment_velocity.png");
    figures::measured_against(
        &png,
        &format!("One grain settling in {name}, NX = {nx}, {model:?}"),
        ["time after release (ms)", "settling velocity (mm/s)"],
        ["analytic", "sphdem grain"],
        &s.samples,
    )?;
    println!("   plot: {}", png.display());
    println!(
        "   terminal velocity {:+.3} % of the analytic; largest transient error {:.3} % of v_t; {} steps in {:.2} s",
        100.0 * s.terminal_error,
        100.0 * s.transient_error,
        s.steps,
        s.seconds
    );
    let ok = s.terminal_error.abs() < bound;
    println!(
        "   {} (terminal velocity within {:.1} %)",
        if ok { "PASS" } else { "FAIL" },
        100.0 * bound
    );
    Ok(ok)
}
