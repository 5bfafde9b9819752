//! The fluid seen by a grain: its velocity and porosity at the grain's centre by
//! Shepard-normalised SPH interpolation (Robinson et al. 2014; `coupling-and-dem.md` §1.2),
//!
//! S_j = Σ_b (m_b/ρ_b) W(r_jb, h_b), u_j = Σ_b (m_b/ρ_b) u_b W(r_jb, h_b) / S_j,
//!
//! and likewise ε_j from the fluid particles' porosities, and the stress divergence
//! (−∇P + ∇·τ)_j = Σ_b m_b (a_p,b + a_v,b) W(r_jb, h_b) / S_j from their pressure and viscous
//! accelerations (−∇P + ∇·τ = ρ a at each fluid particle, with ρ the density it carries:
//! the superficial density with `LIQ_DEM`), the "density-weighted SPH pressure and viscous
//! accelerations" of the original (§1.1). A grain whose Shepard sum S_j is below one half lies
//! outside the fluid (above the free surface, or in a gap): it is not coupled. The same pass
//! gives the coupling Shepard sum S_c,j = Σ_b (m_b/ρ_b) W(r_jb, h_c) with the coupling kernel,
//! which shares the grain's reaction among the fluid ([`super::reaction`]).

use crate::cross::{Centred, CrossLists};
use crate::data::ParticleData;
use crate::dem::particle::DemParticle;
use crate::kernel::{KernelValue, Normalised};
use crate::lanes::{F64x2, F64x4, Lanes, Real, Wide};
use crate::neighbours::{equal_smoothing_lengths, Located};
use crate::particle::Particle;
use glam::DVec3;
use rayon::prelude::*;

/// Below this Shepard sum a grain is outside the fluid and not coupled.
pub const MIN_SHEPARD: f64 = 0.5;

/// The fluid at one grain.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct FluidAtGrain {
    /// The interpolated fluid velocity u_j.
    pub velocity: DVec3,
    /// The interpolated porosity ε_j.
    pub porosity: f64,
    /// The interpolated stress divergence (−∇P + ∇·τ)_j (N/m³).
    pub stress: DVec3,
    /// The Shepard sum S_j (≈ 1 inside the fluid).
    pub shepard: f64,
    /// The coupling Shepard sum S_c,j with the coupling kernel and length h_c.
    pub coupling_shepard: f64,
}

/// What the interpolation reads of a fluid particle, in rows of four (112 bytes: a compact
/// array the sums over the grains stream through, four samples side by side then four loads
/// and a transpose per row, [`F64x4::columns`]).
#[derive(Copy, Clone, Debug, Default)]
pub struct FluidSample {
    /// [x, y, z, m/ρ]: the position and the volume.
    pub at: [f64; 4],
    /// [u_x, u_y, u_z, ε]: the velocity and the porosity.
    pub flow: [f64; 4],
    /// [m(a_p + a_v), h]: the particle's share of the stress divergence, and its smoothing
    /// length.
    pub stress: [f64; 4],
    /// The factors of the fluid's kernel at h.
    pub kernel: KernelValue,
}

impl Centred for FluidSample {
    #[inline(always)]
    fn at(&self) -> &[f64; 4] {
        &self.at
    }
}

impl Located<DVec3> for FluidSample {
    #[inline(always)]
    fn position(&self) -> DVec3 {
        DVec3::new(self.at[0], self.at[1], self.at[2])
    }
    #[inline(always)]
    fn smoothing_length(&self) -> f64 {
        self.stress[3]
    }
}

/// The samples of all fluid particles (owned and ghosts, in step) of `fluid`, in their order,
/// into `out`, with the fluid's kernel `K`.
pub fn fluid_samples<K: Normalised<DVec3>>(
    fluid: &ParticleData<DVec3, Particle<DVec3>>,
    out: &mut Vec<FluidSample>,
) {
    out.clear();
    out.par_extend(fluid.all().par_iter().map(|p| {
        let stress = (p.fp + p.fv) * p.mass;
        FluidSample {
            at: [p.r.x, p.r.y, p.r.z, p.mass / p.dens],
            flow: [p.v.x, p.v.y, p.v.z, p.porosity],
            stress: [stress.x, stress.y, stress.z, p.h],
            kernel: KernelValue::new::<K, DVec3>(p.h),
        }
    }));
}

/// The fluid at every local grain of `grains` (in `out`, in the order of `grains.locals()`;
/// `None` for a grain outside the fluid, S_j < [`MIN_SHEPARD`]), from the [`FluidSample`]s of
/// the fluid particles (`samples`, owned and ghosts, in step with their owners, made with the
/// fluid's kernel `K`) in `lists` (built from `grains` into the fluid with radius at least
/// `K::SUPPORT`·h_max and the coupling radius), and the coupling Shepard sum with the coupling
/// kernel `C` of length `h_c`. When every fluid particle has the same smoothing length (as a
/// setup with one h gives under `LIQ_DEM`, which refuses `VAR_H`), its kernel factors are read
/// once, not per neighbour: the same values, bit for bit.
pub fn fluid_at_grains<K: Normalised<DVec3>, C: Normalised<DVec3>>(
    grains: &ParticleData<DVec3, DemParticle>,
    samples: &[FluidSample],
    lists: &CrossLists<DVec3>,
    h_c: f64,
    out: &mut Vec<Option<FluidAtGrain>>,
) {
    let common = equal_smoothing_lengths(samples)
        .then(|| samples.iter().find(|s| s.position().is_finite()))
        .flatten();
    match common {
        Some(s) => interpolate::<K, C, true>(grains, samples, lists, h_c, s.kernel, out),
        None => {
            interpolate::<K, C, false>(grains, samples, lists, h_c, KernelValue::default(), out)
        }
    }
}

