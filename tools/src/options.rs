//! `sphdem bench taylor_green --options` and `sphdem bench lid_driven_cavity --options`: run
//! time against error over the compile-time options of the scheme (issue 13). Each combination
//! of kernel, viscosity, δ-SPH and corrected gradient is its own [`Combo`] scheme, compiled
//! into this program; each is run in memory and measured by its case's error: the largest
//! relative error of max|v| over the outputs (Taylor–Green, as `bench taylor_green` reads it)
//! or the largest centre-line deviation from Ghia, Ghia & Shin, of the lid speed
//! (lid-driven cavity, as `validate lid_driven_cavity` reads it). A table, a CSV and a PNG of
//! the error against the run time.

use crate::{figures, io_err, make_dir};
use glam::DVec2;
use lid_driven_cavity::custom_constants::{psep, HFAC};
use lid_driven_cavity::{centre_line_errors, Cavity, Flow};
use sphdem_core::kernel::{CubicSpline, KernelShape, Normalised, Quintic, Wendland};
use sphdem_core::prelude::{Globals, Kind, Scheme, SerialHalo, Simulation};
use sphdem_core::sph::viscosity::{Cleary, Monaghan, Morris, Viscosity};
use sphdem_mpi::driver::DriverError;
use std::marker::PhantomData;
use std::path::Path;
use taylor_green::{decay_with, TaylorGreen};

/// δ of the runs with δ-SPH (Molteni & Colagrossi's usual value).
const DELTA: f64 = 0.1;

/// The scheme `Base` (a project's: it gives every other setting) with kernel `K`, viscosity
/// `Visc`, δ-SPH at [`DELTA`] when `DELTA_SPH` and Bonet and Lok's corrected gradient when
/// `CORRECTED`.
pub struct Combo<Base, K, Visc, const DELTA_SPH: bool, const CORRECTED: bool>(
    PhantomData<(Base, K, Visc)>,
);

impl<Base, K, Visc, const DELTA_SPH: bool, const CORRECTED: bool> Scheme
    for Combo<Base, K, Visc, DELTA_SPH, CORRECTED>
where
    Base: Scheme,
    K: Normalised<Base::V>,
    Visc: Viscosity<Base::V>,
{
    type V = Base::V;
    type Kernel = K;
    type Viscosity = Visc;
    const ALPHA_ARTIFICIAL: f64 = Base::ALPHA_ARTIFICIAL;
    const ANTICLUMPING: bool = Base::ANTICLUMPING;
    const PARTICLE_SHIFTING: bool = Base::PARTICLE_SHIFTING;
    const LIQ_DEM: bool = Base::LIQ_DEM;
    const DUMMY_WALLS: bool = Base::DUMMY_WALLS;
    const REPULSIVE_WALLS: Option<sphdem_core::boundary::BoundaryForce> = Base::REPULSIVE_WALLS;
    const CORRECTED_GRADIENT: bool = CORRECTED;
    const DELTA_SPH: Option<f64> = if DELTA_SPH { Some(DELTA) } else { None };
    const REINIT_DENS_EVERY_N_STEPS: Option<u64> = Base::REINIT_DENS_EVERY_N_STEPS;
    const REINIT_DENS_AT_N_STEPS: Option<u64> = Base::REINIT_DENS_AT_N_STEPS;
    const REINIT_DENS_MLS: bool = Base::REINIT_DENS_MLS;
    const TIME_OVERIDE: Option<f64> = Base::TIME_OVERIDE;
    const NSTEP_OVERIDE: Option<u64> = Base::NSTEP_OVERIDE;
}

/// The options of one combination, as the table names them.
#[derive(Clone, Debug)]
pub struct Options {
    /// The kernel's name.
    pub kernel: &'static str,
    /// The viscosity's name.
    pub viscosity: &'static str,
    /// δ of δ-SPH, if on.
    pub delta: Option<f64>,
    /// Whether the continuity equation uses the corrected gradient.
    pub corrected: bool,
}

