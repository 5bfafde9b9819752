//! # One grain settling in a column of fluid
//!
//! The single-particle sedimentation of Robinson, Ramaioli & Luding (2014, section 4.1;
//! `coupling-and-dem.md` §2.1): a glass grain (d = 100 µm, ρ_p = 2500 kg/m³) in a column
//! L × L × 2L (L = 4 mm, periodic in x and y, a no-slip floor) filled 1.5 L deep with one of the
//! paper's fluids, coupled both ways through the locally averaged Navier–Stokes equations. The
//! fluid first settles under gravity with the grain held (DAMPTIME = the release time); the
//! grain is then released from rest and its settling velocity follows
//!
//! - Stokes drag: v(t) = v_t (1 − e^(−t/τ_p)), v_t = (ρ_p − ρ_f) g d²/(18 μ), τ_p = ρ_p d²/(18 μ);
//! - Di Felice drag: the solution of m dv/dt = (ρ_p − ρ_f) V g − f_d(v), which ends at the v_t of
//!   C_d Re² = (4/3) Ar.
//!
//! The grain's own velocity is measured (as an experiment would), not the slip.

#[path = "customConstants.rs"]
pub mod custom_constants;

use custom_constants::*;
use glam::DVec3;
use sphdem_core::coupling::constants::CouplingConstants;
use sphdem_core::coupling::drag::{DragLaw, Fluid};
use sphdem_core::coupling::porosity::porosity_of;
use sphdem_core::coupling::scheme::CouplingScheme;
use sphdem_core::coupling::terminal::{settling_transient, stokes_relaxation_time};
use sphdem_core::dem::contact::{Coulomb, Linear, RollingResistance};
use sphdem_core::dem::params::DemParams;
use sphdem_core::dem::particle::DemParticle;
use sphdem_core::dem::placement::Grains;
use sphdem_core::dem::scheme::DemScheme;
use sphdem_core::dem::wall::Wall;
use sphdem_core::hooks::NoHooks;
use sphdem_core::kernel::Wendland;
use sphdem_core::params::Params;
use sphdem_core::prelude::{Particle, Scheme};
use sphdem_core::sph::eos::{self, prb_for_sound_speed};
use sphdem_io::{globals_file, naming, vtk::Vtu};
use sphdem_mpi::driver::{
    grains_base, run_coupled, write_coupled_initial, CouplingSetup, DriverError, RunArgs,
    RunReport, SetupArgs,
};
use std::path::Path;

#[cfg(not(feature = "LIQ_DEM"))]
compile_error!("this project is a coupled one: it needs LIQ_DEM");

/// The drag law of this build (one of the features DI_FELICE, STOKES, ERGUN, GIDASPOW, WEN_YU).
#[cfg(feature = "STOKES")]
pub type Drag = sphdem_core::coupling::drag::Stokes;
/// The drag law of this build.
#[cfg(feature = "ERGUN")]
pub type Drag = sphdem_core::coupling::drag::Ergun;
/// The drag law of this build.
#[cfg(feature = "GIDASPOW")]
pub type Drag = sphdem_core::coupling::drag::Gidaspow;
/// The drag law of this build.
#[cfg(feature = "WEN_YU")]
pub type Drag = sphdem_core::coupling::drag::WenYu;
/// The drag law of this build.
#[cfg(not(any(
    feature = "STOKES",
    feature = "ERGUN",
    feature = "GIDASPOW",
    feature = "WEN_YU"
)))]
pub type Drag = sphdem_core::coupling::drag::DiFelice;

/// The fluid: Wendland kernel, Morris viscosity, superficial density.
pub struct Column;

impl Scheme for Column {
    type V = DVec3;
    type Kernel = sphdem_core::kernel::Wendland;
    type Viscosity = sphdem_core::sph::viscosity::Morris;
    const ANTICLUMPING: bool = false;
    const LIQ_DEM: bool = true;
}

/// The grain: the linear spring of the paper, coupled.
pub struct Grain;

impl DemScheme for Grain {
    type Law = Linear;
    const COUPLED: bool = true;
}

