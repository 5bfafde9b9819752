//! # sphdem: the project's command-line tools
//!
//! - `sphdem validate taylor_green`: run the case end to end (setup, run, files), compare with the
//!   analytic solution, print the error and write a PNG of the decay against the exact one;
//! - `sphdem bench taylor_green --nx 25,50,100,200`: run time against error, as a table, a CSV and
//!   a PNG; with `--options` (taylor_green, lid_driven_cavity) over the combinations of kernel,
//!   viscosity, δ-SPH and corrected gradient instead;
//! - `sphdem stress taylor_green`: sweep the CFL factor and the initial-position noise and report
//!   where runs stay stable and bounded;
//! - `sphdem scale taylor_green --nx 400 --ranks 1,2,4`: strong scaling under MPI;
//! - `sphdem inspect NAME STEP`: what a restart file holds;
//! - `sphdem compare pysph taylor_green --nx 50` (or `dam_break --nx 40`): PySPH against sphdem
//!   on one core;
//! - `sphdem new-project NAME`: copy a project under a new name.
//!
//! Every command that measures writes a PNG picture of what it measured (see `figures`).

mod bed;
mod block;
mod cavity;
mod compare;
mod dam;
mod dem;
mod figures;
mod inspect;
mod layer;
mod options;
mod plot;
mod poiseuille;
mod scale;
mod sedimentation;
mod sweep;
mod tank;

use clap::{Parser, Subcommand, ValueEnum};
use sphdem_io::{globals_file, naming};
use sphdem_mpi::driver::{
    exit_on_error, join_thread_pool, run, write_initial, DriverError, RunArgs, SetupArgs,
};
use std::path::{Path, PathBuf};
use taylor_green::{decay, decay_3d, exact_decay, Case, Hooks, TaylorGreen};

#[derive(Parser)]
#[command(
    name = "sphdem",
    version,
    about = "Validation, benchmarks and stress tests of sphdem"
)]
struct Cli {
    /// Worker threads (default: all cores; 1 measures one core)
    #[arg(long, global = true)]
    threads: Option<usize>,
    #[command(subcommand)]
    command: Command,
}

/// The validation cases.
#[derive(Copy, Clone, Debug, ValueEnum)]
enum CaseName {
    /// The Taylor–Green vortex (projects/taylor_green)
    #[value(name = "taylor_green")]
    TaylorGreen,
    /// Start-up of plane Poiseuille flow (projects/poiseuille; validate)
    #[value(name = "poiseuille")]
    Poiseuille,
    /// A DEM sphere bouncing on a floor (projects/dem_bounce; validate)
    #[value(name = "dem_bounce")]
    DemBounce,
    /// Head-on and oblique DEM impacts with friction (projects/dem_impacts; validate)
    #[value(name = "dem_impacts")]
    DemImpacts,
    /// 28 224 frictional grains settling onto a floor (projects/dem_settling; bench)
    #[value(name = "dem_settling")]
    DemSettling,
    /// One grain settling in a column of fluid, coupled (projects/sediment; validate)
    #[value(name = "sediment")]
    Sediment,
    /// A rigid porous block settling through a closed column (projects/porous_block; validate)
    #[value(name = "porous_block")]
    PorousBlock,
    /// Water driven through a fixed periodic bed: Ergun and Darcy (projects/ergun; validate)
    #[value(name = "ergun")]
    Ergun,
    /// A grain layer above clear fluid: its growth rate (projects/rayleigh_taylor; validate)
    #[value(name = "rayleigh_taylor")]
    RayleighTaylor,
    /// Water at rest in a tank of wall particles (projects/still_tank; validate)
    #[value(name = "still_tank")]
    StillTank,
    /// The collapse of a water column: its surge front (projects/dam_break; validate)
    #[value(name = "dam_break")]
    DamBreak,
    /// The lid-driven cavity: centre-line velocities (projects/lid_driven_cavity; validate)
    #[value(name = "lid_driven_cavity")]
    LidDrivenCavity,
}

/// Codes `compare` can run.
#[derive(Copy, Clone, Debug, ValueEnum)]
enum OtherCode {
    /// PySPH 1.0b2 (EDAC scheme), installed with pip into a venv under target/
    #[value(name = "pysph")]
    Pysph,
}

