//! `sphdem sweep`: one measured error over a list of cases, as a table, a CSV and a PNG (the
//! figures of the coupled projects' READMEs): the single grain's terminal velocity against the
//! resolution or the fluid (its Reynolds number), the porous block's speed against its porosity.

use crate::figures;
use crate::sedimentation::{run, Model};
use sediment::custom_constants::{DEM_DENS, DEM_RADIUS, GRAVITY};
use sediment::{FluidName, Settling};
use sphdem_core::coupling::terminal::di_felice_settling_velocity;
use sphdem_core::diagnostics::straight_line;
use sphdem_mpi::driver::DriverError;
use std::path::Path;

/// One row of a sweep: the swept value, the error (%) and a second measure (%).
struct Row {
    x: f64,
    error: f64,
    other: f64,
    seconds: f64,
}

impl Row {
    /// The row of a settling grain at `x`: its terminal and largest transient error.
    fn settling(x: f64, s: &Settling) -> Self {
        Row {
            x,
            error: 100.0 * s.terminal_error,
            other: 100.0 * s.transient_error,
            seconds: s.seconds,
        }
    }
}

/// Write the rows as a CSV and draw the error (and the second measure) against x, with `line`
/// (legend, a, b) the straight line a + b x fitted to the error.
fn report(
    dir: &Path,
    name: &str,
    title: &str,
    columns: [&str; 3],
    log_x: bool,
    rows: &[Row],
    line: Option<(&str, f64, f64)>,
) -> Result<(), DriverError> {
    let csv_path = dir.join(format!("{name}.csv"));
    let err = |e: csv::Error| DriverError::Usage(format!("{}: {e}", csv_path.display()));
    let mut csv = csv::Writer::from_path(&csv_path).map_err(err)?;
    csv.write_record([columns[0], columns[1], columns[2], "seconds"])
        .map_err(err)?;
    println!(
        "   {:>12}   {:>12}   {:>12}   run (s)",
        columns[0], columns[1], columns[2]
    );
    for r in rows {
        csv.write_record([r.x, r.error, r.other, r.seconds].map(|v| format!("{v:.6e}")))
            .map_err(err)?;
        println!(
            "   {:>12.4}   {:>+11.3} %   {:>+11.3} %   {:.1}",
            r.x, r.error, r.other, r.seconds
        );
    }
    csv.flush()
        .map_err(|e| DriverError::Usage(format!("{}: {e}", csv_path.display())))?;
    let png = dir.join(format!("{name}.png"));
    figures::errors_against(
        &png,
        title,
        [columns[0], "error (%)"],
        [columns[1], columns[2]],
        log_x,
        &rows
            .iter()
            .map(|r| (r.x, r.error, r.other))
            .collect::<Vec<_>>(),
        line,
    )?;
    println!(
        "   table: {}\n   plot: {}",
        csv_path.display(),
        png.display()
    );
    Ok(())
}

/// `sweep sediment --nx …`: the grain in water (two-way Di Felice) at each resolution; the
/// terminal and the largest transient error against dx/d.
pub fn sediment_resolution(nxs: &[usize], dir: &Path) -> Result<(), DriverError> {
    crate::make_dir(dir)?;
    let mut rows = Vec::new();
    for &nx in nxs {
        let s = run(
            nx,
            FluidName::Water,
            Model::DiFelice,
            &dir.join(format!("sediment_water_nx{nx}")),
        )?;
        let dx_over_d = sediment::custom_constants::L / nx as f64 / (2.0 * DEM_RADIUS);
        rows.push(Row::settling(dx_over_d, &s));
    }
    println!("sediment, water, two-way Di Felice: error against the resolution");
    report(
        dir,
        "sweep_sediment_resolution",
        "One grain settling in water: error against resolution",
        ["dx/d", "terminal velocity", "largest transient"],
        false,
        &rows,
        None,
    )
}

/// `sweep sediment --fluids …`: the grain at NX = `nx` in each fluid; the terminal and the
/// largest transient error against the grain's Reynolds number.
pub fn sediment_fluids(fluids: &[FluidName], nx: usize, dir: &Path) -> Result<(), DriverError> {
    crate::make_dir(dir)?;
    let mut rows = Vec::new();
    for &fluid in fluids {
        let name = format!("{fluid:?}").to_lowercase();
        let s = run(
            nx,
            fluid,
            Model::DiFelice,
            &dir.join(format!("sediment_{name}_nx{nx}")),
        )?;
        let f = fluid.fluid();
        let d = 2.0 * DEM_RADIUS;
        let v = di_felice_settling_velocity(&f, d, DEM_DENS, GRAVITY.length(), 1.0);
        rows.push(Row::settling(f.density * v * d / f.viscosity, &s));
    }
    println!("sediment, NX = {nx}, two-way Di Felice: error against the Reynolds number");
    report(
        dir,
        "sweep_sediment_fluids",
        &format!("One grain settling, NX = {nx}: error against Re_p"),
        ["Re_p", "terminal velocity", "largest transient"],
        true,
        &rows,
        None,
    )
}

