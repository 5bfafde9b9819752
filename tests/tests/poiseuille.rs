//! Start-up of plane Poiseuille flow between no-slip mirror walls (GHOST = 2), driven by a body
//! force added in `CustomSim::before_middle` through `traverse`: the velocity profile follows the
//! analytic series solution. Exercises mirror ghosts, Morris viscosity and the user hooks.

use glam::DVec2;
use sphdem_core::kernel::Wendland;
use sphdem_core::prelude::*;
use sphdem_core::sph::viscosity::Morris;
use sphdem_tests::{lattice, periodic_box};
use std::f64::consts::PI;

struct Channel;
impl Scheme for Channel {
    type V = DVec2;
    type Kernel = Wendland;
    type Viscosity = Morris;
    const ANTICLUMPING: bool = false;
}

const G: f64 = 0.8;
const NU: f64 = 0.1;

/// The body force of the seed's addGravity example, along x.
struct BodyForce;
impl CustomSim<DVec2> for BodyForce {
    fn before_middle(&mut self, data: &mut ParticleData<DVec2>) {
        data.traverse(
            |p: &mut Particle<DVec2>, _g: &Globals| {
                p.ff.x += G;
                p.f.x += G;
            },
            if_sph,
        );
    }
}

/// u(y, t) between walls at y = 0 and 1, at rest at t = 0 (Fourier series, 200 odd terms).
fn exact(y: f64, t: f64) -> f64 {
    let steady = G / (2.0 * NU) * y * (1.0 - y);
    let transient: f64 = (0..200)
        .map(|k| {
            let n = (2 * k + 1) as f64;
            4.0 * G / (NU * (PI * n).powi(3))
                * (n * PI * y).sin()
                * (-(n * PI).powi(2) * NU * t).exp()
        })
        .sum();
    steady - transient
}

#[test]
fn start_up_profile_matches_series_solution() {
    let n = 20;
    let mut params = periodic_box(2, n, 1.5);
    params.periodic = [true, false, false];
    params.ghost = [0, 0, 2, 2, 0, 0];
    params.viscosity = NU;
    params.shifting = 0.0;
    params.rmax = [0.5, 1.0, 0.0];
    let ps: Vec<_> = lattice::<DVec2>(n, 1.5, |_| DVec2::ZERO, |_| DVec2::ZERO)
        .into_iter()
        .filter(|p| p.r.x < 0.5)
        .collect();
    let halo = SerialHalo::new(params.boundaries::<DVec2>());
    let mut sim =
        Simulation::<Channel>::new(ps, params, Globals::default(), Box::new(halo)).unwrap();
    while sim.globals().time < 2.0 {
        sim.step(&mut BodyForce).unwrap();
    }
    let t = sim.globals().time;
    let umax = exact(0.5, t);
    let worst = sim
        .data
        .locals()
        .iter()
        .map(|p| (p.v.x - exact(p.r.y, t)).abs() / umax)
        .fold(0.0, f64::max);
    // most of the way to steady state: u_max = 0.86 of the steady 1.0
    assert!(umax > 0.8 && umax < 0.9, "{umax}");
    assert!(worst < 0.02, "largest error {worst:.4} of u_max");
    // the walls hold the particles: none left the channel
    assert!(sim
        .data
        .locals()
        .iter()
        .all(|p| (0.0..=1.0).contains(&p.r.y)));
}
