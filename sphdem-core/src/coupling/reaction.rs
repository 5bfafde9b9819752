//! The reaction of the grains on the fluid, momentum-conserving (Robinson et al. 2014;
//! `coupling-and-dem.md` §1.1): each grain j's coupling force f_j (drag, pressure gradient and
//! viscous) goes back to the fluid particles around it, shared by the coupling kernel with the
//! weights that sum to one at the grain,
//!
//! S_j = Σ_b (m_b/ρ_b) W(r_jb, h_c), a_a = f_a/m_a = −(1/ρ_a) Σ_j f_j W(r_aj, h_c)/S_j,
//!
//! so Σ_a m_a a_a = −Σ_j f_j exactly when every S_j is summed over the same fluid particles:
//! what the grains gain the fluid loses. Both sums gather (each particle writes only its own
//! value), so a run is bit-identical on any number of threads and ranks. (S_j comes from the
//! pass that interpolates the fluid at the grains, [`super::interpolation`].)

use crate::cross::CrossLists;
use crate::data::ParticleData;
use crate::dem::particle::DemParticle;
use crate::halo::Carried;
use crate::kernel::{KernelValue, Normalised};
use crate::lanes::{F64x4, Lanes, Real};
use crate::particle::Particle;
use glam::DVec3;
use rayon::prelude::*;

/// What the reaction reads of a grain: its centre and f_j/S_j (zero for a grain that sees no
/// fluid), 64 bytes.
#[derive(Copy, Clone, Debug, Default)]
pub struct Reacting {
    /// [x, y, z, 0]: the centre.
    pub at: [f64; 4],
    /// [f_j/S_j, 0]: the coupling force over the coupling Shepard sum.
    pub share: [f64; 4],
}

crate::located_at_centre!(Reacting);

/// The reacting grains (owned and ghosts) of `grains` into `out`, with `coupling[j]` the
/// coupling force f_j (`vector`) and coupling Shepard sum S_j (`scalar`) of grain j in the order
/// of `grains.all()` (a grain with S_j = 0 sees no fluid and gives nothing back).
pub fn reacting(
    grains: &ParticleData<DVec3, DemParticle>,
    coupling: &[Carried<DVec3>],
    out: &mut Vec<Reacting>,
) {
    assert_eq!(coupling.len(), grains.all().len(), "one force per grain");
    out.clear();
    out.par_extend(
        grains
            .all()
            .par_iter()
            .zip(coupling.par_iter())
            .map(|(g, c)| {
                let share = if c.scalar > 0.0 {
                    c.vector / c.scalar
                } else {
                    DVec3::ZERO
                };
                Reacting {
                    at: [g.r.x, g.r.y, g.r.z, 0.0],
                    share: [share.x, share.y, share.z, 0.0],
                }
            }),
    );
}