impl Options {
    /// The options of scheme `S`.
    fn of<S: Scheme>() -> Self {
        Options {
            kernel: <S::Kernel as KernelShape>::NAME,
            viscosity: <S::Viscosity as Viscosity<S::V>>::NAME,
            delta: S::DELTA_SPH,
            corrected: S::CORRECTED_GRADIENT,
        }
    }

    /// The short label of the plot: viscosity, then "δ" and "CG" for the switches that are on.
    fn label(&self) -> String {
        let mut s = self.viscosity.to_string();
        if self.delta.is_some() {
            s.push_str(" δ");
        }
        if self.corrected {
            s.push_str(" CG");
        }
        s
    }
}

/// What one run measured.
pub struct Measured {
    /// Particles (fluid and walls).
    pub particles: usize,
    /// Steps taken.
    pub steps: u64,
    /// Wall-clock seconds of the stepping.
    pub seconds: f64,
    /// The case's error.
    pub error: f64,
}

/// A case the options are run on.
pub trait Bench: Sized {
    /// The project's scheme: every setting but the four varied.
    type Base: Scheme<V = DVec2>;
    /// The case's name, in file names and in the CSV.
    const NAME: &'static str;
    /// Particles per side.
    fn nx(&self) -> usize;
    /// What the error is, for the table and the plot's axis.
    const ERROR: &'static str;
    /// The case and its size, for the table's heading and the plot's title.
    fn title(&self) -> String;
    /// Run the case with scheme `S` and measure it.
    fn measure<S: Scheme<V = DVec2>>(&self) -> Result<Measured, DriverError>;
}

/// One combination of a case: its options and the run of its scheme.
pub type Run<C> = (Options, fn(&C) -> Result<Measured, DriverError>);

/// The combination of `C` with scheme `S`.
fn combination<C: Bench, S: Scheme<V = DVec2>>() -> Run<C> {
    (Options::of::<S>(), C::measure::<S>)
}

/// δ-SPH off and on, kernel `K` and viscosity `Visc`, corrected gradient `CORRECTED`.
fn deltas<C: Bench, K, Visc, const CORRECTED: bool>() -> [Run<C>; 2]
where
    K: Normalised<DVec2>,
    Visc: Viscosity<DVec2>,
{
    [
        combination::<C, Combo<C::Base, K, Visc, false, CORRECTED>>(),
        combination::<C, Combo<C::Base, K, Visc, true, CORRECTED>>(),
    ]
}

/// δ-SPH off and on, each with the plain and the corrected gradient, kernel `K`, viscosity
/// `Visc`.
fn switches<C: Bench, K: Normalised<DVec2>, Visc: Viscosity<DVec2>>() -> Vec<Run<C>> {
    [deltas::<C, K, Visc, false>(), deltas::<C, K, Visc, true>()].concat()
}

/// Every switch with each of Monaghan's, Morris's and Cleary's viscosity, kernel `K`.
fn viscosities<C: Bench, K: Normalised<DVec2>>() -> Vec<Run<C>> {
    [
        switches::<C, K, Monaghan>(),
        switches::<C, K, Morris>(),
        switches::<C, K, Cleary>(),
    ]
    .concat()
}

/// The smoothing length over the particle spacing for kernel `K`, from a project's `hfac` (set
/// for a kernel of support 2h): the same support radius 2·hfac·Δx for every kernel (the
/// quintic's, of support 3h, gets h = 4/3 Δx at hfac = 2), so every kernel sees the same
/// neighbours.
fn h_factor<K: KernelShape>(hfac: f64) -> f64 {
    hfac * 2.0 / K::SUPPORT
}

/// The Taylor–Green vortex (projects/taylor_green) at Re = 100.
pub struct TaylorGreenOptions(pub taylor_green::Case);

