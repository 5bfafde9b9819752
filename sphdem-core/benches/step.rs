//! Criterion benchmarks: neighbour search (a full rebuild: sort, ghosts, Verlet lists) and one
//! full step, in 2D (Wendland, Monaghan) and 3D (cubic spline, Morris), reported in particles
//! per second (criterion's "elements").

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use glam::{DVec2, DVec3};
use sphdem_core::kernel::{CubicSpline, Wendland};
use sphdem_core::prelude::*;
use sphdem_core::sph::eos::prb_for_sound_speed;
use sphdem_core::sph::viscosity::{Monaghan, Morris};

struct Bench2d;
impl Scheme for Bench2d {
    type V = DVec2;
    type Kernel = Wendland;
    type Viscosity = Monaghan;
    const ANTICLUMPING: bool = false;
    const PARTICLE_SHIFTING: bool = true;
}

struct Bench3d;
impl Scheme for Bench3d {
    type V = DVec3;
    type Kernel = CubicSpline;
    type Viscosity = Morris;
    const ANTICLUMPING: bool = false;
}

/// A periodic unit box with n particles per side moving in a Taylor–Green-like field.
fn case<V: Vector>(n: usize, hfac: f64) -> (Vec<Particle<V>>, Params) {
    let psep = 1.0 / n as f64;
    let params = Params {
        ndim: V::NDIM,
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
        hfac,
        psep,
        cfl: 0.6,
        shifting: 0.5,
        maxtime: 1.0,
        damptime: 0.0,
        outstep: 10,
        restart_every_n_steps: 10,
    };
    let total = n.pow(V::NDIM as u32);
    let tau = 2.0 * std::f64::consts::PI;
    let ps = (0..total)
        .map(|i| {
            let mut r = V::ZERO;
            let mut rest = i;
            for d in 0..V::NDIM {
                r.set(d, ((rest % n) as f64 + 0.5) * psep);
                rest /= n;
            }
            let mut v = V::ZERO;
            v.set(
                0,
                -(tau * r.get(0)).cos() * (tau * r.get(1 % V::NDIM)).sin(),
            );
            v.set(
                1 % V::NDIM,
                (tau * r.get(0)).sin() * (tau * r.get(1 % V::NDIM)).cos(),
            );
            let mass = 1000.0 * psep.powi(V::NDIM as i32);
            Particle::sph(i as u64 + 1, r, v, 1000.0, mass, hfac * psep)
        })
        .collect();
    (ps, params)
}

fn bench_scheme<S: Scheme>(c: &mut Criterion, name: &str, sizes: &[usize], hfac: f64) {
    let mut group = c.benchmark_group(name);
    group.sample_size(10);
    for &n in sizes {
        let (ps, params) = case::<S::V>(n, hfac);
        let count = ps.len() as u64;
        group.throughput(Throughput::Elements(count));
        let halo = SerialHalo::new(params.boundaries::<S::V>());
        let mut sim = Simulation::<S>::new(ps, params, Globals::default(), Box::new(halo)).unwrap();
        sim.step(&mut NoHooks).unwrap();
        group.bench_with_input(BenchmarkId::new("neighbour_search", count), &n, |b, _| {
            b.iter(|| sim.data.rebuild().unwrap())
        });
        group.bench_with_input(BenchmarkId::new("step", count), &n, |b, _| {
            b.iter(|| sim.step(&mut NoHooks).unwrap())
        });
    }
    group.finish();
}

fn benches(c: &mut Criterion) {
    bench_scheme::<Bench2d>(c, "2d_wendland_monaghan_shifting", &[50, 100], 2.0);
    bench_scheme::<Bench3d>(c, "3d_cubic_morris", &[16, 24], 1.5);
}

criterion_group!(all, benches);
criterion_main!(all);
