//! # Flow through a fixed bed: Ergun and Darcy
//!
//! The original's `ergun` case (`coupling-and-dem.md` §2.4): water in a fully periodic cube of
//! side L = 6.6 mm filled with a fixed simple cubic lattice of grains (d = 200 µm, `FIXED_DEM`,
//! ε = 0.8 by default), driven along x by a pressure drop ΔP imposed as a density jump across
//! the periodic x faces (the seed's `DENS_DROP`). The flow is uniform, so the bed's force balance
//! is exact: the fluid carries −ε∇P (the pressure gradient, less the share −V_p∇P that acts on
//! the grains and comes back through the reaction) against the drag of n = (1 − ε)/V_p grains per
//! unit volume,
//!
//! ε G = n f_d(U/ε), G = ΔP/L,
//!
//! with U the superficial velocity. With the textbook Ergun drag (f_d = V_p β w/(1 − ε)) this is
//! Ergun's equation for packed beds,
//!
//! G = 150 (1 − ε)² μ U/(ε³ d²) + 1.75 (1 − ε) ρ U²/(ε³ d),
//!
//! and Darcy's law (its first term) below Re = ρUd/μ ≈ 1. The setup imposes the ΔP of a target
//! Re; the run measures U and the pressure gradient in the fluid.

#[path = "customConstants.rs"]
pub mod custom_constants;

use custom_constants::*;
use glam::DVec3;
use sphdem_core::coupling::drag::{sphere_volume, DragLaw, Fluid};
use sphdem_core::coupling::terminal::stokes_relaxation_time;
use sphdem_core::dem::contact::{Coulomb, Linear, RollingResistance};
use sphdem_core::dem::params::DemParams;
use sphdem_core::dem::particle::DemParticle;
use sphdem_core::dem::placement::{add_grid_dem_particles_spaced, fitted_lattice, Grains};
use sphdem_core::dem::scheme::DemScheme;
use sphdem_core::diagnostics::straight_line;
use sphdem_core::params::Params;
use sphdem_core::prelude::Particle;
use sphdem_core::sph::eos::prb_for_sound_speed;
use sphdem_io::naming;
use sphdem_io::vtk::Vtu;
use sphdem_mpi::driver::{run_coupled, write_coupled_initial, DriverError, RunReport, SetupArgs};
use std::path::Path;

#[cfg(not(all(feature = "LIQ_DEM", feature = "FIXED_DEM")))]
compile_error!("the fixed bed needs LIQ_DEM and FIXED_DEM");

#[cfg(not(any(feature = "ERGUN", feature = "DI_FELICE")))]
compile_error!("choose the drag law: ERGUN (the default) or DI_FELICE");

/// The drag law of this build (ERGUN by default, or DI_FELICE, which wins if both are on).
#[cfg(feature = "DI_FELICE")]
pub type Drag = sphdem_core::coupling::drag::DiFelice;
/// The drag law of this build.
#[cfg(not(feature = "DI_FELICE"))]
pub type Drag = sphdem_core::coupling::drag::Ergun;

/// The bed: fixed grains that never touch.
pub struct Bed;

impl DemScheme for Bed {
    type Law = Linear;
    const FIXED_DEM: bool = true;
    const NO_DEM_CONTACTS: bool = true;
    const COUPLED: bool = true;
}

/// The coupled scene with drag law `D`: the column's fluid scheme in the bed.
pub type BedScene<D> = sediment::Scene<Bed, D>;

/// The run-time choices of `setup`.
#[derive(clap::Args, Clone, Debug)]
pub struct Case {
    /// Target Reynolds number ρ U d/μ of the superficial velocity U
    #[arg(long, default_value_t = RE)]
    pub re: f64,
    /// The bed's nominal porosity
    #[arg(long, default_value_t = POROSITY)]
    pub porosity: f64,
    /// Fluid particles across L
    #[arg(long, default_value_t = NX)]
    pub nx: usize,
    /// End time (s); by default 25 relaxation times of the fluid in the bed
    #[arg(long)]
    pub maxtime: Option<f64>,
    /// Number of outputs over [0, maxtime]
    #[arg(long, default_value_t = OUTSTEP)]
    pub outstep: u64,
}

impl Default for Case {
    fn default() -> Self {
        Case {
            re: RE,
            porosity: POROSITY,
            nx: NX,
            maxtime: None,
            outstep: OUTSTEP,
        }
    }
}

/// Water.
pub fn water() -> Fluid {
    Fluid {
        density: DENSITY,
        viscosity: VISCOSITY,
    }
}

/// The grains: d = 2 DEM_RADIUS, tagged from 1.
fn grain_kind() -> Grains {
    Grains {
        radius: DEM_RADIUS,
        density: DEM_DENS,
        first_tag: 1,
    }
}

/// The pressure gradient G = −dP/dx that drives superficial velocity `u` through a bed of
/// porosity `eps` with drag law `law`: ε G = n f_d(U/ε), n = (1 − ε)/V_p.
pub fn driving_gradient(law: &impl DragLaw, eps: f64, u: f64) -> f64 {
    let d = 2.0 * DEM_RADIUS;
    let f = law.force(&water(), d, eps, DVec3::new(u / eps, 0.0, 0.0)).x;
    (1.0 - eps) * f / (eps * sphere_volume(d))
}

