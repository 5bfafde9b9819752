//! `validate sediment`: one grain released in a settled column of fluid (projects/sediment),
//! its own settling velocity against the analytic transient of its drag law (Stokes:
//! v_t(1 − e^(−t/τ_p)); Di Felice: the integrated force balance), and the terminal velocity.

use crate::{figures, io_err, make_dir, run_from_start};
use sediment::{analytic_speed, Case, FluidName, Grain, SedimentWith};
use sphdem_core::coupling::drag::{DiFelice, DragLaw, Stokes};
use sphdem_io::{globals_file, naming};
use sphdem_mpi::driver::{grains_base, run_coupled, write_coupled_initial, DriverError, SetupArgs};
use std::path::Path;

/// One validation run of the settling grain.
pub struct Settling {
    /// Time after the release and the measured and analytic settling speeds (downwards), at
    /// each output after the release.
    pub samples: Vec<(f64, f64, f64)>,
    /// The measured terminal velocity (mean of the last quarter of the samples) over the
    /// analytic one, minus one.
    pub terminal_error: f64,
    /// The largest |v − v_analytic| over the samples, relative to the terminal velocity.
    pub transient_error: f64,
    /// Fluid steps and wall-clock seconds stepping.
    pub steps: u64,
    /// Seconds.
    pub seconds: f64,
}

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
    match model {
        Model::DiFelice => run_with::<DiFelice, false>(nx, fluid, dir),
        Model::OneWayStokes => run_with::<Stokes, true>(nx, fluid, dir),
        Model::Stokes => run_with::<Stokes, false>(nx, fluid, dir),
    }
}

fn run_with<D: DragLaw + Default, const ONE_WAY: bool>(
    nx: usize,
    fluid: FluidName,
    dir: &Path,
) -> Result<Settling, DriverError> {
    make_dir(dir)?;
    let case = Case {
        nx,
        fluid,
        ..Default::default()
    };
    let init = dir.join("sediment").to_string_lossy().into_owned();
    let out = dir.join("out").to_string_lossy().into_owned();
    let setup = SetupArgs {
        name: init.clone(),
        force: true,
    };
    write_coupled_initial::<Grain>(
        &setup,
        sediment::initial_fluid(&case),
        sediment::params(&case),
        sediment::grains(),
        sediment::grain_box(&case),
        sediment::dem_params(fluid),
        sediment::walls(),
    )?;
    let report = run_coupled(
        &run_from_start(&init, &out, true),
        sediment::walls(),
        sediment::coupling::<SedimentWith<D, ONE_WAY>>,
    )?;
    let table = globals_file::read_table(&naming::globals(&out, 0))?;
    let times = table
        .column("time")
        .ok_or_else(|| io_err(Path::new(&out), "the Globals file has no time column"))?;
    let release = sediment::custom_constants::RELEASE_TIME;
    let f = fluid.fluid();
    let mut samples = Vec::new();
    for (k, &t) in times.iter().enumerate() {
        if t <= release {
            continue;
        }
        let (_, v) = crate::positions_and_velocities(&grains_base(&out), k as u64)?;
        samples.push((
            t - release,
            -v[2],
            analytic_speed(&D::default(), &f, t - release),
        ));
    }
    let vt = analytic_speed(
        &D::default(),
        &f,
        50.0 * samples.last().map_or(1.0, |s| s.0),
    );
    let tail = &samples[samples.len() * 3 / 4..];
    let measured = tail.iter().map(|s| s.1).sum::<f64>() / tail.len() as f64;
    let transient_error = samples
        .iter()
        .map(|s| (s.1 - s.2).abs() / vt)
        .fold(0.0, f64::max);
    Ok(Settling {
        terminal_error: measured / vt - 1.0,
        transient_error,
        samples,
        steps: report.steps,
        seconds: report.step_seconds,
    })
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
    figures::sediment(
        &png,
        &format!("One grain settling in {name}, NX = {nx}, {model:?}"),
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
