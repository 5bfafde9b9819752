//! Linear momentum is conserved to round-off in a periodic box: the pressure and viscous pair
//! terms are antisymmetric, and the serial halo's periodic ghosts are exact images.

use glam::{DVec2, DVec3};
use sphdem_core::kernel::{CubicSpline, Wendland};
use sphdem_core::prelude::*;
use sphdem_core::sph::viscosity::{Monaghan, Morris};
use sphdem_tests::{lattice, uniform};

struct Wendland2d;
impl Scheme for Wendland2d {
    type V = DVec2;
    type Kernel = Wendland;
    type Viscosity = Monaghan;
    const ANTICLUMPING: bool = true;
}

struct Cubic3d;
impl Scheme for Cubic3d {
    type V = DVec3;
    type Kernel = CubicSpline;
    type Viscosity = Morris;
    const ANTICLUMPING: bool = false;
}

/// Reproducible random vectors with components in [−0.5, 0.5) (from [`uniform`]`(seed)`).
fn random_vectors<V: Vector>(seed: u64) -> impl FnMut() -> V {
    let mut rnd = uniform(seed);
    move || {
        let mut v = V::ZERO;
        for d in 0..V::NDIM {
            v.set(d, rnd() - 0.5);
        }
        v
    }
}

/// A jittered lattice with random velocities, in a periodic box without shifting (whose Taylor
/// correction is not momentum conserving).
fn case<V: Vector>(n: usize) -> (Vec<Particle<V>>, Params) {
    let mut jitter = random_vectors::<V>(7);
    let mut velocity = random_vectors::<V>(11);
    let ps = lattice(n, 1.5, |_| jitter() * 0.2, |_| velocity() * 0.5);
    let mut params = Params::periodic_box(V::NDIM, n, 1.5);
    params.shifting = 0.0;
    (ps, params)
}

fn momentum<V: Vector>(ps: &[Particle<V>]) -> V {
    ps.iter().fold(V::ZERO, |m, p| m + p.v * p.mass)
}

fn check<S: Scheme>(n: usize, steps: usize) {
    let (ps, params) = case::<S::V>(n);
    let scale: f64 = ps.iter().map(|p| p.mass * p.v.norm()).sum();
    let m0 = momentum(&ps);
    let halo = SerialHalo::new(params.boundaries::<S::V>());
    let mut sim = Simulation::<S>::new(ps, params, Globals::default(), Box::new(halo)).unwrap();
    for _ in 0..steps {
        sim.step(&mut NoHooks).unwrap();
    }
    let drift = (momentum(sim.data.locals()) - m0).norm() / scale;
    assert!(
        drift < 1e-13,
        "relative momentum drift {drift:e} after {steps} steps"
    );
    assert!(sim.globals().time > 0.0);
}

#[test]
fn momentum_conserved_2d_wendland_monaghan_anticlumping() {
    check::<Wendland2d>(24, 100);
}

#[test]
fn momentum_conserved_3d_cubic_morris() {
    check::<Cubic3d>(8, 40);
}

/// A uniform acceleration added in `after_forces` (between the force sums and the kick) acts on
/// every kick: the momentum grows by M a t exactly as the pair forces cancel.
struct Push(DVec2);
impl CustomSim<DVec2> for Push {
    fn after_forces(&mut self, data: &mut ParticleData<DVec2>) {
        let a = self.0;
        for p in data.locals_mut() {
            p.f += a;
        }
    }
}

#[test]
fn a_body_force_added_after_the_force_sums_acts_on_the_kick() {
    let (ps, params) = case::<DVec2>(24);
    let mass: f64 = ps.iter().map(|p| p.mass).sum();
    let m0 = momentum(&ps);
    let halo = SerialHalo::new(params.boundaries::<DVec2>());
    let mut sim =
        Simulation::<Wendland2d>::new(ps, params, Globals::default(), Box::new(halo)).unwrap();
    let a = DVec2::new(0.3, -0.1);
    let mut hooks = Push(a);
    for _ in 0..50 {
        sim.step(&mut hooks).unwrap();
    }
    // step n kicks by (δ_{n−1} + δ_n)/2 and advances the clock by the same (δ_{n−1}/2 at the
    // start, δ_n/2 at the end): the kicks add up to the time
    let t_kick = sim.globals().time;
    let expected = m0 + a * (mass * t_kick);
    let got = momentum(sim.data.locals());
    assert!(
        (got - expected).length() < 1e-12 * (mass * a.length() * t_kick),
        "{got} vs {expected}"
    );
}
