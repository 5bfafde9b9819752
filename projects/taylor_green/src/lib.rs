//! # The Taylor–Green vortex
//!
//! A periodic array of decaying vortices in the unit square, the seed's template project. The exact
//! solution of the incompressible Navier–Stokes equations is
//!
//! u = −V cos(2πx) sin(2πy) e^{−8π²νt},  v = V sin(2πx) cos(2πy) e^{−8π²νt},
//! p = −¼ρV²(cos4πx + cos4πy) e^{−16π²νt},
//!
//! so max|v| decays as e^{−8π²νt} (ν = V L/Re). This crate holds the case (scheme, parameters,
//! initial particles, analytic solution); `src/bin` the `setup` and `run` programs.

#[path = "customConstants.rs"]
pub mod custom_constants;

use custom_constants::*;
use sphdem_core::hooks::{CustomOutput, CustomSim};
use sphdem_core::params::Params;
use sphdem_core::prelude::{if_sph, Globals, Particle, ParticleData, Scheme};
use sphdem_core::random::unit_deviate;
use sphdem_core::vector::Vector;

#[cfg(any(
    all(feature = "VISC_MONAGHAN", feature = "VISC_MORRIS"),
    all(feature = "VISC_MONAGHAN", feature = "VISC_CLEARY"),
    all(feature = "VISC_MORRIS", feature = "VISC_CLEARY")
))]
compile_error!("choose one viscosity: VISC_MONAGHAN, VISC_MORRIS or VISC_CLEARY, not several");
#[cfg(not(any(
    feature = "VISC_MONAGHAN",
    feature = "VISC_MORRIS",
    feature = "VISC_CLEARY"
)))]
compile_error!("choose a viscosity: enable VISC_MONAGHAN, VISC_MORRIS or VISC_CLEARY");
#[cfg(any(
    all(feature = "WENDLAND", feature = "QUINTIC"),
    all(feature = "WENDLAND", feature = "HANN"),
    all(feature = "QUINTIC", feature = "HANN")
))]
compile_error!("choose at most one kernel: WENDLAND, QUINTIC or HANN");

/// The compile-time scheme of this project (the #defines of customConstants.h).
pub struct TaylorGreen;

impl Scheme for TaylorGreen {
    type V = Vect;
    #[cfg(feature = "WENDLAND")]
    type Kernel = sphdem_core::kernel::Wendland;
    #[cfg(feature = "QUINTIC")]
    type Kernel = sphdem_core::kernel::Quintic;
    #[cfg(feature = "HANN")]
    type Kernel = sphdem_core::kernel::Hann;
    #[cfg(not(any(feature = "WENDLAND", feature = "QUINTIC", feature = "HANN")))]
    type Kernel = sphdem_core::kernel::CubicSpline;
    #[cfg(feature = "VISC_MONAGHAN")]
    type Viscosity = sphdem_core::sph::viscosity::Monaghan;
    #[cfg(all(feature = "VISC_MORRIS", not(feature = "VISC_MONAGHAN")))]
    type Viscosity = sphdem_core::sph::viscosity::Morris;
    #[cfg(all(
        feature = "VISC_CLEARY",
        not(any(feature = "VISC_MONAGHAN", feature = "VISC_MORRIS"))
    ))]
    type Viscosity = sphdem_core::sph::viscosity::Cleary;
    const ANTICLUMPING: bool = cfg!(not(feature = "NO_ANTICLUMPING"));
    const PARTICLE_SHIFTING: bool = cfg!(feature = "PARTICLE_SHIFTING");
    const VAR_H: bool = cfg!(feature = "VAR_H");
    const TIME_OVERIDE: Option<f64> = if TIME_OVERIDE { Some(START_TIME) } else { None };
    const NSTEP_OVERIDE: Option<u64> = if NSTEP_OVERIDE {
        Some(START_NSTEP)
    } else {
        None
    };
}

