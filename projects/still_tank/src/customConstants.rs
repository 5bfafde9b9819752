//! customConstants for the still tank: water at rest under gravity in a 2D tank whose floor and
//! sides are dummy wall particles (issue 13). `./setup NAME --nx N` sets the particles over the
//! depth; the kernel and the viscosity are the cargo features of Cargo.toml.

#![allow(dead_code)]

use sphdem_core::sph::eos::prb_for_sound_speed;

pub type Vect = glam::DVec2; // #define _2D_, NDIM 2: the vector type
pub const NDIM: usize = 2; // number of spatial dimensions
pub const G: f64 = 9.81; // gravity (m/s², along −y)
pub const DEPTH: f64 = 1.0; // water depth H (m)
pub const TANK_WIDTH: f64 = 2.0; // tank width (m)
pub const TANK_HEIGHT: f64 = 1.5; // height of the side walls (m); the top is open
pub const DENS: f64 = 1000.0; // water density (kg/m³)
pub const REFD: f64 = 1000.0; // reference density of the EOS
pub const GAMMA: f64 = 7.0; // EOS exponent
pub const CSFAC: f64 = 10.0; // speed of sound over √(gH)
pub const ALPHA: f64 = 0.1; // Monaghan's α: VISCOSITY = α c h / K_M
pub const HFAC: f64 = 2.0; // h = HFAC * PSEP (at 1.5 the compressed square lattice is shear-unstable: README)
pub const BFAC: f64 = 1.0; // wall particle spacing over PSEP
pub const CFL: f64 = 0.6; // CFL factor of the timestep
pub const NX: usize = 40; // particles over the depth (PSEP = DEPTH / NX)
pub const MAXTIME_SCALED: f64 = 40.0; // end time in units of √(H/g)
pub const DAMPTIME: f64 = 1.0; // velocities damped by 0.98 a step while t < DAMPTIME (start-up)
pub const OUTSTEP: u64 = 100; // number of outputs over [0, MAXTIME]
pub const RESTART_EVERY_N_STEPS: u64 = 10; // a restart file every 10 outputs

/// SPSOUND = CSFAC √(g H): the speed of sound.
pub fn spsound() -> f64 {
    CSFAC * (G * DEPTH).sqrt()
}

/// MAXTIME = MAXTIME_SCALED √(H/g): the end time.
pub fn maxtime() -> f64 {
    MAXTIME_SCALED * (DEPTH / G).sqrt()
}

/// PRB = (REFD/DENS)^(GAMMA−1) SPSOUND² REFD / GAMMA: the EOS constant giving sound speed SPSOUND.
pub fn prb() -> f64 {
    prb_for_sound_speed(spsound(), REFD, DENS, GAMMA)
}

/// PSEP = DEPTH / NX: particle spacing.
pub fn psep(nx: usize) -> f64 {
    DEPTH / nx as f64
}
