//! Linear momentum is conserved to round-off in a periodic box: the pressure and viscous pair
//! terms are antisymmetric, and the serial halo's periodic ghosts are exact images.

use glam::{DVec2, DVec3};
use sphdem_core::kernel::{CubicSpline, Wendland};
use sphdem_core::prelude::*;
use sphdem_core::sph::eos::prb_for_sound_speed;
use sphdem_core::sph::viscosity::{Monaghan, Morris};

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

fn params(ndim: usize, n: usize) -> Params {
    let psep = 1.0 / n as f64;
    Params {
        ndim,
        rmin: [0.0; 3],
        rmax: [1.0; 3],
        periodic: [true; 3],
        ghost: [0; 6],
        dens_drop: [0.0; 3],
        gamma: 7.0,
        prb: prb_for_sound_speed(10.0, 1000.0, 1000.0, 7.0),
        refd: 1000.0,
        dens: 1000.0,
        spsound: 10.0,
        viscosity: 0.01,
        hfac: 1.5,
        psep,
        cfl: 0.6,
        shifting: 0.0,
        maxtime: 1.0,
        damptime: 0.0,
        outstep: 10,
        restart_every_n_steps: 10,
    }
}

/// A lattice with random velocities (zero mean removed) and jittered positions.
fn particles<V: Vector>(n: usize) -> Vec<Particle<V>> {
    let psep = 1.0 / n as f64;
    let mut s = 7u64;
    let mut rnd = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let total = n.pow(V::NDIM as u32);
    (0..total)
        .map(|i| {
            let mut r = V::ZERO;
            let mut v = V::ZERO;
            let mut rest = i;
            for d in 0..V::NDIM {
                r.set(d, ((rest % n) as f64 + 0.5 + 0.2 * rnd()) * psep);
                v.set(d, 0.5 * rnd());
                rest /= n;
            }
            let mass = 1000.0 * psep.powi(V::NDIM as i32);
            Particle::sph(i as u64, r, v, 1000.0, mass, 1.5 * psep)
        })
        .collect()
}

fn momentum<V: Vector>(ps: &[Particle<V>]) -> V {
    ps.iter().fold(V::ZERO, |m, p| m + p.v * p.mass)
}

fn check<S: Scheme>(n: usize, steps: usize) {
    let params = params(S::V::NDIM, n);
    let ps = particles::<S::V>(n);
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