#[derive(Subcommand)]
enum Command {
    /// Run a case end to end and compare it with its analytic solution
    Validate {
        /// The case
        case: CaseName,
        /// Particles per side (taylor_green: default 50; sediment: fluid particles across the
        /// column, default 10; porous_block: 20; ergun: across the box, 10)
        #[arg(long)]
        nx: Option<usize>,
        /// Directory for the run's files and the plot
        #[arg(long, default_value = "validation")]
        dir: PathBuf,
        /// Largest acceptable relative error of max|v| at the end (Taylor–Green, default 0.02);
        /// of u, relative to u_max, at the end (Poiseuille, 0.02); of the terminal velocity
        /// (sediment, 0.01); of the block's speed (porous_block, 0.02); of the bed's velocity and
        /// pressure gradient (ergun, 0.05: Ergun's equation is a fit to within that); of the growth
        /// rate below the viscous or above the inviscid estimate (rayleigh_taylor, 0.1)
        #[arg(long)]
        bound: Option<f64>,
        /// The fluid (sediment; default water)
        #[arg(long, value_enum)]
        fluid: Option<::sediment::FluidName>,
        /// Drag law and coupling (sediment)
        #[arg(long, value_enum, default_value = "di-felice")]
        model: sedimentation::Model,
        /// The block's, the bed's or the layer's porosity (porous_block, ergun, rayleigh_taylor)
        #[arg(long, default_value_t = porous_block::custom_constants::POROSITY)]
        porosity: f64,
        /// The homogeneous block in a periodic cube, measured by its superficial slip
        /// (porous_block)
        #[arg(long)]
        periodic: bool,
        /// Target Reynolds number of the superficial velocity (ergun, default 0.1); of the lid
        /// (lid_driven_cavity: 100 or 1000, default 100)
        #[arg(long)]
        re: Option<f64>,
        /// Lowest and highest lattice planes of the block (porous_block; m)
        #[arg(long, value_delimiter = ',', value_name = "BOTTOM,TOP")]
        block: Option<Vec<f64>>,
        /// Coefficient of restitution (dem_bounce; default 0.5; dem_impacts: of the wall impacts,
        /// default 1)
        #[arg(long)]
        restitution: Option<f64>,
        /// Coulomb friction coefficient (dem_impacts)
        #[arg(long, default_value_t = 0.3)]
        friction: f64,
        /// End time (lid_driven_cavity, default 20: steady at Re = 100; Re = 1000 takes longer)
        #[arg(long)]
        maxtime: Option<f64>,
    },
    /// One error over a list of cases: table, CSV and PNG (sediment: --nx or --fluids;
    /// porous_block: --porosities, --periodic, and with two or more --nx the error over 1/NX and
    /// extrapolated to h → 0)
    Sweep {
        /// The case
        case: CaseName,
        /// Resolutions (sediment: fluid particles across the column; porous_block: one, or two
        /// or more for the extrapolation to h → 0)
        #[arg(long, value_delimiter = ',')]
        nx: Vec<usize>,
        /// Fluids (sediment, at NX = 10)
        #[arg(long, value_enum, value_delimiter = ',')]
        fluids: Vec<::sediment::FluidName>,
        /// Porosities (porous_block)
        #[arg(long, value_delimiter = ',')]
        porosities: Vec<f64>,
        /// The homogeneous block in a periodic cube (porous_block)
        #[arg(long)]
        periodic: bool,
        /// Directory for the runs, the table and the plot
        #[arg(long, default_value = "sweeps")]
        dir: PathBuf,
    },
    /// Run time against error over a list of resolutions, or over the scheme's options
    Bench {
        /// The case
        case: CaseName,
        /// Resolutions (particles per side; default 25,50,100,200); with --options one, default
        /// 50 (taylor_green) or 30 (lid_driven_cavity)
        #[arg(long, value_delimiter = ',')]
        nx: Vec<usize>,
        /// Over the combinations of kernel, viscosity, δ-SPH and corrected gradient at one
        /// resolution instead (taylor_green: 36 of them; lid_driven_cavity: 4)
        #[arg(long)]
        options: bool,
        /// Smoothing length over particle spacing of the taylor_green runs (default: the
        /// project's HFAC; with --options, that of the kernels of support 2h)
        #[arg(long, default_value_t = taylor_green::custom_constants::HFAC)]
        hfac: f64,
        /// Directory for the CSV and the plot
        #[arg(long, default_value = "bench")]
        dir: PathBuf,
        /// End time of the runs (dem_settling: default 0.02 s, 4 000 steps; taylor_green: 2;
        /// with --options, lid_driven_cavity: 20)
        #[arg(long)]
        maxtime: Option<f64>,
        /// Lattice layers (dem_settling: 36 gives 28 224 grains)
        #[arg(long, default_value_t = 36)]
        layers: usize,
        /// Dimensions of the taylor_green runs: 2, or 3 for the vortex extruded along z in the
        /// unit cube (nx³ particles; default nx 12,16,24)
        #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u8).range(2..=3))]
        dim: u8,
    },
    /// Strong scaling under MPI: the same run on each number of ranks (builds the case with
    /// `--features mpi`; needs libopenmpi-dev libclang-dev and mpirun)
    Scale {
        /// The case
        case: CaseName,
        /// Particles per side
        #[arg(long, default_value_t = 400)]
        nx: usize,
        /// Numbers of ranks to run on (one thread each); efficiency is relative to the first
        #[arg(long, value_delimiter = ',', default_value = "1,2,4")]
        ranks: Vec<usize>,
        /// Steps per run (about)
        #[arg(long, default_value_t = 50)]
        steps: usize,
        /// Runs of each rank count (interleaved; the fastest counts)
        #[arg(long, default_value_t = 3)]
        repeat: usize,
        /// Directory for the runs and the CSV
        #[arg(long, default_value = "scale")]
        dir: PathBuf,
    },
    /// Start a new project by copying one: projects/FROM becomes projects/NAME, with the package,
    /// library and binaries renamed (seed section 2, "cp taylorGreen/* testProject/")
    NewProject {
        /// Name of the new project (a crate name: lower case, digits, underscores)
        name: String,
        /// The project to copy
        #[arg(long, default_value = "taylor_green")]
        from: String,
        /// The projects folder
        #[arg(long, default_value = "projects")]
        projects: PathBuf,
    },
    /// What a restart file holds: time, step, dt, particles by kind, pieces, parameters
    Inspect {
        /// The run's base name (as given to setup or run, with its directory)
        name: String,
        /// The output number of the restart
        step: u64,
    },
    /// Run another code's version of a case and sphdem's, one after the other on one core, and
    /// print both speeds, both errors and the ratio (installs the other code under target/)
    Compare {
        /// The other code
        code: OtherCode,
        /// The case
        case: CaseName,
        /// Particles per side
        #[arg(long, default_value_t = 50)]
        nx: usize,
        /// Directory for both runs' files
        #[arg(long, default_value = "compare")]
        dir: PathBuf,
    },
    /// Sweep the CFL factor and the initial noise; report the stable region
    Stress {
        /// The case
        case: CaseName,
        /// Particles per side
        #[arg(long, default_value_t = 30)]
        nx: usize,
        /// End time of each run
        #[arg(long, default_value_t = 1.0)]
        maxtime: f64,
        /// CFL factors to try
        #[arg(
            long,
            value_delimiter = ',',
            default_value = "0.3,0.6,0.9,1.2,1.5,2,3,4"
        )]
        cfl: Vec<f64>,
        /// Initial position noise, as fractions of PSEP
        #[arg(long, value_delimiter = ',', default_value = "0,0.05,0.1,0.2,0.3")]
        noise: Vec<f64>,
        /// Directory for the CSV
        #[arg(long, default_value = "stress")]
        dir: PathBuf,
    },
}

