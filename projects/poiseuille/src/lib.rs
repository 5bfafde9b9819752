//! # Start-up of plane Poiseuille flow
//!
//! Fluid at rest between no-slip walls at y = 0 and y = 1 is set moving along x by a uniform body
//! force g. The incompressible solution (Morris, Fox & Zhu 1997, eq. 21) is the Fourier series
//!
//! u(y, t) = g/(2ν) y(1 − y) − Σ_{n odd} 4g/(ν π³ n³) sin(nπy) e^{−n²π²νt},
//!
//! which tends to the parabola of u_max = g/(8ν). The walls are mirror ghosts (GHOST = 2: the
//! images carry the negated velocity), so this case checks the mirror boundaries, Morris viscosity
//! and a body force added by a `CustomSim` hook through `traverse` (the seed's addGravity).

#[path = "customConstants.rs"]
pub mod custom_constants;

use custom_constants::*;
use sphdem_core::hooks::{CustomOutput, CustomSim};
use sphdem_core::params::Params;
use sphdem_core::prelude::{if_sph, Globals, Particle, ParticleData, Scheme};
use sphdem_core::vector::Vector;
use std::f64::consts::PI;

#[cfg(not(feature = "VISC_MORRIS"))]
compile_error!(
    "this project's viscosity is VISC_MORRIS (the wall shear needs a physical viscosity)"
);

/// The compile-time scheme of this project (the #defines of customConstants.h).
pub struct Channel;

impl Scheme for Channel {
    type V = Vect;
    #[cfg(feature = "WENDLAND")]
    type Kernel = sphdem_core::kernel::Wendland;
    #[cfg(not(feature = "WENDLAND"))]
    type Kernel = sphdem_core::kernel::CubicSpline;
    type Viscosity = sphdem_core::sph::viscosity::Morris;
    const ANTICLUMPING: bool = false;
}

/// The values a sweep may change without editing customConstants.rs.
#[derive(Clone, Debug, PartialEq, clap::Args)]
pub struct Case {
    /// Particles across the channel
    #[arg(long, default_value_t = NY)]
    pub ny: usize,
    /// End time
    #[arg(long, default_value_t = MAXTIME)]
    pub maxtime: f64,
    /// Number of outputs over [0, maxtime]
    #[arg(long, default_value_t = OUTSTEP)]
    pub outstep: u64,
}

impl Default for Case {
    fn default() -> Self {
        Case {
            ny: NY,
            maxtime: MAXTIME,
            outstep: OUTSTEP,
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
        viscosity: VISCOSITY,
        hfac: HFAC,
        psep: psep(case.ny),
        cfl: CFL,
        shifting: SHIFTING,
        maxtime: case.maxtime,
        damptime: DAMPTIME,
        outstep: case.outstep,
        restart_every_n_steps: RESTART_EVERY_N_STEPS,
    }
}

/// u(y, t) between walls at y = 0 and 1 for body force `g` and viscosity `nu`, from rest at t = 0
/// (the series above, 200 odd terms).
pub fn exact_velocity(y: f64, t: f64, g: f64, nu: f64) -> f64 {
    let steady = g / (2.0 * nu) * y * (1.0 - y);
    let transient: f64 = (0..200)
        .map(|k| {
            let n = (2 * k + 1) as f64;
            4.0 * g / (nu * (PI * n).powi(3))
                * (n * PI * y).sin()
                * (-(n * PI).powi(2) * nu * t).exp()
        })
        .sum();
    steady - transient
}

/// The initial particles: fluid at rest on a lattice of spacing PSEP filling the channel.
pub fn initial_particles(case: &Case) -> Vec<Particle<Vect>> {
    let dx = psep(case.ny);
    let nx = ((RMAX[0] - RMIN[0]) / dx).round() as usize;
    let mass = DENS * dx * dx;
    (0..nx * case.ny)
        .map(|k| {
            let (i, j) = (k % nx, k / nx);
            let r = Vect::new(
                RMIN[0] + (i as f64 + 0.5) * dx,
                RMIN[1] + (j as f64 + 0.5) * dx,
            );
            Particle::sph(k as u64 + 1, r, Vect::ZERO, DENS, mass, HFAC * dx)
        })
        .collect()
}

/// The project's hooks: the body force (before the midpoint forces, as the seed's addGravity),
/// and the exact velocity written into `colour` at every output.
#[derive(Clone, Debug)]
pub struct Hooks {
    /// Acceleration along x.
    pub body_force: f64,
    /// Kinematic viscosity of the run.
    pub nu: f64,
}

impl Hooks {
    /// The hooks of a run with parameters `params`.
    pub fn new(params: &Params) -> Self {
        Hooks {
            body_force: BODY_FORCE,
            nu: params.viscosity,
        }
    }
}

impl<V: Vector> CustomSim<V> for Hooks {
    const BEFORE_END: bool = false;
    const AFTER_END: bool = false;
    fn before_middle(&mut self, data: &mut ParticleData<V>) {
        let g = self.body_force;
        data.traverse(
            move |p: &mut Particle<V>, _: &Globals| {
                p.ff.set(0, p.ff.get(0) + g);
                p.f.set(0, p.f.get(0) + g);
            },
            if_sph,
        );
    }
}

impl<V: Vector> CustomOutput<V> for Hooks {
    fn calc_output(&mut self, data: &mut ParticleData<V>) {
        let (g, nu) = (self.body_force, self.nu);
        data.traverse(
            move |p: &mut Particle<V>, globals: &Globals| {
                p.colour = exact_velocity(p.r.get(1), globals.time, g, nu);
            },
            if_sph,
        );
    }
}