/// A coupled scene in this project's fluid: the grains' scheme `G` and the drag law `D`, the
/// switches at their defaults (the fixed bed's and the grain layer's scenes).
pub struct Scene<G, D>(std::marker::PhantomData<(G, D)>);

impl<G: DemScheme, D: DragLaw + Default> CouplingScheme for Scene<G, D> {
    type Fluid = Column;
    type Dem = G;
    type Drag = D;
}

/// The coupled scene with drag law `D`, one-way (`ONE_WAY`: the fluid does not feel the grain)
/// or two-way.
pub struct SedimentWith<D, const ONE_WAY: bool>(std::marker::PhantomData<D>);

impl<D: DragLaw + Default, const ONE_WAY: bool> CouplingScheme for SedimentWith<D, ONE_WAY> {
    type Fluid = Column;
    type Dem = Grain;
    type Drag = D;
    const ONE_WAY: bool = ONE_WAY;
    const VARIABLE_TIMESTEP: bool = cfg!(feature = "LIQ_DEM_VARIABLE_TIMESTEP");
}

/// The coupled scene of this build: its drag law, and `LIQ_DEM_ONE_WAY_COUPLE`.
pub type Sediment = SedimentWith<Drag, { cfg!(feature = "LIQ_DEM_ONE_WAY_COUPLE") }>;

/// The fluids of the paper's table (`coupling-and-dem.md` §2).
#[derive(Copy, Clone, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum FluidName {
    /// Water–glycerol: ρ_f = 1150 kg/m³, μ = 8.9e-3 Pa s (Re_p ≈ 0.01).
    Glycerol,
    /// Water: ρ_f = 1000 kg/m³, μ = 8.9e-4 Pa s (Re_p ≈ 0.9).
    Water,
    /// Air: ρ_f = 1.1839 kg/m³, μ = 1.86e-5 Pa s (Re_p ≈ 3; needs a taller column than this one
    /// to reach v_t).
    Air,
    /// Water at 0.6 μ (Re_p ≈ 2).
    #[value(name = "water-2re")]
    Water2Re,
    /// Water at 0.24 μ (Re_p ≈ 9).
    #[value(name = "water-10re")]
    Water10Re,
}

impl FluidName {
    /// Density and dynamic viscosity.
    pub fn fluid(self) -> Fluid {
        let (density, viscosity) = match self {
            FluidName::Glycerol => (1150.0, 8.9e-3),
            FluidName::Water => (1000.0, 8.9e-4),
            FluidName::Air => (1.1839, 1.86e-5),
            FluidName::Water2Re => (1000.0, 5.34e-4),
            FluidName::Water10Re => (1000.0, 2.14e-4),
        };
        Fluid { density, viscosity }
    }
}

/// The run-time choices of `setup`.
#[derive(clap::Args, Clone, Debug)]
pub struct Case {
    /// Fluid particles across L (PSEP = L/NX)
    #[arg(long, default_value_t = NX)]
    pub nx: usize,
    /// The fluid
    #[arg(long, value_enum, default_value_t = FluidName::Water)]
    pub fluid: FluidName,
    /// End time (s); by default the release time plus 8 τ_p
    #[arg(long)]
    pub maxtime: Option<f64>,
    /// Number of outputs over [0, maxtime]
    #[arg(long, default_value_t = OUTSTEP)]
    pub outstep: u64,
    /// Height of the grain's centre at the start (m)
    #[arg(long, default_value_t = START_HEIGHT)]
    pub height: f64,
    /// The fluid settles with the grain held until this time (s): DAMPTIME
    #[arg(long, default_value_t = RELEASE_TIME)]
    pub release: f64,
}

impl Default for Case {
    fn default() -> Self {
        Case {
            nx: NX,
            fluid: FluidName::Water,
            maxtime: None,
            outstep: OUTSTEP,
            height: START_HEIGHT,
            release: RELEASE_TIME,
        }
    }
}

impl Case {
    /// The end time.
    pub fn maxtime(&self) -> f64 {
        let tau = stokes_relaxation_time(&self.fluid.fluid(), 2.0 * DEM_RADIUS, DEM_DENS);
        self.maxtime
            .unwrap_or(RELEASE_TIME + RELAXATION_TIMES * tau)
    }
}