impl CaseName {
    /// The name on the command line.
    fn name(self) -> String {
        self.to_possible_value()
            .map_or_else(String::new, |v| v.get_name().to_string())
    }
}

fn io_err(path: &Path, e: impl std::fmt::Display) -> DriverError {
    DriverError::Usage(format!("{}: {e}", path.display()))
}

/// The speed line of a coupled run: steps, time, time per step, particle-steps/s, particles.
fn coupled_speed(r: &sphdem_mpi::driver::RunReport, grains: usize) -> String {
    format!(
        "   {} steps in {:.2} s: {:.3} ms per step, {:.3e} particle-steps/s ({} fluid + {grains} grains)",
        r.steps,
        r.step_seconds,
        1e3 * r.step_seconds / r.steps as f64,
        (r.particles + grains) as f64 * r.steps as f64 / r.step_seconds,
        r.particles,
    )
}

fn make_dir(dir: &Path) -> Result<(), DriverError> {
    std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))
}

/// The arguments of `run INIT 0 OUT` for a case the tools set up themselves.
fn run_from_start(init: &str, out: &str, quiet: bool) -> RunArgs {
    RunArgs::from_start(init, out, quiet)
}

/// Write `particles` and `params` as the initial files `dir/init` (over earlier ones), as
/// `setup` would, and run scheme `S` with the hooks `make_hooks` makes from them to MAXTIME into
/// `dir/out`, as `run init 0 out` would; returns the outputs' base name and the run's report.
fn set_up_and_run<S, H>(
    dir: &Path,
    init: &str,
    particles: Vec<sphdem_core::particle::Particle<S::V>>,
    params: sphdem_core::params::Params,
    make_hooks: impl FnOnce(&sphdem_core::params::Params) -> H,
) -> Result<(String, sphdem_mpi::driver::RunReport), DriverError>
where
    S: sphdem_core::scheme::Scheme,
    H: sphdem_core::hooks::CustomSim<S::V> + sphdem_core::hooks::CustomOutput<S::V>,
{
    let init = dir.join(init).to_string_lossy().into_owned();
    let out = dir.join("out").to_string_lossy().into_owned();
    let setup = SetupArgs {
        name: init.clone(),
        force: true,
    };
    write_initial(&setup, particles, params)?;
    let report = run::<S, _>(&run_from_start(&init, &out, false), make_hooks)?;
    Ok((out, report))
}

