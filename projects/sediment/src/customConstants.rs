//! customConstants for one grain settling in a column of fluid (Robinson et al. 2014, section
//! 4.1; `coupling-and-dem.md` §2): the seed's constants, one per line. `./setup NAME --nx N
//! --fluid F --maxtime T --outstep K` overrides the run-time ones.

#![allow(dead_code)]

use glam::DVec3;

pub const PI: f64 = std::f64::consts::PI; // π
pub const L: f64 = 4e-3; // the column is L × L × 2L, periodic in x and y
pub const RMIN: [f64; 3] = [0.0, 0.0, 0.0]; // lower corner (the no-slip floor z = 0)
pub const RMAX: [f64; 3] = [L, L, 2.0 * L]; // upper corner
pub const PERIODIC: [bool; 3] = [true, true, false]; // periodic in x and y
pub const GHOST: [u8; 6] = [0, 0, 0, 0, 2, 0]; // no-slip mirror floor for the fluid, open top
pub const DEPTH: f64 = 1.5 * L; // the water column is 1.5 L deep
pub const NX: usize = 10; // fluid particles across L (PSEP = L/NX)
pub const HFAC: f64 = 1.5; // h = HFAC·PSEP
pub const GAMMA: f64 = 7.0; // Tait exponent
pub const GRAVITY: DVec3 = DVec3::new(0.0, 0.0, -9.81); // g, on fluid and grains
pub const CSFAC: f64 = 10.0; // sound speed over VMAX = 2 √(2 g 2L), the fastest the fluid can move
pub const CFL: f64 = 0.6; // CFL factor
pub const DEM_RADIUS: f64 = 50e-6; // grain radius (d = 100 µm)
pub const DEM_DENS: f64 = 2500.0; // grain density
pub const DEM_VOL: f64 = 4.0 / 3.0 * PI * DEM_RADIUS * DEM_RADIUS * DEM_RADIUS; // grain volume
pub const DEM_MIN_REDUCED_MASS: f64 = 0.5 * DEM_DENS * DEM_VOL; // m* of two grains
pub const DEM_K: f64 = 1e-3; // the paper's soft spring (t_c = 2.5 ms)
pub const DEMGAMMA: f64 = 0.0; // no dashpot
pub const START_HEIGHT: f64 = L; // the grain starts on the column's axis at z = L
pub const POROSITY_FLOOR: f64 = 0.37; // ε ≥ 0.37
pub const COUPLING_RADIUS_OVER_H: f64 = 2.0; // LIQ_DEM_COUPLING_RADIUS = 2 h (the paper's 2 h_c)
pub const RELEASE_TIME: f64 = 0.01; // the fluid settles (DAMPTIME) before the grain is released
pub const RELAXATION_TIMES: f64 = 8.0; // the run goes on 8 τ_p after the release (v within 0.03 % of v_t)
pub const OUTSTEP: u64 = 40; // outputs over [0, MAXTIME]
pub const RESTART_EVERY_N_STEPS: u64 = 10; // a restart every 10 outputs