/// Ergun's equation for the pressure gradient across a packed bed at superficial velocity `u`:
/// 150 (1 − ε)² μ U/(ε³ d²) + 1.75 (1 − ε) ρ U²/(ε³ d) (Ergun 1952); its first term is Darcy's
/// law with the Blake–Kozeny permeability, returned second.
pub fn ergun_gradient(eps: f64, u: f64) -> (f64, f64) {
    let (d, f) = (2.0 * DEM_RADIUS, water());
    let solid = 1.0 - eps;
    let darcy = 150.0 * solid * solid * f.viscosity * u / (eps.powi(3) * d * d);
    (
        darcy + 1.75 * solid * f.density * u * u / (eps.powi(3) * d),
        darcy,
    )
}

impl Case {
    /// The lattice: n³ grains of spacing L/n, and its porosity.
    pub fn lattice(&self) -> (usize, f64, f64) {
        fitted_lattice(&grain_kind(), L, self.porosity)
    }

    /// The bed's porosity (the lattice's).
    pub fn eps(&self) -> f64 {
        self.lattice().2
    }

    /// The target superficial velocity U = Re μ/(ρ d).
    pub fn target_velocity(&self) -> f64 {
        let f = water();
        self.re * f.viscosity / (f.density * 2.0 * DEM_RADIUS)
    }

    /// The imposed pressure drop ΔP = G L, G the [`driving_gradient`] of the target velocity
    /// with this build's drag law.
    pub fn pressure_drop(&self) -> f64 {
        driving_gradient(&Drag::default(), self.eps(), self.target_velocity()) * L
    }

    /// The fluid's relaxation time in the bed at the target: ρ̂ w/(n f_d(w)) = ρU/(εG), w = U/ε.
    pub fn relaxation_time(&self) -> f64 {
        let (eps, u) = (self.eps(), self.target_velocity());
        DENSITY * u / (eps * driving_gradient(&Drag::default(), eps, u))
    }

    /// The end time.
    pub fn maxtime(&self) -> f64 {
        self.maxtime
            .unwrap_or(RELAXATION_TIMES * self.relaxation_time())
    }

    /// The sound speed: CSFAC times the larger of the interstitial speed U/ε and √(ΔP/ρ), so the
    /// Mach number and the density's variation across the box stay within about 1 %.
    pub fn sound_speed(&self) -> f64 {
        let u = self.target_velocity() / self.eps();
        CSFAC * u.max((self.pressure_drop() / DENSITY).sqrt())
    }

    /// Check the values, one line each.
    pub fn check(&self) -> Result<(), DriverError> {
        let bad = |m: String| Err(DriverError::Usage(m));
        if !(self.re > 0.0 && self.re <= 100.0) {
            return bad(format!(
                "--re {} must lie in (0, 100]: Ergun's equation is fitted to packed beds up to \
                 about Re = 100",
                self.re
            ));
        }
        if !(self.porosity > 0.48 && self.porosity < 1.0) {
            return bad(format!(
                "--porosity {} must lie in (0.48, 1): a cubic lattice of touching spheres has ε = 0.476",
                self.porosity
            ));
        }
        if self.nx < 6 {
            return bad(format!(
                "--nx {} is too small: use at least 6 fluid particles across the box",
                self.nx
            ));
        }
        Ok(())
    }
}

/// The fluid's parameters: periodic on every face, DENS_DROP along x the density jump of ΔP.
pub fn params(case: &Case) -> Params {
    let p = without_drop(case);
    Params {
        dens_drop: [
            sediment::density_jump(&p, case.eps(), case.pressure_drop()),
            0.0,
            0.0,
        ],
        ..p
    }
}

/// The fluid's parameters before DENS_DROP.
fn without_drop(case: &Case) -> Params {
    let c0 = case.sound_speed();
    let prb = prb_for_sound_speed(c0, DENSITY, DENSITY, GAMMA);
    Params {
        ndim: 3,
        rmin: [0.0; 3],
        rmax: [L; 3],
        periodic: [true; 3],
        ghost: [0; 6],
        dens_drop: [0.0; 3],
        walls: [false; 6],
        gamma: GAMMA,
        prb,
        refd: DENSITY,
        dens: DENSITY,
        spsound: c0,
        viscosity: VISCOSITY / DENSITY,
        hfac: HFAC,
        psep: L / case.nx as f64,
        cfl: CFL,
        shifting: 0.0,
        maxtime: case.maxtime(),
        damptime: 0.0,
        outstep: case.outstep,
        restart_every_n_steps: RESTART_EVERY_N_STEPS,
    }
}

/// The bed: the lattice of `case` filling the box.
pub fn grains(case: &Case) -> Vec<DemParticle> {
    let (_, s, _) = case.lattice();
    add_grid_dem_particles_spaced(&grain_kind(), DVec3::ZERO, DVec3::splat(L), s)
}

