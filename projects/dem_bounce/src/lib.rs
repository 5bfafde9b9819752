//! # A bouncing sphere
//!
//! A glass sphere (d = 1 mm, ρ = 2500 kg/m³) falls from a gap h0 = 10 d onto a floor plane under
//! g = 9.81 m/s², with the linear spring–dashpot of contact time t_c = 1e-4 s and restitution e.
//! Each bounce returns it with e times its impact speed, so the n-th apex of the gap below it is
//! h_n = e^(2n) h0 (coupling-and-dem.md §3.2). This crate holds the case; `src/bin` the `setup`
//! and `run` programs; [`validate`] runs it and compares the apexes.

#[path = "customConstants.rs"]
pub mod custom_constants;

use custom_constants::*;
use glam::DVec3;
use sphdem_core::dem::contact::{Coulomb, Linear, RollingResistance};
use sphdem_core::dem::params::DemParams;
use sphdem_core::dem::particle::DemParticle;
use sphdem_core::dem::restitution::spring_dashpot;
use sphdem_core::dem::scheme::DemScheme;
use sphdem_core::dem::simulation::{DemHooks, Grains};
use sphdem_core::dem::wall::Wall;
use sphdem_core::params::Params;

/// The compile-time scheme: the linear spring–dashpot (`LINEAR`), no friction.
pub struct Bounce;

impl DemScheme for Bounce {
    type Law = Linear;
}

/// The run-time choices of `setup`.
#[derive(clap::Args, Clone, Debug)]
pub struct Case {
    /// Coefficient of restitution e
    #[arg(long, default_value_t = RESTITUTION)]
    pub restitution: f64,
    /// End time (s)
    #[arg(long, default_value_t = MAXTIME)]
    pub maxtime: f64,
    /// Number of outputs over [0, maxtime]
    #[arg(long, default_value_t = OUTSTEP)]
    pub outstep: u64,
}

impl Default for Case {
    fn default() -> Self {
        Case {
            restitution: RESTITUTION,
            maxtime: MAXTIME,
            outstep: OUTSTEP,
        }
    }
}

/// The sphere at its drop height.
pub fn grains() -> Vec<DemParticle> {
    let r = DVec3::new(0.0, 0.0, DEM_RADIUS + DROP_HEIGHT);
    vec![DemParticle::sphere(1, r, DVec3::ZERO, DEM_RADIUS, DEM_DENS)]
}

/// The floor.
pub fn walls() -> Vec<Wall> {
    vec![Wall::plane(DVec3::ZERO, DVec3::Z)]
}

/// The box and output schedule.
pub fn params(case: &Case) -> Params {
    let mut p = Params::periodic_box(3, 10, 1.0);
    p.rmin = RMIN;
    p.rmax = RMAX;
    p.periodic = [false; 3];
    p.maxtime = case.maxtime;
    p.outstep = case.outstep;
    p.restart_every_n_steps = RESTART_EVERY_N_STEPS;
    p
}

/// The DEM constants: k and γ from (t_c, e) for m* = m (coupling-and-dem.md §3.1).
pub fn dem_params(case: &Case) -> DemParams<Linear> {
    let (k, gamma) = spring_dashpot(CONTACT_TIME, case.restitution, DEM_MIN_REDUCED_MASS);
    DemParams {
        law: Linear {
            k,
            gamma,
            kt: 2.0 / 7.0 * k,
        },
        friction: Coulomb {
            mu: 0.0,
            gamma_t: 0.0,
        },
        rolling: RollingResistance { mu_r: 0.0 },
        dt: DT_OVER_TC * CONTACT_TIME,
        gravity: GRAVITY,
        v_char: 1.0,
    }
}

/// Records the apexes: the gap below the sphere wherever its vertical velocity turns from up to
/// down, interpolated to the top of the parabola of the step.
#[derive(Clone, Debug, Default)]
pub struct Apexes {
    /// (time, gap) of each apex.
    pub apexes: Vec<(f64, f64)>,
    last_vz: f64,
}

impl DemHooks for Apexes {
    const AFTER_FORCES: bool = false;
    fn after_step(&mut self, grains: Grains<'_>) {
        let p = grains.motion[0];
        if self.last_vz > 0.0 && p.v.z <= 0.0 {
            // the apex lies where v_z = 0: a step back by v_z/g, the parabola's top above it
            let g = -GRAVITY.z;
            let back = p.v.z / g;
            let gap = p.r.z - DEM_RADIUS + p.v.z * back - 0.5 * g * back * back;
            self.apexes.push((grains.globals.time + back, gap));
        }
        self.last_vz = p.v.z;
    }
}

/// The apex heights e^(2n) h0 of the rigid-body solution.
pub fn exact_apex(e: f64, n: usize) -> f64 {
    e.powi(2 * n as i32) * DROP_HEIGHT
}

/// The apexes of the same sphere with gravity acting during each contact too (which the
/// rigid-body e^(2n) h0 ignores: it lowers each rebound by about g t_c): every impact integrated
/// with RK4 at t_c/20 000 on m δ̈ = −k δ − γ δ̇ + m g while δ > 0, from the impact speed
/// √(2 g h) of the previous apex. The first `n` apexes' gaps, fewer if the sphere comes to rest
/// on the floor (does not leave it within 20 t_c) before the n-th.
pub fn reference_apexes(case: &Case, n: usize) -> Vec<f64> {
    let p = dem_params(case);
    let (k, gamma, m, g) = (p.law.k, p.law.gamma, DEM_MIN_REDUCED_MASS, -GRAVITY.z);
    let accel = |d: f64, ddot: f64| -(k * d + gamma * ddot) / m + g;
    let dt = CONTACT_TIME / 20_000.0;
    let mut h = DROP_HEIGHT;
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        // δ = overlap, δ̇ > 0 while approaching
        let (mut d, mut v) = (0.0, (2.0 * g * h).sqrt());
        let mut left = false;
        for _ in 0..400_000 {
            let k1 = (v, accel(d, v));
            let k2 = (
                v + 0.5 * dt * k1.1,
                accel(d + 0.5 * dt * k1.0, v + 0.5 * dt * k1.1),
            );
            let k3 = (
                v + 0.5 * dt * k2.1,
                accel(d + 0.5 * dt * k2.0, v + 0.5 * dt * k2.1),
            );
            let k4 = (v + dt * k3.1, accel(d + dt * k3.0, v + dt * k3.1));
            let (d1, v1) = (
                d + dt / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0),
                v + dt / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1),
            );
            if d1 <= 0.0 {
                // back to the surface: interpolate the exit speed
                let f = d / (d - d1);
                v += f * (v1 - v);
                left = true;
                break;
            }
            (d, v) = (d1, v1);
        }
        if !left {
            break;
        }
        h = v * v / (2.0 * g);
        out.push(h);
    }
    out
}
