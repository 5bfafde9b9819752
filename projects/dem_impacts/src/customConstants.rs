//! customConstants for the impact tests: the seed's DEM constants (section 6.2.1), one per line.
//! `./setup NAME --restitution E --friction MU` overrides the defaults.

#![allow(dead_code)]

pub const PI: f64 = std::f64::consts::PI; // π
pub const DEM_RADIUS: f64 = 0.5e-3; // sphere radius (d = 1 mm)
pub const DEM_DENS: f64 = 2500.0; // sphere density
pub const DEM_MASS: f64 = 4.0 / 3.0 * PI * DEM_RADIUS * DEM_RADIUS * DEM_RADIUS * DEM_DENS; // m
pub const CONTACT_TIME: f64 = 1e-4; // t_c of the wall impacts (m* = m); sets DEM_K
pub const RESTITUTION: f64 = 1.0; // e of the wall impacts, sets DEMGAMMA (1: elastic, as Chung & Ooi test 4)
pub const FRICTION: f64 = 0.3; // Coulomb μ
pub const KT_OVER_KN: f64 = 2.0 / 7.0; // tangential spring stiffness over the normal one
pub const SPEED: f64 = 0.4; // impact speed (m/s)
pub const ANGLES: usize = 18; // oblique impacts at 2.5°, 7.5°, ..., 87.5° from the normal
pub const SPACING: f64 = 4.0 * DEM_RADIUS; // x spacing of the oblique impacts (no two meet)
pub const DT_OVER_TC: f64 = 1.0 / 50.0; // DEM time step as a fraction of t_c
pub const MAXTIME: f64 = 1e-3; // long enough for every impact to end
pub const OUTSTEP: u64 = 10; // outputs over [0, MAXTIME]