/// The fluid at rest on a lattice of spacing PSEP, in the pressure profile of the imposed drop
/// (P = ΔP (½ − x/L)), at its superficial density among the grains.
pub fn initial_fluid(case: &Case) -> Result<Vec<Particle<DVec3>>, DriverError> {
    let (p, dp) = (params(case), case.pressure_drop());
    let mut fluid = sediment::fluid_lattice([case.nx; 3], &p, |r| dp * (0.5 - r.x / L));
    sediment::at_superficial_density(&mut fluid, &grains(case), &p)?;
    Ok(fluid)
}

/// The DEM constants: no gravity, no contacts, a step of t_c/50 or the coupling limit τ_p/5,
/// whichever is shorter.
pub fn dem_params() -> DemParams<Linear> {
    let tau = stokes_relaxation_time(&water(), 2.0 * DEM_RADIUS, DEM_DENS);
    let reduced_mass = 0.5 * DEM_DENS * grain_kind().volume();
    let tc = std::f64::consts::PI / (DEM_K / reduced_mass).sqrt();
    DemParams {
        law: Linear {
            k: DEM_K,
            gamma: 0.0,
            kt: DEM_K,
        },
        friction: Coulomb {
            mu: 0.0,
            gamma_t: 0.0,
        },
        rolling: RollingResistance { mu_r: 0.0 },
        dt: (tc / 50.0).min(tau / 5.0),
        gravity: DVec3::ZERO,
        v_char: 0.0,
    }
}

/// Write the initial files of `case` under the name of `args`.
pub fn setup(args: &SetupArgs, case: &Case) -> Result<(), DriverError> {
    case.check()?;
    let p = params(case);
    write_coupled_initial::<Bed>(
        args,
        initial_fluid(case)?,
        p.clone(),
        grains(case),
        p,
        dem_params(),
        Vec::new(),
    )
}

/// Run the bed from the files of `args` (no walls: the box is periodic).
pub fn run(args: &sphdem_mpi::driver::RunArgs) -> Result<RunReport, DriverError> {
    run_coupled(args, |_| Vec::new(), sediment::coupling::<BedScene<Drag>>)
}

/// The superficial velocity and the pressure gradient of the fluid at one output.
#[derive(Copy, Clone, Debug)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Superficial velocity along x, Σ V_a ε_a u_a/Σ V_a with V_a = m_a/ρ̂_a (m/s).
    pub u: f64,
    /// −dP/dx, the least-squares slope of the fluid's pressure over x (Pa/m).
    pub gradient: f64,
}

/// The [`Sample`] of output `k` of the fluid's run `out` (rank 0's file: one rank).
pub fn sample_at(out: &str, k: u64, t: f64) -> Result<Sample, DriverError> {
    let path = naming::output_vtu(out, k, 0);
    let vtu = Vtu::read(&path)?;
    let field = |name: &str| {
        vtu.point_array(name)
            .map(|a| a.values.to_f64())
            .ok_or_else(|| DriverError::Usage(format!("{}: no field {name}", path.display())))
    };
    let (v, mass, dens, eps, press) = (
        field("v")?,
        field("mass")?,
        field("dens")?,
        field("porosity")?,
        field("press")?,
    );
    let r = vtu
        .points
        .as_ref()
        .ok_or_else(|| DriverError::Usage(format!("{}: no points", path.display())))?
        .values
        .to_f64();
    let (mut flux, mut volume) = (0.0, 0.0);
    for (a, ((m, rho), e)) in mass.iter().zip(&dens).zip(&eps).enumerate() {
        let vol = m / rho;
        flux += vol * e * v[3 * a];
        volume += vol;
    }
    let (_, slope) = straight_line((0..mass.len()).map(|a| (r[3 * a], press[a])));
    Ok(Sample {
        t,
        u: flux / volume,
        gradient: -slope,
    })
}

/// A bed run, measured.
pub struct Flow {
    /// The [`Sample`] of every output.
    pub samples: Vec<Sample>,
    /// The steady superficial velocity: the mean over the second half of the run.
    pub velocity: f64,
    /// The steady pressure gradient in the fluid: the mean over the second half of the run.
    pub gradient: f64,
    /// The report of the run.
    pub report: RunReport,
}

/// Set up and run `case` in `dir` (files `bed*`, `out*`) and measure the flow.
pub fn flow(case: &Case, dir: &Path) -> Result<Flow, DriverError> {
    let (args, out) = sediment::set_up_in(dir, "bed", |a| setup(a, case))?;
    let report = run(&args)?;
    let times = sediment::output_times(&out)?;
    let samples = times
        .iter()
        .enumerate()
        .map(|(k, &t)| sample_at(&out, k as u64, t))
        .collect::<Result<Vec<_>, _>>()?;
    let tail = &samples[samples.len() / 2..];
    let mean = |f: fn(&Sample) -> f64| tail.iter().map(f).sum::<f64>() / tail.len() as f64;
    Ok(Flow {
        velocity: mean(|s| s.u),
        gradient: mean(|s| s.gradient),
        samples,
        report,
    })
}