/// The reaction acceleration a_a = −(1/ρ_a) Σ_j f_j W(r_aj, h_c)/S_j at every local fluid
/// particle (in `out`), over the [`Reacting`] grains in `lists` (built from `fluid` into the
/// grains with radius `K::SUPPORT`·h_c).
pub fn reaction<K: Normalised<DVec3>>(
    fluid: &ParticleData<DVec3, Particle<DVec3>>,
    grains: &[Reacting],
    lists: &CrossLists<DVec3>,
    h_c: f64,
    out: &mut Vec<DVec3>,
) {
    let kernel = KernelValue::new::<K, DVec3>(h_c);
    let pad = Reacting::default();
    fluid.gather_cross(grains, lists, out, |_, a, near| {
        let mut sum = Lanes::<DVec3>::default();
        near.for_quads(&pad, |b, _, _, r2| {
            let [x, y, z, _] = F64x4::columns(b.map(|b| &b.share));
            sum += Lanes::from_components([x, y, z]) * kernel.w::<K, _>(r2.sqrt());
        });
        -sum.sum() / a.dens
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::coupling::interpolation::{fluid_at_grains, fluid_samples};
    use crate::halo::Boundaries;
    use crate::kernel::{KernelShape, Wendland};
    use crate::random::unit_deviate;

    #[test]
    fn the_fluid_loses_what_the_grains_gain() {
        // fluid on a jittered lattice of spacing 0.1 filling the unit cube (closed box, so no
        // ghosts), 40 grains at random inside it with random coupling forces
        let n = 10usize;
        let fluid: Vec<_> = (0..n * n * n)
            .map(|i| {
                let k = i as u64;
                let r = DVec3::new((i % n) as f64, ((i / n) % n) as f64, (i / (n * n)) as f64);
                let jitter = DVec3::new(
                    unit_deviate(3 * k),
                    unit_deviate(3 * k + 1),
                    unit_deviate(3 * k + 2),
                );
                let dens = 1000.0 * (1.0 + 0.05 * unit_deviate(5000 + k));
                Particle::sph(
                    k,
                    (r + 0.5 + 0.2 * jitter) * 0.1,
                    DVec3::ZERO,
                    dens,
                    1.0,
                    0.13,
                )
            })
            .collect();
        let bounds = Boundaries {
            lower: DVec3::ZERO,
            upper: DVec3::ONE,
            periodic: [false; 3],
            ghost: [0; 6],
            dens_drop: [0.0; 3],
            walls: [false; 6],
        };
        let grains: Vec<_> = (0..40u64)
            .map(|j| {
                let r = DVec3::new(
                    unit_deviate(9000 + 3 * j),
                    unit_deviate(9001 + 3 * j),
                    unit_deviate(9002 + 3 * j),
                );
                DemParticle::sphere(j, DVec3::splat(0.5) + 0.35 * r, DVec3::ZERO, 0.005, 2500.0)
            })
            .collect();
        let (fluid, grains) = super::super::test_scene(fluid, grains, bounds, 0.0);
        let h_c = 0.12;
        let reach = Wendland::SUPPORT * h_c;
        let (mut to_fluid, mut to_grains) = (CrossLists::default(), CrossLists::default());
        to_fluid.build(&grains, &fluid, reach);
        to_grains.build(&fluid, &grains, reach);
        let (mut seen, mut samples) = (Vec::new(), Vec::new());
        fluid_samples::<Wendland>(&fluid, &mut samples);
        fluid_at_grains::<Wendland, Wendland>(&grains, &samples, &to_fluid, h_c, &mut seen);
        let shepard: Vec<f64> = seen
            .iter()
            .map(|s| s.expect("every grain is in the fluid").coupling_shepard)
            .collect();
        assert!(
            shepard.iter().all(|&s| (0.8..1.2).contains(&s)),
            "{shepard:?}"
        );
        let force: Vec<DVec3> = grains
            .all()
            .iter()
            .map(|g| {
                let k = 20_000 + 3 * g.tag;
                DVec3::new(unit_deviate(k), unit_deviate(k + 1), unit_deviate(k + 2)) * 1e-6
            })
            .collect();
        let coupling: Vec<Carried<DVec3>> = force
            .iter()
            .zip(&shepard)
            .map(|(&vector, &scalar)| Carried { vector, scalar })
            .collect();
        let (mut accel, mut packed) = (Vec::new(), Vec::new());
        reacting(&grains, &coupling, &mut packed);
        reaction::<Wendland>(&fluid, &packed, &to_grains, h_c, &mut accel);
        let lost: DVec3 = fluid
            .locals()
            .iter()
            .zip(&accel)
            .map(|(p, a)| *a * p.mass)
            .sum();
        let gained: DVec3 = force.iter().sum();
        assert!(
            (lost + gained).length() < 1e-12 * gained.length(),
            "fluid {lost} against grains {gained}"
        );
        // and the reaction is local: a fluid particle beyond every grain's reach gets none
        let far: Vec<&DVec3> = fluid
            .locals()
            .iter()
            .zip(&accel)
            .filter(|(p, _)| grains.all().iter().all(|g| (p.r - g.r).length() >= reach))
            .map(|(_, a)| a)
            .collect();
        assert!(far.len() > 100, "{}", far.len());
        assert!(far.iter().all(|a| **a == DVec3::ZERO));
    }
}