/// The values a sweep may change without editing customConstants.rs.
#[derive(Clone, Debug, PartialEq, clap::Args)]
pub struct Case {
    /// Particles along each side (NX = NY)
    #[arg(long, default_value_t = NX)]
    pub nx: usize,
    /// Reynolds number VREF·L/ν
    #[arg(long, default_value_t = REYNOLDS_NUMBER)]
    pub re: f64,
    /// Smoothing length over particle spacing, h = HFAC·PSEP (the seed's listing has 1.5)
    #[arg(long, default_value_t = HFAC)]
    pub hfac: f64,
    /// CFL factor of the timestep
    #[arg(long, default_value_t = CFL)]
    pub cfl: f64,
    /// Random displacement of the initial positions, as a fraction of PSEP
    #[arg(long, default_value_t = 0.0)]
    pub noise: f64,
    /// End time
    #[arg(long, default_value_t = MAXTIME)]
    pub maxtime: f64,
    /// Number of outputs over [0, maxtime]
    #[arg(long, default_value_t = OUTSTEP)]
    pub outstep: u64,
    /// A uniform velocity (U, U) added to the whole flow: the vortices then drift through the
    /// periodic box (Galilean invariance; the exact solution is the translated one)
    #[arg(long, default_value_t = 0.0, value_name = "U")]
    pub advect: f64,
}

impl Default for Case {
    fn default() -> Self {
        Case {
            nx: NX,
            re: REYNOLDS_NUMBER,
            hfac: HFAC,
            cfl: CFL,
            noise: 0.0,
            maxtime: MAXTIME,
            outstep: OUTSTEP,
            advect: 0.0,
        }
    }
}

/// The run-time parameters of a case.
pub fn params(case: &Case) -> Params {
    let pad = |a: [f64; NDIM]| [a[0], a[1], 0.0];
    Params {
        ndim: NDIM,
        rmin: pad(RMIN),
        rmax: pad(RMAX),
        periodic: [PERIODIC[0], PERIODIC[1], false],
        ghost: [GHOST[0], GHOST[1], GHOST[2], GHOST[3], 0, 0],
        dens_drop: pad(DENS_DROP),
        walls: [false; 6],
        gamma: GAMMA,
        prb: prb(),
        refd: REFD,
        dens: DENS,
        spsound: SPSOUND,
        viscosity: viscosity(case.re),
        hfac: case.hfac,
        psep: psep(case.nx),
        cfl: case.cfl,
        shifting: SHIFTING,
        maxtime: case.maxtime,
        damptime: DAMPTIME,
        outstep: case.outstep,
        restart_every_n_steps: RESTART_EVERY_N_STEPS,
    }
}

/// The exact velocity at `r` and time `t` for kinematic viscosity `nu`.
pub fn exact_velocity(r: Vect, t: f64, nu: f64) -> Vect {
    let (x, y) = (2.0 * PI * r.x, 2.0 * PI * r.y);
    let decay = (-8.0 * PI * PI * nu * t).exp();
    Vect::new(-x.cos() * y.sin(), x.sin() * y.cos()) * (VREF * decay)
}

/// The exact pressure at `r` and time `t` for density `rho`.
pub fn exact_pressure(r: Vect, t: f64, nu: f64, rho: f64) -> f64 {
    let decay = (-16.0 * PI * PI * nu * t).exp();
    -0.25 * rho * VREF * VREF * ((4.0 * PI * r.x).cos() + (4.0 * PI * r.y).cos()) * decay
}

/// The decay factor of max|v|: e^{−8π²νt}.
pub fn exact_decay(t: f64, nu: f64) -> f64 {
    (-8.0 * PI * PI * nu * t).exp()
}

