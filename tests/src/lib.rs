//! Shared pieces of the workspace's integration tests (`tests/tests`) and benchmarks
//! (`tests/benches`): a particle lattice and a reproducible uniform stream.

use sphdem_core::particle::Particle;
use sphdem_core::random::unit_deviate;
use sphdem_core::vector::Vector;

/// n^d fluid particles on the lattice of [`Params::periodic_box`](sphdem_core::params::Params::periodic_box), particle i displaced by `jitter(i)`
/// (in units of PSEP) and given the velocity `velocity(r)`.
pub fn lattice<V: Vector>(
    n: usize,
    hfac: f64,
    mut jitter: impl FnMut(usize) -> V,
    mut velocity: impl FnMut(V) -> V,
) -> Vec<Particle<V>> {
    let psep = 1.0 / n as f64;
    let mass = 1000.0 * psep.powi(V::NDIM as i32);
    (0..n.pow(V::NDIM as u32))
        .map(|i| {
            let mut r = V::ZERO;
            let mut rest = i;
            for d in 0..V::NDIM {
                r.set(d, (rest % n) as f64 + 0.5);
                rest /= n;
            }
            let r = (r + jitter(i)) * psep;
            Particle::sph(i as u64 + 1, r, velocity(r), 1000.0, mass, hfac * psep)
        })
        .collect()
}

/// A reproducible stream of uniform numbers in [0, 1), different for each `seed`: the
/// [`unit_deviate`]s of the keys seed·2³² + 1, + 2, ...
pub fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut key = seed << 32;
    move || {
        key += 1;
        0.5 * (unit_deviate(key) + 1.0)
    }
}