/// The block of `porosity` (the column, or `periodic`) at NX = `nx`, run in `dir`: its speed
/// against the table at the lattice's ε (`error`), and against the reference at the ε the fluid
/// sees inside it (`other`), with `x` the lattice's ε.
fn block_row(porosity: f64, periodic: bool, nx: usize, dir: &Path) -> Result<Row, DriverError> {
    let case = porous_block::Case {
        porosity,
        periodic,
        nx,
        ..Default::default()
    };
    let eps = case.lattice().2;
    let s = porous_block::sink(
        &case,
        &dir.join(format!("{}_e{porosity}_nx{nx}", block_names(periodic).1)),
    )?;
    let nominal = porous_block::reference_velocity(&case, eps);
    let seen = porous_block::reference_velocity(&case, s.seen);
    Ok(Row {
        x: eps,
        error: 100.0 * (s.terminal / nominal - 1.0),
        other: 100.0 * (s.terminal / seen - 1.0),
        seconds: s.report.step_seconds,
    })
}

/// The block's name in the sweep's files and titles (`periodic`: the homogeneous block).
fn block_names(periodic: bool) -> (&'static str, &'static str) {
    if periodic {
        ("the homogeneous block's slip", "porous_block_periodic")
    } else {
        ("the block's speed in the column", "porous_block_column")
    }
}

/// `sweep porous_block --porosities …`: the block (the column, or `periodic`) at each porosity
/// at NX = `nx`; its speed against the table at the lattice's ε, and against the reference at
/// the ε the fluid sees inside it.
pub fn porous_block(
    porosities: &[f64],
    periodic: bool,
    nx: usize,
    dir: &Path,
) -> Result<(), DriverError> {
    crate::make_dir(dir)?;
    let rows = porosities
        .iter()
        .map(|&porosity| block_row(porosity, periodic, nx, dir))
        .collect::<Result<Vec<_>, _>>()?;
    let (what, name) = block_names(periodic);
    println!("porous block, water, NX = {nx}: {what} against the table");
    report(
        dir,
        &format!("sweep_{name}"),
        &format!("Porous block, NX = {nx}: {what} against Di Felice, ε^(1+χ)"),
        ["porosity", "against the table", "at the ε seen"],
        false,
        &rows,
        None,
    )
}

/// `sweep porous_block --porosities … --nx N1,N2,…` (two or more): at each porosity the block at
/// each resolution, against 1/NX (h ∝ 1/NX), and the error extrapolated to h → 0 by the
/// least-squares line e = e₀ + c/NX through them (first order: the faces' error, the grains
/// within a coupling radius of a face, is proportional to h over the block's thickness).
pub fn porous_block_resolution(
    porosities: &[f64],
    periodic: bool,
    nxs: &[usize],
    dir: &Path,
) -> Result<(), DriverError> {
    crate::make_dir(dir)?;
    let (what, name) = block_names(periodic);
    for &porosity in porosities {
        let mut rows = Vec::new();
        for &nx in nxs {
            let row = block_row(porosity, periodic, nx, dir)?;
            rows.push(Row {
                x: 1.0 / nx as f64,
                ..row
            });
        }
        let eps = porous_block::Case {
            porosity,
            periodic,
            ..Default::default()
        }
        .lattice()
        .2;
        let (e0, c) = straight_line(rows.iter().map(|r| (r.x, r.error)));
        let worst = rows
            .iter()
            .map(|r| (r.error - (e0 + c * r.x)).abs())
            .fold(0.0, f64::max);
        println!("porous block, water, ε = {eps:.4}: {what} against the table, over 1/NX");
        let fit = format!("e0 + c/NX: e0 = {e0:+.2} %");
        report(
            dir,
            &format!("sweep_{name}_e{porosity}_resolution"),
            &format!("Porous block, ε = {eps:.4}: {what} against Di Felice, ε^(1+χ), over 1/NX"),
            ["1/NX", "against the table", "at the ε seen"],
            false,
            &rows,
            Some((&fit, e0, c)),
        )?;
        println!(
            "   extrapolated to h -> 0: {e0:+.2} % against the table (line e0 + c/NX, c = {c:.1} %; largest residual {worst:.2} %)"
        );
    }
    Ok(())
}