impl Bench for TaylorGreenOptions {
    type Base = TaylorGreen;
    const NAME: &'static str = "taylor_green";
    const ERROR: &'static str = "largest relative error of max|v| over the outputs";

    fn nx(&self) -> usize {
        self.0.nx
    }

    fn title(&self) -> String {
        format!(
            "Taylor–Green vortex, Re = {}, nx = {}, t = {}",
            self.0.re, self.0.nx, self.0.maxtime
        )
    }

    fn measure<S: Scheme<V = DVec2>>(&self) -> Result<Measured, DriverError> {
        let case = taylor_green::Case {
            hfac: h_factor::<S::Kernel>(self.0.hfac),
            ..self.0.clone()
        };
        // at every output time, as `bench taylor_green` reads it
        let d = decay_with::<S>(&case, case.outstep as usize)?;
        Ok(Measured {
            particles: d.particles,
            steps: d.steps,
            seconds: d.step_seconds,
            error: (1..d.time.len())
                .map(|i| d.max_v_error(i).abs())
                .fold(0.0, f64::max),
        })
    }
}

/// The Taylor–Green combinations: cubic spline, Wendland and quintic kernel × Monaghan's,
/// Morris's and Cleary's viscosity × δ-SPH off and on × corrected gradient off and on (36).
pub fn taylor_green_runs() -> Vec<Run<TaylorGreenOptions>> {
    [
        viscosities::<TaylorGreenOptions, CubicSpline>(),
        viscosities::<TaylorGreenOptions, Wendland>(),
        viscosities::<TaylorGreenOptions, Quintic>(),
    ]
    .concat()
}

/// The lid-driven cavity (projects/lid_driven_cavity).
pub struct CavityOptions(pub lid_driven_cavity::Case);

impl Bench for CavityOptions {
    type Base = Cavity;
    const NAME: &'static str = "lid_driven_cavity";
    const ERROR: &'static str = "largest centre-line deviation from Ghia et al., of the lid speed";

    fn nx(&self) -> usize {
        self.0.nx
    }

    fn title(&self) -> String {
        format!(
            "Lid-driven cavity, Re = {}, {} particles across, t = {}",
            self.0.re, self.0.nx, self.0.maxtime
        )
    }

    /// Run to the end time in memory with the belt of the lid, then read the centre lines from
    /// the fluid's velocities and the walls' (as `validate lid_driven_cavity` reads its last
    /// output).
    fn measure<S: Scheme<V = DVec2>>(&self) -> Result<Measured, DriverError> {
        let support = <S::Kernel as KernelShape>::SUPPORT;
        if support != <<Cavity as Scheme>::Kernel as KernelShape>::SUPPORT {
            return Err(DriverError::Usage(format!(
                "the cavity's wall layers are laid for its own kernel's support, not {support}h"
            )));
        }
        let case = &self.0;
        let params = lid_driven_cavity::params(case);
        let mut hooks = lid_driven_cavity::Hooks::new(&params);
        let halo = SerialHalo::new(params.boundaries::<DVec2>());
        let mut sim = Simulation::<S>::new(
            lid_driven_cavity::initial_particles(case)?,
            params,
            Globals::default(),
            Box::new(halo),
        )?;
        while sim.globals().time < case.maxtime * (1.0 - 1e-12) {
            sim.step(&mut hooks)?;
        }
        let points = sim
            .data
            .locals()
            .iter()
            .map(|p| {
                let vel = if p.iam == Kind::Sph { p.v } else { p.vhat };
                ([p.r.x, p.r.y], [vel.x, vel.y])
            })
            .collect();
        let flow = Flow::new(points, HFAC * psep(case.nx));
        let (u, v) = centre_line_errors(&flow, case.re).map_err(DriverError::Usage)?;
        Ok(Measured {
            particles: sim.data.locals().len(),
            steps: sim.globals().step,
            seconds: sim.globals().timers.step,
            error: u.max(v),
        })
    }
}