/// The sound speed: CSFAC × VMAX, VMAX = 2 √(2 g 2L).
pub fn sound_speed() -> f64 {
    CSFAC * 2.0 * (2.0 * GRAVITY.length() * RMAX[2]).sqrt()
}

/// The fluid's parameters (the fluid's kinematic viscosity, reference density, sound speed).
pub fn params(case: &Case) -> Params {
    let fluid = case.fluid.fluid();
    let c0 = sound_speed();
    Params {
        ndim: 3,
        rmin: RMIN,
        rmax: RMAX,
        periodic: PERIODIC,
        ghost: GHOST,
        dens_drop: [0.0; 3],
        walls: [false; 6],
        gamma: GAMMA,
        prb: prb_for_sound_speed(c0, fluid.density, fluid.density, GAMMA),
        refd: fluid.density,
        dens: fluid.density,
        spsound: c0,
        viscosity: fluid.kinematic_viscosity(),
        hfac: HFAC,
        psep: L / case.nx as f64,
        cfl: CFL,
        shifting: 0.0,
        maxtime: case.maxtime(),
        damptime: case.release,
        outstep: case.outstep,
        restart_every_n_steps: RESTART_EVERY_N_STEPS,
    }
}

/// The grains' box: the fluid's, with no mirror faces (the floor is a wall).
pub fn grain_box(case: &Case) -> Params {
    Params {
        ghost: [0; 6],
        ..params(case)
    }
}

/// The water column on a lattice of spacing PSEP filling z < DEPTH, at rest in hydrostatic
/// balance: P = ρ_0 g (DEPTH − z).
pub fn initial_fluid(case: &Case) -> Vec<Particle<DVec3>> {
    let p = params(case);
    let nz = (DEPTH / p.psep).round() as usize;
    let g = GRAVITY.length();
    fluid_lattice([case.nx, case.nx, nz], &p, |r| p.refd * g * (DEPTH - r.z))
}

/// Fluid particles at rest on the lattice of `n` cells of spacing PSEP of `params` from the
/// origin, centres at (i + ½) PSEP, each at the Tait density of its pressure
/// (ρ = ρ_0 (1 + P/B)^(1/γ)), mass ρ PSEP³, h = HFAC PSEP, tags from 1, x fastest.
pub fn fluid_lattice(
    n: [usize; 3],
    params: &Params,
    pressure: impl Fn(DVec3) -> f64,
) -> Vec<Particle<DVec3>> {
    let dx = params.psep;
    (0..n[0] * n[1] * n[2])
        .map(|k| {
            let (i, j, l) = (k % n[0], (k / n[0]) % n[1], k / (n[0] * n[1]));
            let r = DVec3::new(i as f64 + 0.5, j as f64 + 0.5, l as f64 + 0.5) * dx;
            let dens = tait_density(params, pressure(r));
            Particle::sph(
                k as u64 + 1,
                r,
                DVec3::ZERO,
                dens,
                dens * dx * dx * dx,
                params.hfac * dx,
            )
        })
        .collect()
}

/// The density of pressure P by the Tait equation of `params` ([`eos::tait_density`]).
pub fn tait_density(params: &Params, pressure: f64) -> f64 {
    eos::tait_density(pressure, params.prb, params.refd, params.gamma)
}

/// The paper's grains (d = 100 µm, ρ_p = 2500 kg/m³), tagged from 1: the kind the grid
/// placements of the porous block and the grain layer use.
pub fn grain_kind() -> Grains {
    Grains {
        radius: DEM_RADIUS,
        density: DEM_DENS,
        first_tag: 1,
    }
}

/// DENS_DROP for a pressure drop `dp` across a periodic box in a fluid of porosity `eps`: the
/// jump of the superficial density ρ̂ = ερ between the pressures ±ΔP/2.
pub fn density_jump(params: &Params, eps: f64, dp: f64) -> f64 {
    eps * (tait_density(params, 0.5 * dp) - tait_density(params, -0.5 * dp))
}

