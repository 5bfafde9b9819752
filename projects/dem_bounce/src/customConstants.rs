//! customConstants for the bouncing sphere: the seed's DEM constants (section 6.2.1), one per
//! line. `./setup NAME --restitution E --maxtime T --outstep N` overrides the defaults.

#![allow(dead_code)]

use glam::DVec3;

pub const PI: f64 = std::f64::consts::PI; // π
pub const DEM_RADIUS: f64 = 0.5e-3; // radius of the sphere (d = 1 mm)
pub const DEM_VOL: f64 = 4.0 / 3.0 * PI * DEM_RADIUS * DEM_RADIUS * DEM_RADIUS; // its volume
pub const DEM_DENS: f64 = 2500.0; // its density (glass)
pub const DEM_MASS: f64 = DEM_VOL * DEM_DENS; // its mass
pub const DEM_MIN_REDUCED_MASS: f64 = DEM_MASS; // against the floor (infinite mass): m* = m
pub const CONTACT_TIME: f64 = 1e-4; // t_c of the linear spring–dashpot, sets DEM_K
pub const RESTITUTION: f64 = 0.5; // e, sets DEMGAMMA (--restitution)
pub const DROP_HEIGHT: f64 = 10.0 * 2.0 * DEM_RADIUS; // h0: the gap below the sphere at the start
pub const GRAVITY: DVec3 = DVec3::new(0.0, 0.0, -9.81); // g
pub const DT_OVER_TC: f64 = 1.0 / 50.0; // DEM time step as a fraction of t_c
pub const RMIN: [f64; 3] = [-0.002, -0.002, 0.0]; // lower corner of the domain (the floor z = 0)
pub const RMAX: [f64; 3] = [0.002, 0.002, 0.012]; // upper corner
pub const MAXTIME: f64 = 0.15; // end time: more than 5 bounces at e = 0.5
pub const OUTSTEP: u64 = 150; // outputs over [0, MAXTIME]
pub const RESTART_EVERY_N_STEPS: u64 = 50; // a restart every 50 outputs