/// The initial particles: a regular NX×NY lattice with the exact velocity (seed section 3.2.1),
/// optionally displaced by up to `noise`·PSEP in each direction and moving with (U, U) = `advect`.
pub fn initial_particles(case: &Case) -> Vec<Particle<Vect>> {
    let p = params(case);
    let dx = p.psep;
    let nu = p.viscosity;
    let mut ps = Vec::with_capacity(case.nx * case.nx);
    for i in 0..case.nx {
        for j in 0..case.nx {
            let tag = ps.len() as u64 + 1;
            let mut r = Vect::new(
                (i as f64 + 0.5) * dx + RMIN[0],
                (j as f64 + 0.5) * dx + RMIN[1],
            );
            if case.noise > 0.0 {
                r +=
                    Vect::new(unit_deviate(2 * tag), unit_deviate(2 * tag + 1)) * (case.noise * dx);
                r = Vect::new(r.x.rem_euclid(1.0), r.y.rem_euclid(1.0));
            }
            let v = exact_velocity(r, 0.0, nu) + Vect::splat(case.advect);
            ps.push(Particle::sph(
                tag,
                r,
                v,
                DENS,
                dx * dx * DENS,
                case.hfac * dx,
            ));
        }
    }
    ps
}

/// The project's hooks: the exact pressure is written into `colour` at every output.
pub struct Hooks {
    /// Kinematic viscosity of the run.
    pub nu: f64,
}

impl Hooks {
    /// The hooks of a run with parameters `params`.
    pub fn new(params: &Params) -> Self {
        Hooks {
            nu: params.viscosity,
        }
    }
}

impl CustomSim<Vect> for Hooks {
    const BEFORE_END: bool = false;
    const AFTER_END: bool = false;
}

impl CustomOutput<Vect> for Hooks {
    fn calc_output(&mut self, data: &mut ParticleData<Vect>) {
        let nu = self.nu;
        data.traverse(
            move |p: &mut Particle<Vect>, g: &Globals| {
                p.colour = exact_pressure(p.r, g.time, nu, DENS);
            },
            if_sph,
        );
    }
}

/// max|v| over the fluid particles.
pub fn max_speed<V: Vector>(ps: &[Particle<V>]) -> f64 {
    ps.iter().map(|p| p.v.norm()).fold(0.0, f64::max)
}

/// The decay of a run, sampled at evenly spaced times (in memory, no files).
#[derive(Clone, Debug, Default)]
pub struct Decay {
    /// Sample times.
    pub time: Vec<f64>,
    /// max|v| over the particles at each sample.
    pub max_v: Vec<f64>,
    /// Kinetic energy at each sample.
    pub kinetic_energy: Vec<f64>,
    /// The exact decay e^{−8π²νt} at each sample.
    pub exact: Vec<f64>,
    /// Steps taken.
    pub steps: u64,
    /// Number of particles.
    pub particles: usize,
    /// Wall-clock seconds spent stepping.
    pub step_seconds: f64,
}

impl Decay {
    /// Relative error of max|v| at sample i against max|v|(0)·e^{−8π²νt}.
    pub fn max_v_error(&self, i: usize) -> f64 {
        self.max_v[i] / (self.max_v[0] * self.exact[i]) - 1.0
    }

    /// Relative error of the kinetic energy at sample i against KE(0)·e^{−16π²νt}.
    pub fn energy_error(&self, i: usize) -> f64 {
        self.kinetic_energy[i] / (self.kinetic_energy[0] * self.exact[i] * self.exact[i]) - 1.0
    }

    /// Relative error of max|v| at the last sample.
    pub fn final_error(&self) -> f64 {
        self.max_v_error(self.time.len() - 1)
    }

    /// Particle-steps per second of the stepping.
    pub fn throughput(&self) -> f64 {
        self.steps as f64 * self.particles as f64 / self.step_seconds.max(1e-12)
    }
}

/// Run `case` in memory with this project's scheme [`TaylorGreen`]: [`decay_with`].
pub fn decay(case: &Case, samples: usize) -> Result<Decay, sphdem_core::error::SimError> {
    decay_with::<TaylorGreen>(case, samples)
}

/// Run `case` in memory with scheme `S` (this project's 2D vortex): [`decay_of`].
pub fn decay_with<S: Scheme<V = Vect>>(
    case: &Case,
    samples: usize,
) -> Result<Decay, sphdem_core::error::SimError> {
    decay_of::<S>(case, initial_particles(case), params(case), samples)
}