/// Put the fluid `fluid` of `params` among the grains `grains` at its superficial density: ε
/// of each particle from the grains (coupling radius 2h, the floor), ρ̂ = ερ and mass ρ̂ PSEP³
/// (the volume a particle stands for stays PSEP³).
pub fn at_superficial_density(
    fluid: &mut [Particle<DVec3>],
    grains: &[DemParticle],
    params: &Params,
) -> Result<(), DriverError> {
    let radius = COUPLING_RADIUS_OVER_H * params.hfac * params.psep;
    let eps = porosity_of::<Wendland>(fluid, grains, params.boundaries(), radius, POROSITY_FLOOR)?;
    for (p, e) in fluid.iter_mut().zip(eps) {
        p.porosity = e;
        p.dens *= e;
        p.mass *= e;
    }
    Ok(())
}

/// The grain, at rest on the column's axis at the case's height.
pub fn grains(case: &Case) -> Vec<DemParticle> {
    let r = DVec3::new(0.5 * L, 0.5 * L, case.height);
    vec![DemParticle::sphere(1, r, DVec3::ZERO, DEM_RADIUS, DEM_DENS)]
}

/// The floor, for the grains.
pub fn walls() -> Vec<Wall> {
    vec![Wall::plane(DVec3::ZERO, DVec3::Z)]
}

/// The DEM constants: the paper's soft spring, and a step of t_c/50 or the coupling limit
/// τ_p/5 of `fluid`, whichever is shorter.
pub fn dem_params(fluid: FluidName) -> DemParams<Linear> {
    let law = Linear {
        k: DEM_K,
        gamma: DEMGAMMA,
        kt: DEM_K,
    };
    let tc = PI / (DEM_K / DEM_MIN_REDUCED_MASS).sqrt();
    let tau = stokes_relaxation_time(&fluid.fluid(), 2.0 * DEM_RADIUS, DEM_DENS);
    DemParams {
        law,
        friction: Coulomb {
            mu: 0.0,
            gamma_t: 0.0,
        },
        rolling: RollingResistance { mu_r: 0.0 },
        dt: (tc / 50.0).min(tau / 5.0),
        gravity: GRAVITY,
        v_char: 0.0,
    }
}

/// What `run` couples with, from the fluid's parameters: the fluid of the drag laws (ρ_f =
/// REFD, μ = ν REFD), the coupling radius 2h and the floor, and the release time DAMPTIME.
pub fn coupling<C: CouplingScheme>(params: &Params) -> CouplingSetup<C, NoHooks>
where
    C::Drag: Default,
{
    CouplingSetup {
        constants: CouplingConstants {
            fluid: Fluid {
                density: params.refd,
                viscosity: params.viscosity * params.refd,
            },
            radius: COUPLING_RADIUS_OVER_H * params.hfac * params.psep,
            floor: POROSITY_FLOOR,
            wall_spacing: None,
        },
        drag: C::Drag::default(),
        release: params.damptime,
        hooks: NoHooks,
    }
}

/// The analytic settling speed (downwards) of the grain at `t` after its release in `fluid`,
/// with drag law `law`.
pub fn analytic_speed(law: &impl DragLaw, fluid: &Fluid, t: f64) -> f64 {
    settling_transient(law, fluid, 2.0 * DEM_RADIUS, DEM_DENS, GRAVITY.length(), t)
}

/// One settling run, measured.
pub struct Settling {
    /// Time after the release and the measured and analytic settling speeds (downwards), at
    /// each output after the release.
    pub samples: Vec<(f64, f64, f64)>,
    /// The measured terminal velocity (the mean of the last quarter of the samples) over the
    /// analytic one, minus one.
    pub terminal_error: f64,
    /// The largest |v − v_analytic| over the samples, relative to the terminal velocity.
    pub transient_error: f64,
    /// Fluid steps taken.
    pub steps: u64,
    /// Wall-clock seconds stepping.
    pub seconds: f64,
}

impl Case {
    /// Check the values, one line each.
    pub fn check(&self) -> Result<(), DriverError> {
        let top = RMAX[2] - DEM_RADIUS;
        let bad = |m: String| Err(DriverError::Usage(m));
        if self.nx < 6 {
            return bad(format!(
                "--nx {} is too small: use at least 6 fluid particles across the column",
                self.nx
            ));
        }
        if !(self.height > DEM_RADIUS && self.height < top) {
            return bad(format!(
                "--height {} puts the grain outside the column; use a height in (R, 2L − R) = \
                 ({DEM_RADIUS}, {top})",
                self.height
            ));
        }
        if !(self.release >= 0.0 && self.release < self.maxtime()) {
            return bad(format!(
                "--release {} must lie in [0, MAXTIME = {})",
                self.release,
                self.maxtime()
            ));
        }
        Ok(())
    }
}

