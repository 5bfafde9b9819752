//! `sphdem validate still_tank`: water at rest in a tank of dummy wall particles
//! (projects/still_tank) run end to end; the pressure of the lowest fluid layer against ρg times
//! its depth, and the largest fluid speed against √(gH), over time, with a plot. PASS when,
//! after the start-up (the first quarter of the run), the pressure is within the bound and the
//! speed below 1e-3 √(gH).

use crate::{figures, io_err, make_dir};
use sphdem_io::{globals_file, naming};
use sphdem_mpi::driver::DriverError;
use std::path::Path;
use still_tank::custom_constants::DEPTH;
use still_tank::{Case, StillTank};

/// The named point arrays (first component of each) of rank 0's piece of output `k` of `out`.
pub fn point_arrays(out: &str, k: u64, names: &[&str]) -> Result<Vec<Vec<f64>>, DriverError> {
    let path = naming::output_vtu(out, k, 0);
    let vtu = sphdem_io::vtk::Vtu::read(&path)?;
    names
        .iter()
        .map(|name| {
            vtu.point_array(name)
                .map(|a| a.values.to_f64())
                .ok_or_else(|| io_err(&path, format!("no {name} array; was it written by sphdem?")))
        })
        .collect()
}

/// The still tank's state at one output.
#[derive(Copy, Clone, Debug)]
pub struct TankState {
    /// Time (s).
    pub time: f64,
    /// Mean pressure of the lowest fluid layer over ρg times its depth, minus one.
    pub pressure_error: f64,
    /// Largest fluid speed over √(gH).
    pub speed: f64,
}

/// The state of output `k` of `out`, a tank of spacing `dx`, at time `time`.
pub fn tank_state(out: &str, k: u64, dx: f64, time: f64) -> Result<TankState, DriverError> {
    let (r, v) = crate::positions_and_velocities(out, k)?;
    let [iam, press] =
        <[Vec<f64>; 2]>::try_from(point_arrays(out, k, &["iam", "press"])?).expect("two arrays");
    let (pressure_error, speed) = still_tank::tank_errors(&r, &v, &iam, &press, dx);
    Ok(TankState {
        time,
        pressure_error,
        speed,
    })
}

/// Run the still tank at `nx` particles over the depth into `dir`; true when, after the first
/// quarter of the run, the lowest layer's pressure is within `bound` of ρg times its depth and
/// the largest speed is below 1e-3 √(gH).
pub fn validate_still_tank(nx: usize, dir: &Path, bound: f64) -> Result<bool, DriverError> {
    make_dir(dir)?;
    let case = Case {
        nx,
        ..Case::default()
    };
    eprintln!(
        "validate: still tank, {nx} particles deep, t = {:.3} s, files in {}",
        case.maxtime,
        dir.display()
    );
    let particles = still_tank::initial_particles(&case)?;
    let params = still_tank::params(&case);
    let (out, report) =
        crate::set_up_and_run::<StillTank, _>(dir, "tank", particles, params, still_tank::hooks)?;
    let times = globals_file::read_table(&naming::globals(&out, 0))?
        .column("time")
        .ok_or_else(|| io_err(&naming::globals(&out, 0), "no time column"))?;
    let dx = still_tank::custom_constants::psep(nx);
    let states = (0..=report.last_output)
        .map(|k| {
            tank_state(
                &out,
                k,
                dx,
                times.get(k as usize).copied().unwrap_or(f64::NAN),
            )
        })
        .collect::<Result<Vec<_>, _>>()?;
    let settled = &states[states.len() / 4..];
    let worst_p = settled
        .iter()
        .map(|s| s.pressure_error.abs())
        .fold(0.0, f64::max);
    let worst_v = settled.iter().map(|s| s.speed).fold(0.0, f64::max);
    let last = states[states.len() - 1];
    println!(
        "still tank, {nx} particles deep, H = {DEPTH} m, t = {:.2} s = 40 √(H/g)",
        last.time
    );
    println!(
        "  lowest layer's pressure against ρg·depth: {:+.3} % at the end, worst {:.3} % after t = {:.2} s",
        100.0 * last.pressure_error,
        100.0 * worst_p,
        settled[0].time
    );
    println!(
        "  largest speed: {:.2e} √(gH) at the end, worst {:.2e} √(gH) after t = {:.2} s",
        last.speed, worst_v, settled[0].time
    );
    println!(
        "  {} steps in {:.2} s ({:.3e} particle-steps/s)",
        report.steps,
        report.step_seconds,
        report.steps as f64 * report.particles as f64 / report.step_seconds
    );
    let png = dir.join("still_tank.png");
    let rows: Vec<_> = states
        .iter()
        .map(|s| (s.time, 100.0 * s.pressure_error, 1e3 * s.speed))
        .collect();
    figures::errors_against(
        &png,
        &format!(
            "Still tank, {nx} particles deep: the lowest layer's pressure and the largest speed"
        ),
        ["t (s)", "pressure error (%), speed (1e-3 √(gH))"],
        ["p/(ρg·depth) − 1 (%)", "max |v| (1e-3 √(gH))"],
        false,
        &rows,
        None,
    )?;
    println!("  plot: {}", png.display());
    let ok = worst_p <= bound && worst_v < 1e-3;
    println!(
        "  {} (bounds: pressure {:.1} %, speed 1e-3 √(gH))",
        if ok { "PASS" } else { "FAIL" },
        100.0 * bound
    );
    Ok(ok)
}