/// [`fluid_at_grains`], with `EQUAL_H` every sample's kernel factors those of `fluid_kernel`.
fn interpolate<K: Normalised<DVec3>, C: Normalised<DVec3>, const EQUAL_H: bool>(
    grains: &ParticleData<DVec3, DemParticle>,
    samples: &[FluidSample],
    lists: &CrossLists<DVec3>,
    h_c: f64,
    fluid_kernel: KernelValue,
    out: &mut Vec<Option<FluidAtGrain>>,
) {
    let coupling = KernelValue::new::<C, DVec3>(h_c);
    let pad = FluidSample::default();
    grains.gather_cross(samples, lists, out, |_, _, near| {
        let zero = F64x2::splat(0.0);
        let (mut s, mut eps, mut sc) = (zero, zero, zero);
        let (mut u, mut stress) = (Lanes::<DVec3>::default(), Lanes::<DVec3>::default());
        near.for_quads(&pad, |b, volume, _, r2| {
            // (the pad's volume and stress are zero: it adds nothing)
            let [u_x, u_y, u_z, porosity] = F64x4::columns(b.map(|b| &b.flow));
            let [s_x, s_y, s_z, _] = F64x4::columns(b.map(|b| &b.stress));
            let r = r2.sqrt();
            let w = if EQUAL_H {
                fluid_kernel.w::<K, _>(r)
            } else {
                F64x4::from_fn(|k| b[k].kernel.w_scale)
                    * K::k(r * F64x4::from_fn(|k| b[k].kernel.inv_h))
            };
            let vw = volume * w;
            s += vw;
            u += Lanes::from_components([u_x, u_y, u_z]) * vw;
            eps += porosity * vw;
            stress += Lanes::from_components([s_x, s_y, s_z]) * w;
            sc += volume * coupling.w::<C, _>(r);
        });
        let s = s.sum();
        (s >= MIN_SHEPARD).then(|| FluidAtGrain {
            velocity: u.sum() / s,
            porosity: eps.sum() / s,
            stress: stress.sum() / s,
            shepard: s,
            coupling_shepard: sc.sum(),
        })
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::halo::Boundaries;
    use crate::kernel::{KernelShape, Wendland};

    #[test]
    fn uniform_fluid_is_seen_exactly_and_a_grain_outside_is_not_coupled() {
        // fluid on a lattice of spacing 0.1 filling z < 0.5 of a unit box periodic in x and y,
        // moving uniformly at u = (0.3, −0.1, 0.2), with porosity 0.8 everywhere; mass ρ0 dx³
        let (n, dx) = (10usize, 0.1);
        let u = DVec3::new(0.3, -0.1, 0.2);
        let fluid: Vec<_> = (0..n * n * 5)
            .map(|i| {
                let r = DVec3::new((i % n) as f64, ((i / n) % n) as f64, (i / (n * n)) as f64);
                let mut p = Particle::sph(
                    i as u64,
                    (r + 0.5) * dx,
                    u,
                    1000.0,
                    1000.0 * dx * dx * dx,
                    1.3 * dx,
                );
                // porosity 0.8, and a pressure gradient that holds the fluid against gravity
                p.porosity = 0.8;
                p.fp = DVec3::new(0.0, 0.0, 9.81);
                p
            })
            .collect();
        let bounds = Boundaries {
            lower: DVec3::ZERO,
            upper: DVec3::ONE,
            periodic: [true, true, false],
            ghost: [0; 6],
            dens_drop: [0.0; 3],
            walls: [false; 6],
        };
        // one grain inside the fluid, one near its surface, one far above it
        let grains: Vec<_> = [0.25, 0.5, 0.9]
            .iter()
            .enumerate()
            .map(|(i, &z)| {
                DemParticle::sphere(
                    i as u64,
                    DVec3::new(0.43, 0.61, z),
                    DVec3::ZERO,
                    0.01,
                    2500.0,
                )
            })
            .collect();
        let (fluid, grains) = super::super::test_scene(fluid, grains, bounds, 0.0);
        let mut lists = CrossLists::default();
        lists.build(&grains, &fluid, Wendland::SUPPORT * 1.3 * dx);
        let (mut out, mut samples) = (Vec::new(), Vec::new());
        fluid_samples::<Wendland>(&fluid, &mut samples);
        fluid_at_grains::<Wendland, Wendland>(&grains, &samples, &lists, 1.3 * dx, &mut out);
        // one h: the kernel factors read once give the bits of those read per neighbour
        let mut per_neighbour = Vec::new();
        let unequal = KernelValue::default();
        interpolate::<Wendland, Wendland, false>(
            &grains,
            &samples,
            &lists,
            1.3 * dx,
            unequal,
            &mut per_neighbour,
        );
        assert_eq!(out, per_neighbour);
        let inside = out[0].expect("the grain inside the fluid is coupled");
        assert!((inside.velocity - u).length() < 1e-14, "{inside:?}");
        assert!((inside.porosity - 0.8).abs() < 1e-14);
        // −∇P = ρ a_p = 1000 · 9.81 N/m³ upwards (the hydrostatic gradient)
        assert!(
            (inside.stress - DVec3::new(0.0, 0.0, 9810.0)).length() < 1e-9,
            "{inside:?}"
        );
        assert!((inside.shepard - 1.0).abs() < 0.02, "{inside:?}");
        // with the coupling kernel the fluid's own, the two Shepard sums agree
        assert!((inside.coupling_shepard - inside.shepard).abs() < 1e-14);
        // at the surface the sum is about one half, and what is seen is still the fluid's
        if let Some(surface) = out[1] {
            assert!((surface.velocity - u).length() < 1e-14);
        }
        assert_eq!(out[2], None, "a grain above the fluid is not coupled");
    }
}