/// The cavity's combinations (it is slow): cubic spline and Wendland kernel × δ-SPH off and on,
/// with the project's Morris viscosity and plain gradient (4).
pub fn cavity_runs() -> Vec<Run<CavityOptions>> {
    [
        deltas::<CavityOptions, CubicSpline, Morris, false>(),
        deltas::<CavityOptions, Wendland, Morris, false>(),
    ]
    .concat()
}

/// Run each of `runs` of `case` in turn; print the table and write the CSV and the PNG into
/// `dir`. A run that fails (a blow-up) is a row of its message.
pub fn bench<C: Bench>(case: &C, runs: &[Run<C>], dir: &Path) -> Result<(), DriverError> {
    make_dir(dir)?;
    let threads = rayon::current_num_threads();
    let csv_path = dir.join(format!("bench_options_{}.csv", C::NAME));
    let mut csv = csv::Writer::from_path(&csv_path).map_err(|e| io_err(&csv_path, e))?;
    csv.write_record([
        "case",
        "kernel",
        "viscosity",
        "delta_sph",
        "corrected_gradient",
        "nx",
        "threads",
        "particles",
        "steps",
        "seconds",
        "particle_steps_per_s",
        "error",
        "outcome",
    ])
    .map_err(|e| io_err(&csv_path, e))?;
    println!(
        "{} ({threads} thread{}); error: {}",
        case.title(),
        plural(threads),
        C::ERROR
    );
    println!(
        "{:<15} {:<9} {:>5} {:>5} {:>9} {:>7} {:>9} {:>14} {:>9}",
        "kernel", "viscosity", "δ", "CG", "particles", "steps", "time [s]", "part-steps/s", "error"
    );
    let mut points = Vec::new();
    for (options, run) in runs {
        let delta = options
            .delta
            .map_or_else(|| "off".into(), |d| d.to_string());
        let corrected = if options.corrected { "on" } else { "off" };
        print!(
            "{:<15} {:<9} {:>5} {:>5} ",
            options.kernel, options.viscosity, delta, corrected
        );
        let (numbers, outcome) = match run(case) {
            Ok(m) => {
                let throughput = m.steps as f64 * m.particles as f64 / m.seconds.max(1e-12);
                println!(
                    "{:>9} {:>7} {:>9.2} {:>14.3e} {:>8.3}%",
                    m.particles,
                    m.steps,
                    m.seconds,
                    throughput,
                    100.0 * m.error
                );
                points.push(figures::OptionsPoint {
                    kernel: options.kernel,
                    label: options.label(),
                    seconds: m.seconds,
                    error: m.error,
                });
                let numbers = [
                    m.particles.to_string(),
                    m.steps.to_string(),
                    format!("{:.6e}", m.seconds),
                    format!("{throughput:.6e}"),
                    format!("{:.6e}", m.error),
                ];
                (numbers, "ok".to_string())
            }
            Err(e) => {
                println!("failed: {e}");
                (Default::default(), e.to_string())
            }
        };
        let names = [
            C::NAME.to_string(),
            options.kernel.to_string(),
            options.viscosity.to_string(),
            delta,
            corrected.to_string(),
            case.nx().to_string(),
            threads.to_string(),
        ];
        csv.write_record(names.into_iter().chain(numbers).chain([outcome]))
            .map_err(|e| io_err(&csv_path, e))?;
    }
    csv.flush().map_err(|e| io_err(&csv_path, e))?;
    let png = dir.join(format!("bench_options_{}.png", C::NAME));
    let title = format!(
        "{}: error against run time ({threads} thread{})",
        case.title(),
        plural(threads)
    );
    figures::bench_options(&png, &title, &format!("{} (%)", C::ERROR), &points)?;
    println!("csv: {}\nplot: {}", csv_path.display(), png.display());
    Ok(())
}

/// "s" for a count other than one.
fn plural(n: usize) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}
