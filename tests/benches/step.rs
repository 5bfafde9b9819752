//! Criterion benchmarks: neighbour search (a full rebuild: sort, ghosts, Verlet lists) and one
//! full step, in 2D (Wendland, Monaghan) and 3D (cubic spline, Morris), reported in particles
//! per second (criterion's "elements").

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use glam::{DVec2, DVec3};
use sphdem_core::kernel::{CubicSpline, Wendland};
use sphdem_core::prelude::*;
use sphdem_core::sph::viscosity::{Monaghan, Morris};
use sphdem_tests::lattice;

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
    let tau = 2.0 * std::f64::consts::PI;
    let y = 1 % V::NDIM;
    let ps = lattice(
        n,
        hfac,
        |_| V::ZERO,
        |r| {
            let mut v = V::ZERO;
            v.set(0, -(tau * r.get(0)).cos() * (tau * r.get(y)).sin());
            v.set(y, (tau * r.get(0)).sin() * (tau * r.get(y)).cos());
            v
        },
    );
    (ps, Params::periodic_box(V::NDIM, n, hfac))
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
