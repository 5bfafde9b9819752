//! customConstants for the Taylor–Green vortex: the seed's listing (section 3.1), one constant
//! per line. `./setup NAME --nx N --re R` overrides NX/NY and REYNOLDS_NUMBER without editing this
//! file; the kernel and viscosity are the cargo features of Cargo.toml (the seed's #defines).

#![allow(dead_code)]

use sphdem_core::sph::eos::prb_for_sound_speed;

pub type Vect = glam::DVec2; // #define _2D_, NDIM 2: the vector type
pub const NDIM: usize = 2; // number of spatial dimensions
pub const PI: f64 = std::f64::consts::PI; // π
pub const RMIN: [f64; NDIM] = [0.0, 0.0]; // lower corner of the domain
pub const RMAX: [f64; NDIM] = [1.0, 1.0]; // upper corner of the domain
pub const TIME_OVERIDE: bool = false; // start from START_TIME instead of the restart's time
pub const START_TIME: f64 = 0.0; // time used if TIME_OVERIDE
pub const NSTEP_OVERIDE: bool = false; // start from START_NSTEP instead of the restart's step
pub const START_NSTEP: u64 = 0; // step number used if NSTEP_OVERIDE
pub const GAMMA: f64 = 7.0; // EOS exponent (the original listed 1.4 but its EOS used 7; GAMMA is honoured)
pub const HFAC: f64 = 2.0; // h = HFAC * PSEP (the seed's 1.5 is 4-7 % off at nx = 50 even with shifting)
pub const PERIODIC: [bool; NDIM] = [true, true]; // periodic in x and y
pub const DENS: f64 = 1000.0; // initial density
pub const REFD: f64 = 1000.0; // reference density of the EOS (REFD < DENS gives a background pressure)
pub const GHOST: [u8; 2 * NDIM] = [0, 0, 0, 0]; // no mirror walls
pub const DENS_DROP: [f64; NDIM] = [0.0, 0.0]; // no density jump across periodic faces
pub const MAXTIME: f64 = 2.0; // end time (the seed's 6; 2 is the validation time of the README)
pub const DAMPTIME: f64 = 0.0; // no initial damping
pub const OUTSTEP: u64 = 100; // number of outputs over [0, MAXTIME]
pub const RESTART_EVERY_N_STEPS: u64 = 10; // a restart file every 10 outputs
pub const NVORT: f64 = 2.0; // vortices per side
pub const REYNOLDS_NUMBER: f64 = 100.0; // Re = VREF L / ν
pub const VREF: f64 = 1.0; // velocity scale
pub const VMAX: f64 = VREF; // largest velocity
pub const CSFAC: f64 = 10.0; // speed of sound over VMAX
pub const SPSOUND: f64 = CSFAC * VMAX; // speed of sound
pub const CFL: f64 = 0.6; // CFL factor of the timestep
pub const SHIFTING: f64 = 0.5; // particle shifting δr = -SHIFTING h² ∇C (feature PARTICLE_SHIFTING)
pub const NX: usize = 50; // particles along x
pub const NY: usize = NX; // particles along y
pub const BFAC: f64 = 1.0; // boundary particle spacing over PSEP (no boundary particles here)

/// VISCOSITY = VREF (RMAX − RMIN) / REYNOLDS_NUMBER: kinematic viscosity.
pub fn viscosity(reynolds: f64) -> f64 {
    VREF * (RMAX[0] - RMIN[0]) / reynolds
}

/// PRB = (REFD/DENS)^(GAMMA−1) SPSOUND² REFD / GAMMA: the EOS constant giving sound speed SPSOUND.
pub fn prb() -> f64 {
    prb_for_sound_speed(SPSOUND, REFD, DENS, GAMMA)
}

/// PSEP = (RMAX − RMIN) / NX: particle spacing.
pub fn psep(nx: usize) -> f64 {
    (RMAX[0] - RMIN[0]) / nx as f64
}
