//! customConstants for the settling bed: the seed's DEM constants (section 6.2.1), one per line.
//! `./setup NAME --maxtime T --outstep N --layers K` overrides the defaults.

#![allow(dead_code)]

use glam::DVec3;

pub const PI: f64 = std::f64::consts::PI; // π
pub const DEM_RADIUS: f64 = 0.5e-3; // grain radius (d = 1 mm)
pub const DEM_VOL: f64 = 4.0 / 3.0 * PI * DEM_RADIUS * DEM_RADIUS * DEM_RADIUS; // grain volume
pub const DEM_DENS: f64 = 2500.0; // grain density
pub const DEM_MASS: f64 = DEM_VOL * DEM_DENS; // grain mass
pub const DEM_MIN_REDUCED_MASS: f64 = 0.5 * DEM_MASS; // m* of two equal grains
pub const DEM_K: f64 = 458.0; // normal stiffness (LIGGGHTS hooke, E = 5 MPa, ν = 0.45, v_char = 2 m/s)
pub const RESTITUTION: f64 = 0.5; // e, sets DEMGAMMA
pub const FRICTION: f64 = 0.5; // Coulomb μ of the tangential spring
pub const YOUNG: f64 = 5.0e6; // Young's modulus (HERTZ)
pub const POISSON: f64 = 0.45; // Poisson ratio (HERTZ)
pub const V_CHAR: f64 = 2.0; // characteristic impact speed (HERTZ time-step check)
pub const DEM_DT: f64 = 5e-6; // the DEM time step (about t_c/24, as the LIGGGHTS comparison)
pub const GRAVITY: DVec3 = DVec3::new(0.0, 0.0, -9.81); // g
pub const L: f64 = 0.03; // periodic box width in x and y
pub const COLUMNS: usize = 28; // lattice columns per horizontal axis (spacing L/28 = 1.07 mm)
pub const LAYER_SPACING: f64 = 1.1e-3; // vertical lattice spacing
pub const LAYERS: usize = 36; // layers (28 × 28 × 36 = 28 224 grains)
pub const Z0: f64 = 0.001; // bottom of the lattice
pub const RMIN: [f64; 3] = [0.0, 0.0, 0.0]; // lower corner (the floor z = 0)
pub const RMAX: [f64; 3] = [L, L, 0.05]; // upper corner
pub const PERIODIC: [bool; 3] = [true, true, false]; // periodic in x and y
pub const MAXTIME: f64 = 0.02; // 4 000 steps; --maxtime 0.3 lets the bed settle
pub const OUTSTEP: u64 = 4; // outputs over [0, MAXTIME]
pub const RESTART_EVERY_N_STEPS: u64 = 1; // a restart at every output
