//! Start-up of plane Poiseuille flow between no-slip mirror walls (GHOST = 2) in 2D and 3D,
//! driven by a body force added in `CustomSim::before_middle` through `traverse`: the velocity
//! profile follows the analytic series solution. Exercises mirror ghosts (with periodic images
//! at the edges), Morris viscosity and the user hooks.

use glam::{DVec2, DVec3};
use sphdem_core::kernel::Wendland;
use sphdem_core::prelude::*;
use sphdem_core::sph::viscosity::Morris;
use sphdem_tests::{lattice, periodic_box};
use std::f64::consts::PI;

struct Channel2d;
impl Scheme for Channel2d {
    type V = DVec2;
    type Kernel = Wendland;
    type Viscosity = Morris;
    const ANTICLUMPING: bool = false;
}

struct Channel3d;
impl Scheme for Channel3d {
    type V = DVec3;
    type Kernel = Wendland;
    type Viscosity = Morris;
    const ANTICLUMPING: bool = false;
}

const G: f64 = 0.8;
const NU: f64 = 0.1;

/// The body force of the seed's addGravity example, along x.
struct BodyForce;
impl<V: Vector> CustomSim<V> for BodyForce {
    fn before_middle(&mut self, data: &mut ParticleData<V>) {
        data.traverse(
            |p: &mut Particle<V>, _g: &Globals| {
                p.ff.set(0, p.ff.get(0) + G);
                p.f.set(0, p.f.get(0) + G);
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

/// `n` particles across the channel, periodic along the other axes with length `width`;
/// returns the largest error of u against the series at t = 2, relative to u_max.
fn run<S: Scheme>(n: usize, width: f64) -> f64 {
    let nd = S::V::NDIM;
    let mut params = periodic_box(nd, n, 1.5);
    params.periodic = [true, false, nd == 3];
    params.ghost = [0, 0, 2, 2, 0, 0];
    params.viscosity = NU;
    params.shifting = 0.0;
    params.rmax = [width, 1.0, if nd == 3 { width } else { 0.0 }];
    let ps: Vec<_> = lattice::<S::V>(n, 1.5, |_| S::V::ZERO, |_| S::V::ZERO)
        .into_iter()
        .filter(|p| p.r.get(0) < width && (nd < 3 || p.r.get(2) < width))
        .collect();
    let halo = SerialHalo::new(params.boundaries::<S::V>());
    let mut sim = Simulation::<S>::new(ps, params, Globals::default(), Box::new(halo)).unwrap();
    while sim.globals().time < 2.0 {
        sim.step(&mut BodyForce).unwrap();
    }
    let t = sim.globals().time;
    // the walls hold the particles: none left the channel
    assert!(sim
        .data
        .locals()
        .iter()
        .all(|p| (0.0..=1.0).contains(&p.r.get(1))));
    let umax = exact(0.5, t);
    // most of the way to steady state: u_max = 0.86 of the steady 1.0
    assert!(umax > 0.8 && umax < 0.9, "{umax}");
    sim.data
        .locals()
        .iter()
        .map(|p| (p.v.get(0) - exact(p.r.get(1), t)).abs() / umax)
        .fold(0.0, f64::max)
}

#[test]
fn start_up_profile_matches_series_solution_2d() {
    let worst = run::<Channel2d>(20, 0.5);
    assert!(
        worst < 0.02,
        "largest error {worst:.4} of u_max (measured 1.3 %)"
    );
}

#[test]
fn start_up_profile_matches_series_solution_3d() {
    let worst = run::<Channel3d>(16, 0.25);
    assert!(
        worst < 0.02,
        "largest error {worst:.4} of u_max (measured 1.1 %)"
    );
}
