//! The porosity ε (fluid volume fraction) at each fluid particle a from the DEM grains around it
//! (Robinson et al. 2014, eq. 11; `coupling-and-dem.md` §1.2):
//!
//! ε_a = 1 − Σ_j V_j W(r_aj, h_c),
//!
//! with the grains' volumes V_j, the coupling kernel W (Wendland C2 in the seed) and the
//! coupling length h_c (the sum reaches `LIQ_DEM_COUPLING_RADIUS` = the kernel support · h_c).
//! Where grains pack denser than the kernel can resolve, ε is held at a floor (0.37 by default,
//! a random close packing), and the particles held there are counted.

use crate::cross::CrossLists;
use crate::data::ParticleData;
use crate::dem::particle::DemParticle;
use crate::kernel::Normalised;
use crate::particle::Particle;
use glam::DVec3;

/// The porosity floor of the seed, ε ≥ 0.37.
pub const POROSITY_FLOOR: f64 = 0.37;

/// The porosity at every local fluid particle of `fluid` (in `out`, in the order of
/// `fluid.locals()`), from the grains of `grains` (owned and ghosts) in `lists` (built from
/// `fluid` into `grains` with the coupling radius), with the coupling kernel `K` of length
/// `h_c`, held at `floor` from below. Returns the number of particles held at the floor.
pub fn porosity<K: Normalised<DVec3>>(
    fluid: &ParticleData<DVec3, Particle<DVec3>>,
    grains: &ParticleData<DVec3, DemParticle>,
    lists: &CrossLists<DVec3>,
    h_c: f64,
    floor: f64,
    out: &mut Vec<f64>,
) -> usize {
    fluid.gather_cross(grains, lists, out, |_, _, near| {
        let solid: f64 = near
            .map(|n| 4.0 / 3.0 * std::f64::consts::PI * n.p.radius.powi(3) * K::w(n.r, h_c))
            .sum();
        1.0 - solid
    });
    let mut clamped = 0;
    for eps in out.iter_mut().filter(|e| **e < floor) {
        *eps = floor;
        clamped += 1;
    }
    clamped
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::halo::Boundaries;
    use crate::kernel::{KernelShape, Wendland};

    /// A periodic cube of side `l` with `n`³ points on a lattice, offset by half a spacing
    /// times `shift`.
    fn lattice(l: f64, n: usize, shift: f64) -> impl Iterator<Item = DVec3> {
        let s = l / n as f64;
        (0..n * n * n).map(move |i| {
            let (x, y, z) = (i % n, (i / n) % n, i / (n * n));
            DVec3::new(x as f64, y as f64, z as f64) * s + DVec3::splat(shift * s)
        })
    }

    fn periodic(l: f64) -> Boundaries<DVec3> {
        Boundaries {
            lower: DVec3::ZERO,
            upper: DVec3::splat(l),
            periodic: [true; 3],
            ghost: [0; 6],
            dens_drop: [0.0; 3],
        }
    }

    /// Fluid and grains in a periodic cube; the fluid's lists into the grains.
    fn scene(
        l: f64,
        n_fluid: usize,
        n_grains: usize,
        radius: f64,
        h_c: f64,
    ) -> (
        ParticleData<DVec3>,
        ParticleData<DVec3, DemParticle>,
        CrossLists<DVec3>,
    ) {
        let fluid: Vec<_> = lattice(l, n_fluid, 0.5)
            .enumerate()
            .map(|(i, r)| Particle::sph(i as u64, r, DVec3::ZERO, 1000.0, 1.0, l / n_fluid as f64))
            .collect();
        let grains: Vec<_> = lattice(l, n_grains, 0.25)
            .enumerate()
            .map(|(i, r)| DemParticle::sphere(i as u64, r, DVec3::ZERO, radius, 2500.0))
            .collect();
        let reach = Wendland::SUPPORT * h_c;
        let (fluid, grains) = super::super::test_scene(fluid, grains, periodic(l), reach);
        let mut lists = CrossLists::default();
        lists.build(&fluid, &grains, reach);
        (fluid, grains, lists)
    }

    #[test]
    fn uniform_grains_give_one_minus_the_solid_fraction() {
        // grains of radius 0.2 on a lattice of spacing 1 in a periodic cube of side 8: solid
        // fraction φ = (4/3)π 0.2³ = 0.033510; with h_c = 1.5 spacings the kernel sum of a
        // lattice is φ to well under 1 % of φ, everywhere
        let (l, radius) = (8.0, 0.2);
        let (fluid, grains, lists) = scene(l, 10, 8, radius, 1.5);
        let phi = 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3);
        let mut eps = Vec::new();
        let clamped = porosity::<Wendland>(&fluid, &grains, &lists, 1.5, POROSITY_FLOOR, &mut eps);
        assert_eq!(clamped, 0);
        assert_eq!(eps.len(), 1000);
        for e in &eps {
            assert!(
                ((1.0 - e) / phi - 1.0).abs() < 0.01,
                "{e} against {}",
                1.0 - phi
            );
        }
    }

    #[test]
    fn the_floor_holds_and_counts() {
        // radius 0.45 on spacing 1: φ = 0.3817, ε = 0.618; a floor of 0.7 holds every particle
        let (fluid, grains, lists) = scene(6.0, 6, 6, 0.45, 1.5);
        let mut eps = Vec::new();
        let clamped = porosity::<Wendland>(&fluid, &grains, &lists, 1.5, 0.7, &mut eps);
        assert_eq!(clamped, 216);
        assert!(eps.iter().all(|&e| e == 0.7));
        let clamped = porosity::<Wendland>(&fluid, &grains, &lists, 1.5, POROSITY_FLOOR, &mut eps);
        assert_eq!(clamped, 0);
        assert!(eps.iter().all(|&e| (0.6..0.64).contains(&e)), "{eps:?}");
    }
}
