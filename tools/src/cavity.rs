//! `sphdem validate lid_driven_cavity`: the lid-driven cavity (projects/lid_driven_cavity) run
//! to its end time; u on the vertical and v on the horizontal centre line, interpolated from
//! the fluid particles, against the tables of Ghia, Ghia & Shin (1982), with a plot. PASS when
//! the largest deviation over both tables is within the bound (of the lid speed).

use crate::tank::point_arrays;
use crate::{figures, make_dir};
use lid_driven_cavity::custom_constants::{psep, HFAC, L};
use lid_driven_cavity::{centre_line_errors, ghia, Case, Cavity, Flow, Hooks, GHIA_U, GHIA_V};
use sphdem_mpi::driver::DriverError;
use std::path::Path;

/// The particles of output `k` of run `out`: positions and velocities (the fluid's own; the
/// walls' v̂, the wall's velocity), as the cavity's [`Flow`] at smoothing length `h`.
fn read_flow(out: &str, k: u64, h: f64) -> Result<Flow, DriverError> {
    let (r, v) = crate::positions_and_velocities(out, k)?;
    let [iam, vhat] =
        <[Vec<f64>; 2]>::try_from(point_arrays(out, k, &["iam", "vhat"])?).expect("two arrays");
    let points = (0..iam.len())
        .map(|i| {
            let vel = if iam[i] == 0.0 { &v } else { &vhat };
            ([r[3 * i], r[3 * i + 1]], [vel[3 * i], vel[3 * i + 1]])
        })
        .collect();
    Ok(Flow::new(points, h))
}

/// Run the cavity at `nx` particles across and Reynolds number `re` to time `maxtime` into
/// `dir`; true when the largest deviation from Ghia's tables is within `bound` of the lid speed.
pub fn validate_cavity(
    nx: usize,
    re: f64,
    maxtime: f64,
    dir: &Path,
    bound: f64,
) -> Result<bool, DriverError> {
    make_dir(dir)?;
    let case = Case {
        nx,
        re,
        maxtime,
        ..Case::default()
    };
    eprintln!(
        "validate: lid-driven cavity, Re = {re}, {nx} particles across, t = {}, files in {}",
        case.maxtime,
        dir.display()
    );
    let particles = lid_driven_cavity::initial_particles(&case)?;
    let params = lid_driven_cavity::params(&case);
    let (out, report) =
        crate::set_up_and_run::<Cavity, _>(dir, "cavity", particles, params, Hooks::new)?;
    let flow = read_flow(&out, report.last_output, HFAC * psep(nx))?;
    let (u_err, v_err) = centre_line_errors(&flow, re).map_err(DriverError::Usage)?;
    // the state a quarter of the run earlier: how steady the end is
    let before = read_flow(&out, report.last_output * 3 / 4, HFAC * psep(nx))?;
    let (u_before, v_before) = centre_line_errors(&before, re).map_err(DriverError::Usage)?;
    println!(
        "lid-driven cavity, Re = {re}, {nx} particles across, t = {:.1}",
        report.time
    );
    println!(
        "  largest deviation from Ghia et al.: u on x = 0.5 {:.2} %, v on y = 0.5 {:.2} % of U \
         (at 3/4 of the run: {:.2} %, {:.2} %)",
        100.0 * u_err,
        100.0 * v_err,
        100.0 * u_before,
        100.0 * v_before
    );
    println!(
        "  {} steps of {} particles in {:.2} s ({:.3e} particle-steps/s)",
        report.steps,
        report.particles,
        report.step_seconds,
        report.steps as f64 * report.particles as f64 / report.step_seconds
    );
    let line = |f: &dyn Fn(f64) -> f64| -> Vec<(f64, f64)> {
        (0..=100)
            .map(|i| (i as f64 / 100.0 * L, f(i as f64 / 100.0 * L)))
            .collect()
    };
    let u_line = line(&|y| flow.velocity([0.5 * L, y])[0]);
    let v_line = line(&|x| flow.velocity([x, 0.5 * L])[1]);
    let png = dir.join("cavity_centre_lines.png");
    figures::simulated_against_data(
        &png,
        &format!("Lid-driven cavity, Re = {re}, {nx} particles across: centre-line velocities"),
        ["y (for u), x (for v)", "velocity / U"],
        &[
            ("sphdem u(0.5, y)".to_string(), u_line),
            ("sphdem v(x, 0.5)".to_string(), v_line),
        ],
        &[
            (
                "Ghia et al. u".to_string(),
                ghia(GHIA_U, re).map_err(DriverError::Usage)?,
            ),
            (
                "Ghia et al. v".to_string(),
                ghia(GHIA_V, re).map_err(DriverError::Usage)?,
            ),
        ],
    )?;
    println!("  plot: {}", png.display());
    let ok = u_err.max(v_err) <= bound;
    println!(
        "  {} (bound {:.1} % of the lid speed)",
        if ok { "PASS" } else { "FAIL" },
        100.0 * bound
    );
    Ok(ok)
}
