//! customConstants for plane Poiseuille flow: fluid at rest between two no-slip walls at
//! y = RMIN[1] and y = RMAX[1] (mirror ghosts, GHOST = 2), periodic along x, set moving by a
//! uniform body force. `./setup NAME --ny N` overrides NY without editing this file.

#![allow(dead_code)]

use sphdem_core::sph::eos::prb_for_sound_speed;

pub type Vect = glam::DVec2; // #define _2D_, NDIM 2: the vector type
pub const NDIM: usize = 2; // number of spatial dimensions
pub const RMIN: [f64; NDIM] = [0.0, 0.0]; // lower corner of the domain
pub const RMAX: [f64; NDIM] = [0.5, 1.0]; // upper corner: a channel of width 1, periodic length 0.5
pub const PERIODIC: [bool; NDIM] = [true, false]; // periodic along the channel only
pub const GHOST: [u8; 2 * NDIM] = [0, 0, 2, 2]; // no-slip mirror walls at y = 0 and y = 1
pub const DENS_DROP: [f64; NDIM] = [0.0, 0.0]; // no density jump across periodic faces
pub const GAMMA: f64 = 7.0; // EOS exponent
pub const HFAC: f64 = 1.5; // h = HFAC * PSEP
pub const DENS: f64 = 1000.0; // initial density
pub const REFD: f64 = 1000.0; // reference density of the EOS
pub const BODY_FORCE: f64 = 0.8; // acceleration along x driving the flow
pub const VISCOSITY: f64 = 0.1; // kinematic viscosity (steady u_max = BODY_FORCE / (8 VISCOSITY) = 1)
pub const VMAX: f64 = BODY_FORCE / (8.0 * VISCOSITY); // steady centre-line velocity
pub const CSFAC: f64 = 10.0; // speed of sound over VMAX
pub const SPSOUND: f64 = CSFAC * VMAX; // speed of sound
pub const CFL: f64 = 0.6; // CFL factor of the timestep
pub const SHIFTING: f64 = 0.0; // no particle shifting (the lattice stays regular in a shear flow)
pub const MAXTIME: f64 = 2.0; // end time: u_max has reached 0.86 of its steady value
pub const DAMPTIME: f64 = 0.0; // no initial damping
pub const OUTSTEP: u64 = 20; // number of outputs over [0, MAXTIME]
pub const RESTART_EVERY_N_STEPS: u64 = 10; // a restart file every 10 outputs
pub const NY: usize = 20; // particles across the channel

/// PRB = (REFD/DENS)^(GAMMA−1) SPSOUND² REFD / GAMMA: the EOS constant giving sound speed SPSOUND.
pub fn prb() -> f64 {
    prb_for_sound_speed(SPSOUND, REFD, DENS, GAMMA)
}

/// PSEP = (RMAX[1] − RMIN[1]) / NY: particle spacing.
pub fn psep(ny: usize) -> f64 {
    (RMAX[1] - RMIN[1]) / ny as f64
}
