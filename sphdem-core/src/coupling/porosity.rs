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
use crate::kernel::{KernelValue, Normalised};
use crate::lanes::{F64x2, Real};
use crate::particle::Particle;
use glam::DVec3;
use rayon::prelude::*;

/// The porosity floor of the seed, ε ≥ 0.37.
pub const POROSITY_FLOOR: f64 = 0.37;

/// What the porosity sum reads of a grain: its centre and volume V_j (32 bytes, so the sum
/// streams through a compact array rather than the grains).
#[derive(Copy, Clone, Debug, Default)]
pub struct Solid {
    /// [x, y, z, V_j]: the centre and the volume (4/3)π R³.
    pub at: [f64; 4],
}

crate::located_at_centre!(Solid);

/// The solids of all grains (owned and ghosts) of `grains`, in their order, into `out`.
pub fn solids(grains: &ParticleData<DVec3, DemParticle>, out: &mut Vec<Solid>) {
    out.clear();
    out.par_extend(grains.all().par_iter().map(|g| Solid {
        at: [
            g.r.x,
            g.r.y,
            g.r.z,
            4.0 / 3.0 * std::f64::consts::PI * g.radius.powi(3),
        ],
    }));
}

/// The porosity at every local fluid particle of `fluid` (in `out`, in the order of
/// `fluid.locals()`), from the grains' [`Solid`]s (`solids`, one per grain, owned and ghosts)
/// in `lists` (built from `fluid` into the grains with the coupling radius), with the coupling
/// kernel `K` of length `h_c`, held at `floor` from below. Returns the number of particles held
/// at the floor.
pub fn porosity<K: Normalised<DVec3>>(
    fluid: &ParticleData<DVec3, Particle<DVec3>>,
    solids: &[Solid],
    lists: &CrossLists<DVec3>,
    h_c: f64,
    floor: f64,
    out: &mut Vec<f64>,
) -> usize {
    let kernel = KernelValue::new::<K, DVec3>(h_c);
    let pad = Solid::default();
    fluid.gather_cross(solids, lists, out, |_, _, near| {
        let mut solid = F64x2::splat(0.0);
        near.for_quads(&pad, |_, volume, _, r2| {
            solid += volume * kernel.w::<K, _>(r2.sqrt());
        });
        1.0 - solid.sum()
    });
    let mut clamped = 0;
    for eps in out.iter_mut().filter(|e| **e < floor) {
        *eps = floor;
        clamped += 1;
    }
    clamped
}

/// The porosity (held at `floor`) at each of the fluid particles `fluid` (in their order) from
/// the grains `grains`, in the box `bounds` (on one process), with the coupling kernel `K` of
/// reach `radius`: what a setup needs to start the fluid at rest in a bed, at its superficial
/// density ρ̂ = ερ.
pub fn porosity_of<K: Normalised<DVec3>>(
    fluid: &[Particle<DVec3>],
    grains: &[DemParticle],
    bounds: crate::halo::Boundaries<DVec3>,
    radius: f64,
    floor: f64,
) -> Result<Vec<f64>, crate::error::SimError> {
    use crate::globals::Globals;
    use crate::halo::SerialHalo;
    let halo = Box::new(SerialHalo::new(bounds.clone()));
    let mut fluid_data = ParticleData::new(fluid.to_vec(), K::SUPPORT, halo, Globals::default());
    let halo = Box::new(SerialHalo::<DVec3, DemParticle>::new(bounds));
    let mut grain_data = ParticleData::new(grains.to_vec(), 2.0, halo, Globals::default());
    grain_data.set_ghost_margin(radius);
    fluid_data.rebuild()?;
    grain_data.rebuild()?;
    let mut lists = CrossLists::default();
    lists.build(&fluid_data, &grain_data, radius);
    let (mut eps, mut packed) = (Vec::new(), Vec::new());
    let h_c = radius / K::SUPPORT;
    solids(&grain_data, &mut packed);
    porosity::<K>(&fluid_data, &packed, &lists, h_c, floor, &mut eps);
    // back to the callers' order (the rebuild sorted the particles by cell)
    let by_tag: std::collections::HashMap<u64, f64> = fluid_data
        .locals()
        .iter()
        .zip(&eps)
        .map(|(p, &e)| (p.tag, e))
        .collect();
    Ok(fluid.iter().map(|p| by_tag[&p.tag]).collect())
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
            walls: [false; 6],
        }
    }

    /// Fluid and grains in a periodic cube; the fluid's lists into the grains.
    fn scene(
        l: f64,
        n_fluid: usize,
        n_grains: usize,
        radius: f64,
        h_c: f64,
    ) -> (ParticleData<DVec3>, Vec<Solid>, CrossLists<DVec3>) {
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
        let mut packed = Vec::new();
        solids(&grains, &mut packed);
        (fluid, packed, lists)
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