/// Check `case` and write its initial files (the fluid's and the grain's) under the name of
/// `args`.
pub fn setup(args: &SetupArgs, case: &Case) -> Result<(), DriverError> {
    case.check()?;
    write_coupled_initial::<Grain>(
        args,
        initial_fluid(case),
        params(case),
        grains(case),
        grain_box(case),
        dem_params(case.fluid),
        walls(),
    )
}

/// Make `dir`, write a case's initial files there as `name` with `write` (over any earlier
/// ones), and return the arguments that run it quietly from the start into `dir/out`, and that
/// base name.
pub fn set_up_in(
    dir: &Path,
    name: &str,
    write: impl FnOnce(&SetupArgs) -> Result<(), DriverError>,
) -> Result<(RunArgs, String), DriverError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| DriverError::Usage(format!("{}: {e}", dir.display())))?;
    let init = dir.join(name).to_string_lossy().into_owned();
    let out = dir.join("out").to_string_lossy().into_owned();
    write(&SetupArgs {
        name: init.clone(),
        force: true,
    })?;
    Ok((RunArgs::from_start(&init, &out, true), out))
}

/// Set up and run `case` with the coupling `C` in `dir` (files `sediment*`, and the run's
/// `out*`); returns the run's base name and report.
pub fn setup_and_run<C: CouplingScheme<Dem = Grain>>(
    case: &Case,
    dir: &Path,
) -> Result<(String, RunReport), DriverError>
where
    C::Drag: Default,
{
    let (args, out) = set_up_in(dir, "sediment", |a| setup(a, case))?;
    let report = run_coupled(&args, |_| walls(), coupling::<C>)?;
    Ok((out, report))
}

/// The grain's position and velocity at output `k` of run `out`.
pub fn grain_at(out: &str, k: u64) -> Result<(DVec3, DVec3), DriverError> {
    let path = naming::output_vtu(&grains_base(out), k, 0);
    let vtu = Vtu::read(&path)?;
    let bad = || DriverError::Usage(format!("{}: not one grain's output", path.display()));
    let r = vtu.points.as_ref().ok_or_else(bad)?.values.to_f64();
    let v = vtu.point_array("v").ok_or_else(bad)?.values.to_f64();
    if r.len() != 3 || v.len() != 3 {
        return Err(bad());
    }
    Ok((DVec3::from_slice(&r), DVec3::from_slice(&v)))
}

/// The times of the outputs of run `out`.
pub fn output_times(out: &str) -> Result<Vec<f64>, DriverError> {
    Ok(globals_file::read_table(&naming::globals(out, 0))?
        .column("time")
        .unwrap_or_default())
}

/// Set up and run `case` with the coupling `C` in `dir`, and measure the grain's own settling
/// velocity at every output after the release against the analytic transient of `C`'s drag law.
pub fn settle<C: CouplingScheme<Dem = Grain>>(
    case: &Case,
    dir: &Path,
) -> Result<Settling, DriverError>
where
    C::Drag: Default,
{
    let (out, report) = setup_and_run::<C>(case, dir)?;
    let times = output_times(&out)?;
    let (law, fluid) = (C::Drag::default(), case.fluid.fluid());
    let mut samples = Vec::new();
    for (k, &t) in times.iter().enumerate().filter(|(_, t)| **t > case.release) {
        let (_, v) = grain_at(&out, k as u64)?;
        let t = t - case.release;
        samples.push((t, -v.z, analytic_speed(&law, &fluid, t)));
    }
    if samples.len() < 4 {
        return Err(DriverError::Usage(format!(
            "{} outputs after the release; raise --outstep or --maxtime",
            samples.len()
        )));
    }
    let vt = analytic_speed(&law, &fluid, 50.0 * samples[samples.len() - 1].0);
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