fn validate(nx: usize, dir: &Path, bound: f64) -> Result<bool, DriverError> {
    let dir = dir.join(format!("taylor_green_nx{nx}"));
    make_dir(&dir)?;
    let case = Case {
        nx,
        ..Default::default()
    };
    let params = taylor_green::params(&case);
    let nu = params.viscosity;
    eprintln!(
        "validate: Taylor–Green, nx = {nx}, Re = {}, t = {}, files in {}",
        case.re,
        case.maxtime,
        dir.display()
    );
    let particles = taylor_green::initial_particles(&case);
    let (out, report) =
        set_up_and_run::<TaylorGreen, _>(&dir, "tg", particles, params, Hooks::new)?;
    let table = globals_file::read_table(&naming::globals(&out, 0))?;
    let col = |name: &str| {
        table
            .column(name)
            .ok_or_else(|| DriverError::Usage(format!("Globals file lacks column {name}")))
    };
    let (t, v, ke) = (col("time")?, col("max_v")?, col("kinetic_energy")?);
    let v0 = v[0];
    let err: Vec<f64> = t
        .iter()
        .zip(&v)
        .map(|(t, v)| v / (v0 * exact_decay(*t, nu)) - 1.0)
        .collect();
    let last = err.len() - 1;
    let worst = err.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    let ke_err = ke[last] / (ke[0] * exact_decay(t[last], nu).powi(2)) - 1.0;
    println!(
        "Taylor–Green vortex, Re = {}, nx = {nx} ({} particles), t = {:.4}",
        case.re, report.particles, t[last]
    );
    println!(
        "  max|v| relative error at t = {:.2}: {:+.3} %",
        t[last],
        100.0 * err[last]
    );
    println!(
        "  largest |error| over the run:      {:.3} %",
        100.0 * worst
    );
    println!(
        "  kinetic energy error at the end:   {:+.3} %",
        100.0 * ke_err
    );
    println!(
        "  {} steps in {:.2} s ({:.3e} particle-steps/s)",
        report.steps,
        report.step_seconds,
        report.steps as f64 * report.particles as f64 / report.step_seconds
    );
    let png = dir.join("taylor_green_decay.png");
    let exact: Vec<f64> = t.iter().map(|t| exact_decay(*t, nu)).collect();
    figures::taylor_green_decay(
        &png,
        &format!("Taylor–Green vortex, Re = {}, nx = {nx}: decay", case.re),
        &t,
        &v,
        &ke,
        &exact,
        bound,
    )?;
    println!("  plot: {}", png.display());
    let snapshot = particle_snapshot(&out, report.last_output, &dir, &case)?;
    println!("  particles at the end: {}", snapshot.display());
    let ok = err[last].abs() <= bound;
    println!(
        "  {} (bound {:.1} %)",
        if ok { "PASS" } else { "FAIL" },
        100.0 * bound
    );
    Ok(ok)
}

/// The positions and velocities (three components each, flat) of the particles of rank 0's
/// piece of output `k` of run `out`.
fn positions_and_velocities(out: &str, k: u64) -> Result<(Vec<f64>, Vec<f64>), DriverError> {
    let path = naming::output_vtu(out, k, 0);
    let vtu = sphdem_io::vtk::Vtu::read(&path)?;
    let missing = |what: &str| io_err(&path, format!("no {what} array; was it written by sphdem?"));
    let r = vtu
        .points
        .as_ref()
        .ok_or_else(|| missing("Points"))?
        .values
        .to_f64();
    let v = vtu
        .point_array("v")
        .ok_or_else(|| missing("v"))?
        .values
        .to_f64();
    Ok((r, v))
}

/// A picture of the particles of output `k` of run `out` of a case at `nx`, coloured by |v|.
fn particle_snapshot(out: &str, k: u64, dir: &Path, case: &Case) -> Result<PathBuf, DriverError> {
    let (r, v) = positions_and_velocities(out, k)?;
    let time = globals_file::read_table(&naming::globals(out, 0))?
        .column("time")
        .and_then(|t| t.get(k as usize).copied())
        .unwrap_or(f64::NAN);
    let (lo, hi) = (
        taylor_green::custom_constants::RMIN,
        taylor_green::custom_constants::RMAX,
    );
    let field = plot::Field {
        points: r.chunks(3).map(|c| (c[0], c[1])).collect(),
        values: v.chunks(3).map(|c| c[0].hypot(c[1])).collect(),
        quantity: "speed |v|".into(),
        spacing: taylor_green::custom_constants::psep(case.nx),
        bounds: ((lo[0], lo[1]), (hi[0], hi[1])),
        x_label: "x".into(),
        y_label: "y".into(),
    };
    let png = dir.join("taylor_green_particles.png");
    let title = format!(
        "Taylor–Green vortex, Re = {}, nx = {}: particles at t = {time:.2}",
        case.re, case.nx
    );
    figures::particles(&png, &title, &field)?;
    Ok(png)
}

/// Least-squares slope of log|e| against log nx: the observed order of convergence.
fn order(nx: &[usize], err: &[f64]) -> f64 {
    let xs: Vec<f64> = nx.iter().map(|&n| (n as f64).ln()).collect();
    let ys: Vec<f64> = err.iter().map(|e| e.abs().max(1e-12).ln()).collect();
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    -sxy / sxx
}

