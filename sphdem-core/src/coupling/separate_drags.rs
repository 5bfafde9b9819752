//! `LIQ_DEM_SEPARATE_DRAGS` (seed section 6.2.2; original-behaviour.md §2.8): instead of the
//! grains' reaction, each fluid particle a takes the drag of the solids around it, from the
//! solids' velocity there, and the fluid's pressure and viscous forces are scaled by ε (the
//! "model A" form of the locally averaged equations, −ε∇P + ε∇·τ):
//!
//! v̄_a = Σ_j V_j v_j W(r_aj, h_c)/Σ_j V_j W(r_aj, h_c), d̄_a likewise,
//! n_a = (1 − ε_a)/(π d̄_a³/6), a_a = −n_a f_d(ε_a, u_a − v̄_a)/ρ̂_a − (1 − ε_a)(a_p + a_v),
//!
//! with f_d the grains' drag law. The grains still feel V(−∇P + ∇·τ) + f_d. Where fluid and
//! grains move uniformly this is the reaction's balance; elsewhere the fluid's drag is not the sum
//! of the grains' and momentum is conserved only to the interpolation's accuracy (the reason the
//! default gathers the grains' own forces back, [`super::reaction`]).

use super::drag::{sphere_volume, DragLaw, Fluid};
use crate::cross::CrossLists;
use crate::data::ParticleData;
use crate::dem::particle::DemParticle;
use crate::kernel::{KernelValue, Normalised};
use crate::lanes::{F64x2, F64x4, Lanes, Real, Wide};
use crate::particle::Particle;
use glam::DVec3;
use rayon::prelude::*;

/// What the separate drag reads of a grain: centre, volume V_j, velocity and diameter (64 bytes).
#[derive(Copy, Clone, Debug, Default)]
pub struct Moving {
    /// The centre.
    pub r: DVec3,
    /// The volume (4/3)π R³.
    pub volume: f64,
    /// The velocity.
    pub v: DVec3,
    /// The diameter 2R.
    pub d: f64,
}

crate::located_at_centre!(Moving);

/// The moving solids of all grains (owned and ghosts) of `grains`, in their order, into `out`.
pub fn moving(grains: &ParticleData<DVec3, DemParticle>, out: &mut Vec<Moving>) {
    out.clear();
    out.par_extend(grains.all().par_iter().map(|g| Moving {
        r: g.r,
        volume: 4.0 / 3.0 * std::f64::consts::PI * g.radius.powi(3),
        v: g.v,
        d: 2.0 * g.radius,
    }));
}

/// The coupling acceleration of every local fluid particle of `fluid` (in `out`, in the order of
/// `fluid.locals()`) from the solids `solids` in `lists` (fluid into grains, the coupling
/// radius), with the coupling kernel `K` of length `h_c`, the drag law `drag` in `constants`'
/// fluid: the separate drag and the share (1 − ε) of the pressure and viscous accelerations
/// taken off (see the module documentation). Zero where no solid is near.
pub fn separate_drags<K: Normalised<DVec3>, D: DragLaw>(
    fluid: &ParticleData<DVec3, Particle<DVec3>>,
    solids: &[Moving],
    lists: &CrossLists<DVec3>,
    h_c: f64,
    drag: &D,
    constants: &Fluid,
    out: &mut Vec<DVec3>,
) {
    let kernel = KernelValue::new::<K, DVec3>(h_c);
    let pad = Moving::default();
    fluid.gather_cross(solids, lists, out, |_, p, near| {
        let (mut weight, mut dw) = (F64x2::splat(0.0), F64x2::splat(0.0));
        let mut vw = Lanes::<DVec3>::default();
        near.for_quads(&pad, |b, _, r2| {
            let w = F64x4::from_fn(|k| b[k].volume) * kernel.w::<K, _>(r2.sqrt());
            weight += w;
            dw += F64x4::from_fn(|k| b[k].d) * w;
            vw += Lanes::gather(b.map(|b| b.v)) * w;
        });
        let weight = weight.sum();
        if weight <= 0.0 {
            return DVec3::ZERO;
        }
        let (v_solid, d) = (vw.sum() / weight, dw.sum() / weight);
        let eps = p.porosity;
        let per_volume = (1.0 - eps) / sphere_volume(d);
        -drag.force(constants, d, eps, p.v - v_solid) * per_volume / p.dens
            - (p.fp + p.fv) * (1.0 - eps)
    });
}