/// The 2D vortex extruded along z in the unit cube, NX³ particles, run in memory with this
/// project's kernel and options in three dimensions ([`TaylorGreen3d`]): the flow does not vary
/// along z, so it is the same exact solution of the 3D equations and max|v| decays as
/// e^{−8π²νt}. It measures the 3D fluid's memory and speed (`sphdem bench taylor_green --dim 3`).
pub fn decay_3d(case: &Case, samples: usize) -> Result<Decay, sphdem_core::error::SimError> {
    let mut p = params(case);
    p.ndim = 3;
    p.rmax[2] = RMAX[0] - RMIN[0];
    p.periodic[2] = true;
    let dx = p.psep;
    let plane = initial_particles(case);
    let mut ps = Vec::with_capacity(plane.len() * case.nx);
    for k in 0..case.nx {
        let z = (k as f64 + 0.5) * dx;
        ps.extend(plane.iter().map(|q| {
            Particle::sph(
                (k * plane.len()) as u64 + q.tag,
                glam::DVec3::new(q.r.x, q.r.y, z),
                glam::DVec3::new(q.v.x, q.v.y, 0.0),
                DENS,
                dx * dx * dx * DENS,
                q.h,
            )
        }));
    }
    decay_of::<TaylorGreen3d>(case, ps, p, samples)
}

/// This project's scheme in three dimensions: the same kernel, viscosity and options.
pub struct TaylorGreen3d;

impl Scheme for TaylorGreen3d {
    type V = glam::DVec3;
    type Kernel = <TaylorGreen as Scheme>::Kernel;
    type Viscosity = <TaylorGreen as Scheme>::Viscosity;
    const ANTICLUMPING: bool = TaylorGreen::ANTICLUMPING;
    const PARTICLE_SHIFTING: bool = TaylorGreen::PARTICLE_SHIFTING;
    const VAR_H: bool = TaylorGreen::VAR_H;
}

/// Run `particles` with `params` in memory with scheme `S` up to `case.maxtime`, sampling
/// `samples` times after t = 0. A run that needs 100 times the steps its first timestep implies
/// is stopped as a blow-up.
pub fn decay_of<S: Scheme>(
    case: &Case,
    particles: Vec<Particle<S::V>>,
    p: Params,
    samples: usize,
) -> Result<Decay, sphdem_core::error::SimError> {
    use sphdem_core::diagnostics::summarise;
    use sphdem_core::prelude::{NoHooks, SerialHalo, Simulation};
    let nu = p.viscosity;
    let halo = SerialHalo::new(p.boundaries::<S::V>());
    let mut sim = Simulation::<S>::new(particles, p, Globals::default(), Box::new(halo))?;
    let mut out = Decay {
        particles: sim.data.locals().len(),
        ..Default::default()
    };
    let record = |sim: &Simulation<S>, out: &mut Decay| {
        let s = summarise(&sim.data);
        let t = sim.globals().time;
        out.time.push(t);
        out.max_v.push(s.max_v);
        out.kinetic_energy.push(s.kinetic_energy);
        out.exact.push(exact_decay(t, nu));
    };
    record(&sim, &mut out);
    sim.step(&mut NoHooks)?;
    // a run whose timestep collapses (the acceleration limit of an unstable run) would never end
    let max_steps = 100 * (case.maxtime / sim.globals().dt).ceil() as u64;
    for k in 1..=samples {
        let t_sample = case.maxtime * k as f64 / samples as f64;
        while sim.globals().time < t_sample * (1.0 - 1e-12) {
            sim.step(&mut NoHooks)?;
            if sim.globals().step > max_steps {
                return Err(sphdem_core::error::SimError::BlowUp {
                    step: sim.globals().step,
                    time: sim.globals().time,
                    tag: 0,
                    what: format!(
                        "(any): the timestep collapsed to {:.3e}, 100 times more steps than at the start",
                        sim.globals().dt
                    ),
                });
            }
        }
        record(&sim, &mut out);
    }
    out.steps = sim.globals().step;
    out.step_seconds = sim.globals().timers.step;
    Ok(out)
}