/// `sphdem bench taylor_green`: error, speed and memory per particle over the resolutions `nx`
/// in `dim` dimensions (3: the vortex extruded along z, [`decay_3d`]), each run to `maxtime`.
fn bench(nx: &[usize], hfac: f64, dim: u8, maxtime: f64, dir: &Path) -> Result<(), DriverError> {
    make_dir(dir)?;
    let stem = if dim == 3 {
        "bench_taylor_green_3d"
    } else {
        "bench_taylor_green"
    };
    let csv_path = dir.join(format!("{stem}.csv"));
    let mut csv = csv::Writer::from_path(&csv_path).map_err(|e| io_err(&csv_path, e))?;
    let header = [
        "nx",
        "particles",
        "steps",
        "seconds",
        "particle_steps_per_s",
        "error_final",
        "error_max",
        "ke_error",
        "bytes_per_particle",
    ];
    csv.write_record(header).map_err(|e| io_err(&csv_path, e))?;
    println!(
        "{:>5} {:>9} {:>7} {:>9} {:>14} {:>11} {:>11} {:>10} {:>11}",
        "nx",
        "particles",
        "steps",
        "time [s]",
        "part-steps/s",
        format!("err(t={maxtime})"),
        "max|err|",
        "KE err",
        "B/particle"
    );
    let (mut errs, mut points) = (Vec::new(), Vec::new());
    // the peak resident memory after the previous run, and its particles
    let mut before: Option<(u64, usize)> = None;
    let mut per_particle = None;
    for &n in nx {
        let case = Case {
            nx: n,
            hfac,
            maxtime,
            ..Default::default()
        };
        // at every output time, so the worst error is the one `validate` reads from the outputs
        let d = if dim == 3 {
            decay_3d(&case, case.outstep as usize)?
        } else {
            decay(&case, case.outstep as usize)?
        };
        let last = d.time.len() - 1;
        let worst = (1..d.time.len())
            .map(|i| d.max_v_error(i).abs())
            .fold(0.0, f64::max);
        // memory: the growth of the peak resident memory over the growth in particles
        let peak = peak_resident_bytes();
        let bytes = match (peak, before) {
            (Some(now), Some((then, m))) if d.particles > m && now > then => {
                Some((now - then) as f64 / (d.particles - m) as f64)
            }
            _ => None,
        };
        before = peak.map(|p| (p, d.particles));
        per_particle = bytes.or(per_particle);
        let row = [
            n as f64,
            d.particles as f64,
            d.steps as f64,
            d.step_seconds,
            d.throughput(),
            d.final_error(),
            worst,
            d.energy_error(last),
            bytes.unwrap_or(f64::NAN),
        ];
        println!(
            "{:>5} {:>9} {:>7} {:>9.2} {:>14.3e} {:>+10.3}% {:>10.3}% {:>+9.3}% {:>11}",
            n,
            d.particles,
            d.steps,
            d.step_seconds,
            row[4],
            100.0 * row[5],
            100.0 * row[6],
            100.0 * row[7],
            bytes.map_or("-".into(), |b| format!("{b:.0}"))
        );
        // a run with nothing to compare its memory with leaves that cell empty
        let cell = |x: &f64| {
            if x.is_nan() {
                String::new()
            } else {
                format!("{x:.6e}")
            }
        };
        csv.write_record(row.iter().map(cell))
            .map_err(|e| io_err(&csv_path, e))?;
        errs.push(worst);
        points.push(figures::BenchPoint {
            nx: n,
            seconds: d.step_seconds,
            error: worst,
        });
    }
    csv.flush().map_err(|e| io_err(&csv_path, e))?;
    if nx.len() > 1 {
        println!("observed order of max|err| in nx: {:.2}", order(nx, &errs));
    }
    if let Some(b) = per_particle {
        println!(
            "memory: {b:.0} bytes per particle ({dim}D; the peak resident memory's growth between \
             the two largest runs, outputs included; a Particle is {} bytes): 24 GB hold about \
             {:.1e} particles",
            if dim == 3 {
                std::mem::size_of::<sphdem_core::particle::Particle<glam::DVec3>>()
            } else {
                std::mem::size_of::<sphdem_core::particle::Particle<glam::DVec2>>()
            },
            24e9 / b
        );
    }
    let png = dir.join(format!("{stem}.png"));
    let shape = if dim == 3 { ", 3D (extruded)" } else { "" };
    let title =
        format!(
        "Taylor–Green vortex{shape}, Re = 100, t = {maxtime}, h = {hfac} Δx: error against run time ({} thread{})",
        rayon::current_num_threads(),
        if rayon::current_num_threads() == 1 { "" } else { "s" }
    );
    figures::bench(&png, &title, &points)?;
    println!("csv: {}\nplot: {}", csv_path.display(), png.display());
    Ok(())
}

/// The process's peak resident memory (VmHWM in /proc/self/status, Linux), in bytes; `None`
/// where the file is not there.
fn peak_resident_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

