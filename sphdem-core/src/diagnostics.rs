//! Global diagnostics written to the Globals file: energy, momentum, extremes, density statistics;
//! and the least-squares straight line the measurements fit ([`straight_line`]).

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

/// The [`Summary`] of this rank's own particles (no communication).
pub fn summarise_local<V: Vector>(data: &ParticleData<V>) -> Summary {
    let mut s = Summary {
        dens_min: f64::INFINITY,
        dens_max: f64::NEG_INFINITY,
        ..Default::default()
    };
    let mut dens_sq = 0.0;
    for p in data.locals() {
        s.n += 1;
        if p.iam != Kind::Sph {
            continue;
        }
        let v2 = p.v.norm2();
        s.kinetic_energy += 0.5 * p.mass * v2;
        for (m, v) in s.momentum.iter_mut().zip(p.v.to_xyz()) {
            *m += p.mass * v;
        }
        s.n_sph += 1;
        s.dens_mean += p.dens;
        dens_sq += p.dens * p.dens;
        s.max_v = s.max_v.max(v2.sqrt());
        s.dens_min = s.dens_min.min(p.dens);
        s.dens_max = s.dens_max.max(p.dens);
    }
    // the sums become mean and variance
    let n = (s.n_sph as f64).max(1.0);
    s.dens_mean /= n;
    s.dens_var = (dens_sq / n - s.dens_mean * s.dens_mean).max(0.0);
    s
}

/// The [`Summary`] of all particles on all ranks (collective: every rank must call it).
pub fn summarise<V: Vector>(data: &ParticleData<V>) -> Summary {
    let local = summarise_local(data);
    let halo = data.halo();
    let n_sph = local.n_sph as f64;
    let mut sums = [
        local.kinetic_energy,
        local.momentum[0],
        local.momentum[1],
        local.momentum[2],
        n_sph,
        local.dens_mean * n_sph,
        (local.dens_var + local.dens_mean * local.dens_mean) * n_sph,
        local.n as f64,
    ];
    halo.sum_all(&mut sums);
    let n_all = sums[4].max(1.0);
    let mean = sums[5] / n_all;
    Summary {
        kinetic_energy: sums[0],
        momentum: [sums[1], sums[2], sums[3]],
        max_v: -halo.min_all(-local.max_v),
        dens_mean: mean,
        dens_var: (sums[6] / n_all - mean * mean).max(0.0),
        dens_min: halo.min_all(local.dens_min),
        dens_max: -halo.min_all(-local.dens_max),
        n: sums[7] as u64,
        n_sph: sums[4] as u64,
    }
}

/// The largest differences between two sets of the same particles, matched by tag.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct Deviation {
    /// max |r_a − r_b|.
    pub position: f64,
    /// max |v_a − v_b|.
    pub velocity: f64,
    /// max |ρ_a − ρ_b|.
    pub density: f64,
}

/// Compare two states of the same particles (e.g. one run on different numbers of ranks, or
/// continued from a restart): the [`Deviation`] over all tags, or the first tag found in one set
/// only (a particle lost or duplicated).
pub fn compare_by_tag<V: Vector>(
    a: &[crate::particle::Particle<V>],
    b: &[crate::particle::Particle<V>],
) -> Result<Deviation, String> {
    let sorted = |ps: &[crate::particle::Particle<V>]| {
        let mut ps = ps.to_vec();
        ps.sort_by_key(|p| p.tag);
        ps
    };
    let (a, b) = (sorted(a), sorted(b));
    let mut dev = Deviation::default();
    for (i, (pa, pb)) in a.iter().zip(&b).enumerate() {
        if pa.tag != pb.tag || (i > 0 && a[i - 1].tag == pa.tag) {
            return Err(format!(
                "tag {} is not in both sets once",
                pa.tag.min(pb.tag)
            ));
        }
        dev.position = dev.position.max((pa.r - pb.r).norm());
        dev.velocity = dev.velocity.max((pa.v - pb.v).norm());
        dev.density = dev.density.max((pa.dens - pb.dens).abs());
    }
    if a.len() != b.len() {
        return Err(format!("{} particles against {}", a.len(), b.len()));
    }
    Ok(dev)
}

/// The least-squares straight line y = a + b x through `points` (x, y): returns (a, b), with
/// b = (n Σxy − Σx Σy)/(n Σx² − (Σx)²) and a = (Σy − b Σx)/n (NaN for fewer than two distinct x).
pub fn straight_line(points: impl IntoIterator<Item = (f64, f64)>) -> (f64, f64) {
    let (mut n, mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (x, y) in points {
        (n, sx, sy, sxx, sxy) = (n + 1.0, sx + x, sy + y, sxx + x * x, sxy + x * y);
    }
    let slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    ((sy - slope * sx) / n, slope)
}

#[cfg(test)]
mod tests {
    use super::straight_line;

    #[test]
    fn straight_line_recovers_a_line_and_fits_the_middle_of_a_symmetric_scatter() {
        let (a, b) = straight_line([0.1, 0.2, 0.5].map(|x| (x, 3.0 - 2.0 * x)));
        assert!(
            (a - 3.0).abs() < 1e-14 && (b + 2.0).abs() < 1e-14,
            "{a} {b}"
        );
        // points ±1 about y = x at each x: the line through their middles
        let scatter = [
            (0.0, 1.0),
            (0.0, -1.0),
            (1.0, 2.0),
            (1.0, 0.0),
            (2.0, 3.0),
            (2.0, 1.0),
        ];
        let (a, b) = straight_line(scatter);
        assert!(a.abs() < 1e-14 && (b - 1.0).abs() < 1e-14, "{a} {b}");
        assert!(straight_line([(1.0, 2.0)]).1.is_nan());
    }
}
