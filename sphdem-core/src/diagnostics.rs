//! Global diagnostics written to the Globals file: energy, momentum, extremes, density statistics.

use crate::data::ParticleData;
use crate::particle::Kind;
use crate::vector::Vector;

/// Totals over all ranks for the fluid particles.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Summary {
    /// Kinetic energy Σ ½ m|v|².
    pub kinetic_energy: f64,
    /// Linear momentum Σ m v (3 components, trailing ones zero below 3D).
    pub momentum: [f64; 3],
    /// max |v|.
    pub max_v: f64,
    /// Mean density.
    pub dens_mean: f64,
    /// Variance of the density.
    pub dens_var: f64,
    /// Smallest density.
    pub dens_min: f64,
    /// Largest density.
    pub dens_max: f64,
    /// Number of particles of every kind.
    pub n: u64,
    /// Number of fluid particles.
    pub n_sph: u64,
}

/// Compute the [`Summary`] of the local particles and reduce it over ranks.
pub fn summarise<V: Vector>(data: &ParticleData<V>) -> Summary {
    // sums: ke, mom[3], n_sph, Σρ, Σρ², n ; extremes via min_all
    let mut sums = [0.0f64; 8];
    let mut max_v: f64 = 0.0;
    let mut dmin = f64::INFINITY;
    let mut dmax = f64::NEG_INFINITY;
    for p in data.locals() {
        sums[7] += 1.0;
        if p.iam != Kind::Sph {
            continue;
        }
        let v2 = p.v.norm2();
        sums[0] += 0.5 * p.mass * v2;
        let m = p.v.to_xyz();
        for d in 0..3 {
            sums[1 + d] += p.mass * m[d];
        }
        sums[4] += 1.0;
        sums[5] += p.dens;
        sums[6] += p.dens * p.dens;
        max_v = max_v.max(v2.sqrt());
        dmin = dmin.min(p.dens);
        dmax = dmax.max(p.dens);
    }
    let halo = data.halo();
    halo.sum_all(&mut sums);
    let n_sph = sums[4].max(1.0);
    let mean = sums[5] / n_sph;
    Summary {
        kinetic_energy: sums[0],
        momentum: [sums[1], sums[2], sums[3]],
        max_v: -halo.min_all(-max_v),
        dens_mean: mean,
        dens_var: (sums[6] / n_sph - mean * mean).max(0.0),
        dens_min: halo.min_all(dmin),
        dens_max: -halo.min_all(-dmax),
        n: sums[7] as u64,
        n_sph: sums[4] as u64,
    }
}