fn stress(
    nx: usize,
    maxtime: f64,
    cfls: &[f64],
    noises: &[f64],
    dir: &Path,
) -> Result<(), DriverError> {
    make_dir(dir)?;
    let csv_path = dir.join("stress_taylor_green.csv");
    let mut csv = csv::Writer::from_path(&csv_path).map_err(|e| io_err(&csv_path, e))?;
    csv.write_record(["cfl", "noise", "outcome", "ke_growth", "error_final"])
        .map_err(|e| io_err(&csv_path, e))?;
    println!(
        "stable: bounded and |error of max|v|| < 10 %; inaccurate: bounded, error above 10 %;\n\
         unbounded: kinetic energy rose above its start; blow-up: NaN or a particle left the box"
    );
    print!("{:>8}", "noise\\cfl");
    for c in cfls {
        print!("{c:>11}");
    }
    println!();
    let mut cells = Vec::new();
    for (j, &noise) in noises.iter().enumerate() {
        print!("{noise:>9}");
        let mut first_unstable = None;
        for (i, &cfl) in cfls.iter().enumerate() {
            // one output: dt ≤ MAXTIME/OUTSTEP never binds, so the CFL factor sets the timestep
            let case = Case {
                nx,
                cfl,
                noise,
                maxtime,
                outstep: 1,
                ..Default::default()
            };
            let (outcome, growth, err) = match decay(&case, 20) {
                Err(_) => ("blow-up", f64::NAN, f64::NAN),
                Ok(d) => {
                    let growth = d
                        .kinetic_energy
                        .iter()
                        .fold(0.0f64, |m, k| m.max(k / d.kinetic_energy[0]))
                        - 1.0;
                    let err = d.final_error();
                    let outcome = if growth > 1e-9 || !err.is_finite() {
                        "unbounded"
                    } else if err.abs() > 0.1 {
                        "inaccurate"
                    } else {
                        "stable"
                    };
                    (outcome, growth, err)
                }
            };
            if matches!(outcome, "unbounded" | "blow-up") && first_unstable.is_none() {
                first_unstable = Some(cfl);
            }
            print!("{outcome:>11}");
            let kind = ["stable", "inaccurate", "unbounded", "blow-up"]
                .iter()
                .position(|o| *o == outcome)
                .unwrap_or(3);
            let note = if err.is_finite() {
                format!("{:+.1} %", 100.0 * err)
            } else {
                "—".into()
            };
            cells.push((i, j, kind, note));
            csv.write_record([
                cfl.to_string(),
                noise.to_string(),
                outcome.to_string(),
                format!("{growth:.3e}"),
                format!("{err:.3e}"),
            ])
            .map_err(|e| io_err(&csv_path, e))?;
        }
        match first_unstable {
            Some(c) => println!("   first unstable CFL: {c}"),
            None => println!("   stable over the sweep"),
        }
    }
    csv.flush().map_err(|e| io_err(&csv_path, e))?;
    let png = dir.join("stress_taylor_green.png");
    let title = format!(
        "Taylor–Green vortex, nx = {nx}, t = {maxtime}: stability map (in each cell the error of max|v|)"
    );
    figures::stress(&png, &title, cfls, noises, cells)?;
    println!("csv: {}\nplot: {}", csv_path.display(), png.display());
    Ok(())
}

/// Copy `projects/from` to `projects/name`, renaming the crate, skipping run outputs.
fn new_project(name: &str, from: &str, projects: &Path) -> Result<(), DriverError> {
    let valid = name.chars().next().is_some_and(|c| c.is_ascii_lowercase())
        && name
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
    if !valid {
        return Err(DriverError::Usage(format!(
            "{name:?} is not a valid project name: use lower case letters, digits and underscores, starting with a letter"
        )));
    }
    let (src, dst) = (projects.join(from), projects.join(name));
    if !src.join("Cargo.toml").is_file() {
        return Err(DriverError::Usage(format!(
            "{} is not a project (no Cargo.toml); pass --from with one of the folders in {}",
            src.display(),
            projects.display()
        )));
    }
    if dst.exists() {
        return Err(DriverError::Usage(format!(
            "{} exists; choose another name",
            dst.display()
        )));
    }
    let output = |p: &Path| {
        let ext = p.extension().and_then(|e| e.to_str()).unwrap_or("");
        matches!(ext, "vtu" | "pvtu" | "pvd" | "dat" | "tmp")
    };
    let copy = |rel: &Path| -> Result<(), DriverError> {
        let (from_path, to_path) = (src.join(rel), dst.join(rel));
        let text = std::fs::read(&from_path).map_err(|e| io_err(&from_path, e))?;
        let text = match String::from_utf8(text) {
            Ok(s) => s.replace(from, name).into_bytes(),
            Err(e) => e.into_bytes(),
        };
        std::fs::write(&to_path, text).map_err(|e| io_err(&to_path, e))?;
        let perms = std::fs::metadata(&from_path)
            .map_err(|e| io_err(&from_path, e))?
            .permissions();
        std::fs::set_permissions(&to_path, perms).map_err(|e| io_err(&to_path, e))
    };
    let mut stack = vec![PathBuf::new()];
    while let Some(rel) = stack.pop() {
        make_dir(&dst.join(&rel))?;
        let dir = src.join(&rel);
        for entry in std::fs::read_dir(&dir).map_err(|e| io_err(&dir, e))? {
            let entry = entry.map_err(|e| io_err(&dir, e))?;
            let rel = rel.join(entry.file_name());
            if entry.path().is_dir() {
                stack.push(rel);
            } else if !output(&rel) {
                copy(&rel)?;
            }
        }
    }
    println!(
        "created {}: edit src/customConstants.rs and src/lib.rs, then `cd {} && cargo build && ./setup NAME && ./run NAME 0 OUT`",
        dst.display(),
        dst.display()
    );
    Ok(())
}

fn main() {
    let cli = Cli::parse();
    // before any parallel loop (setups use them too), so the pool is the one run() would make
    exit_on_error("sphdem", join_thread_pool(cli.threads));
    let result = match &cli.command {
        Command::Validate {
            case,
            nx,
            dir,
            bound,
            restitution,
            friction,
            fluid,
            model,
            porosity,
            re,
            periodic,
            block: planes,
            maxtime,
        } => match case {
            _ if maxtime.is_some() && !matches!(case, CaseName::LidDrivenCavity) => {
                Err(DriverError::Usage(format!(
                    "validate --maxtime is for lid_driven_cavity; {} runs to its own end time",
                    case.name()
                )))
            }
            CaseName::RayleighTaylor => {
                let defaults = rayleigh_taylor::Case::default();
                let c = rayleigh_taylor::Case {
                    porosity: *porosity,
                    nx: nx.unwrap_or(defaults.nx),
                    fluid: fluid.unwrap_or(defaults.fluid),
                    ..defaults
                };
                layer::validate(&c, dir, bound.unwrap_or(0.1))
            }
            CaseName::Ergun => {
                let defaults = ergun::Case::default();
                let c = ergun::Case {
                    re: re.unwrap_or(ergun::custom_constants::RE),
                    porosity: *porosity,
                    nx: nx.unwrap_or(defaults.nx),
                    ..defaults
                };
                bed::validate(&c, dir, bound.unwrap_or(0.05))
            }
            CaseName::PorousBlock => {
                let defaults = porous_block::Case::default();
                let mut c = porous_block::Case {
                    porosity: *porosity,
                    nx: nx.unwrap_or(defaults.nx),
                    fluid: fluid.unwrap_or(defaults.fluid),
                    ..defaults
                };
                c.periodic = *periodic;
                if let Some([bottom, top]) = planes.as_deref() {
                    (c.bottom, c.top) = (*bottom, *top);
                }
                block::validate(&c, dir, bound.unwrap_or(0.02))
            }
            CaseName::LidDrivenCavity => cavity::validate_cavity(
                nx.unwrap_or(lid_driven_cavity::custom_constants::NX),
                re.unwrap_or(lid_driven_cavity::custom_constants::REYNOLDS_NUMBER),
                maxtime.unwrap_or(lid_driven_cavity::custom_constants::MAXTIME),
                &dir.join("lid_driven_cavity"),
                bound.unwrap_or(0.03),
            ),
            CaseName::DamBreak => dam::validate_dam_break(
                nx.unwrap_or(dam_break::custom_constants::NX),
                &dir.join("dam_break"),
                bound.unwrap_or(0.1),
            ),
            CaseName::StillTank => tank::validate_still_tank(
                nx.unwrap_or(still_tank::custom_constants::NX),
                &dir.join("still_tank"),
                bound.unwrap_or(0.01),
            ),
            CaseName::TaylorGreen => validate(nx.unwrap_or(50), dir, bound.unwrap_or(0.02)),
            CaseName::Poiseuille => {
                poiseuille::validate(&dir.join("poiseuille"), bound.unwrap_or(0.02))
            }
            CaseName::Sediment => sedimentation::validate(
                nx.unwrap_or(::sediment::custom_constants::NX),
                fluid.unwrap_or(::sediment::FluidName::Water),
                *model,
                dir,
                bound.unwrap_or(0.01),
            ),
            CaseName::DemBounce => {
                dem::validate_bounce(restitution.unwrap_or(0.5), &dir.join("dem_bounce"))
            }
            CaseName::DemImpacts => {
                let e = restitution.unwrap_or(dem_impacts::custom_constants::RESTITUTION);
                dem::validate_impacts(e, *friction, &dir.join("dem_impacts"))
            }
            CaseName::DemSettling => Err(DriverError::Usage(
                "dem_settling is the speed case: use `sphdem bench dem_settling`".into(),
            )),
        }
        .map(|ok| {
            if !ok {
                std::process::exit(1)
            }
        }),
        Command::Bench {
            case,
            nx,
            options: true,
            hfac,
            dir,
            maxtime,
            dim,
            ..
        } => match case {
            _ if nx.len() > 1 => Err(DriverError::Usage(format!(
                "bench --options runs one resolution, not {} (give one --nx)",
                nx.len()
            ))),
            _ if *dim != 2 => Err(DriverError::Usage(
                "bench --options runs the 2D cases; --dim 3 is for `bench taylor_green` without \
                 --options"
                    .into(),
            )),
            CaseName::TaylorGreen => {
                let defaults = Case::default();
                let case = Case {
                    nx: nx.first().copied().unwrap_or(defaults.nx),
                    hfac: *hfac,
                    maxtime: maxtime.unwrap_or(defaults.maxtime),
                    ..defaults
                };
                options::bench(
                    &options::TaylorGreenOptions(case),
                    &options::taylor_green_runs(),
                    dir,
                )
            }
            CaseName::LidDrivenCavity => {
                let defaults = lid_driven_cavity::Case::default();
                let case = lid_driven_cavity::Case {
                    nx: nx.first().copied().unwrap_or(30),
                    maxtime: maxtime.unwrap_or(defaults.maxtime),
                    ..defaults
                };
                options::bench(&options::CavityOptions(case), &options::cavity_runs(), dir)
            }
            _ => Err(DriverError::Usage(format!(
                "bench --options runs taylor_green and lid_driven_cavity, not {}",
                case.name()
            ))),
        },
        Command::Bench {
            case,
            nx,
            hfac,
            dir,
            maxtime,
            layers,
            dim,
            ..
        } => match case {
            _ if *dim != 2 && !matches!(case, CaseName::TaylorGreen) => Err(DriverError::Usage(
                format!("bench --dim is for taylor_green, not {}", case.name()),
            )),
            CaseName::DemSettling => {
                dem::bench_settling(maxtime.unwrap_or(0.02), *layers, &dir.join("dem_settling"))
            }
            CaseName::TaylorGreen => {
                let defaults: &[usize] = if *dim == 3 {
                    &[12, 16, 24]
                } else {
                    &[25, 50, 100, 200]
                };
                let nx = if nx.is_empty() { defaults } else { nx };
                let t = maxtime.unwrap_or(taylor_green::custom_constants::MAXTIME);
                bench(nx, *hfac, *dim, t, dir)
            }
            CaseName::Poiseuille
            | CaseName::DemBounce
            | CaseName::DemImpacts
            | CaseName::Sediment
            | CaseName::PorousBlock
            | CaseName::Ergun
            | CaseName::RayleighTaylor
            | CaseName::StillTank
            | CaseName::DamBreak => Err(DriverError::Usage(format!(
                "{} is a validation case: use `sphdem validate {}`",
                case.name(),
                case.name()
            ))),
            CaseName::LidDrivenCavity => Err(DriverError::Usage(
                "lid_driven_cavity is a validation case: use `sphdem validate lid_driven_cavity`, \
                 or `sphdem bench lid_driven_cavity --options` over the scheme's options"
                    .into(),
            )),
        },
        Command::Scale { case, .. } | Command::Stress { case, .. }
            if !matches!(case, CaseName::TaylorGreen) =>
        {
            Err(DriverError::Usage(format!(
                "scale and stress run taylor_green only, not {}",
                case.name()
            )))
        }
        Command::Compare {
            code,
            case,
            nx,
            dir,
        } => match (code, case) {
            (OtherCode::Pysph, CaseName::TaylorGreen) => compare::pysph_taylor_green(*nx, dir),
            (OtherCode::Pysph, CaseName::DamBreak) => compare::pysph_dam_break(*nx, dir),
            (_, case) => Err(DriverError::Usage(format!(
                "compare runs taylor_green and dam_break only, not {}",
                case.name()
            ))),
        },
        Command::Inspect { name, step } => inspect::inspect(name, *step).map(|s| print!("{s}")),
        Command::Sweep {
            case,
            nx,
            fluids,
            porosities,
            periodic,
            dir,
        } => match case {
            CaseName::Sediment if !fluids.is_empty() => {
                sweep::sediment_fluids(fluids, nx.first().copied().unwrap_or(10), dir)
            }
            CaseName::Sediment if !nx.is_empty() => sweep::sediment_resolution(nx, dir),
            CaseName::PorousBlock if !porosities.is_empty() && nx.len() > 1 => {
                sweep::porous_block_resolution(porosities, *periodic, nx, dir)
            }
            CaseName::PorousBlock if !porosities.is_empty() => {
                let default = porous_block::Case::default().nx;
                sweep::porous_block(
                    porosities,
                    *periodic,
                    nx.first().copied().unwrap_or(default),
                    dir,
                )
            }
            _ => Err(DriverError::Usage(format!(
                "sweep {case:?}: give --nx or --fluids (sediment) or --porosities (porous_block)"
            ))),
        },
        Command::Scale {
            case: _,
            nx,
            ranks,
            steps,
            repeat,
            dir,
        } => scale::scale(*nx, ranks, *steps, *repeat, dir),
        Command::NewProject {
            name,
            from,
            projects,
        } => new_project(name, from, projects),
        Command::Stress {
            case: _,
            nx,
            maxtime,
            cfl,
            noise,
            dir,
        } => stress(*nx, *maxtime, cfl, noise, dir),
    };
    exit_on_error("sphdem", result);
}
