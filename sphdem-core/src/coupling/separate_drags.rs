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
use crate::lanes::{F64x2, F64x4, Lanes, Real};
use crate::particle::Particle;
use glam::DVec3;
use rayon::prelude::*;

/// What the separate drag reads of a grain: centre, volume V_j, velocity and diameter (64 bytes).
#[derive(Copy, Clone, Debug, Default)]
pub struct Moving {
    /// [x, y, z, V_j]: the centre and the volume (4/3)π R³.
    pub at: [f64; 4],
    /// [v_x, v_y, v_z, d]: the velocity and the diameter 2R.
    pub motion: [f64; 4],
}

crate::located_at_centre!(Moving);

/// The moving solids of all grains (owned and ghosts) of `grains`, in their order, into `out`.
pub fn moving(grains: &ParticleData<DVec3, DemParticle>, out: &mut Vec<Moving>) {
    out.clear();
    out.par_extend(grains.all().par_iter().map(|g| Moving {
        at: [
            g.r.x,
            g.r.y,
            g.r.z,
            4.0 / 3.0 * std::f64::consts::PI * g.radius.powi(3),
        ],
        motion: [g.v.x, g.v.y, g.v.z, 2.0 * g.radius],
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
        near.for_quads(&pad, |b, volume, _, r2| {
            let w = volume * kernel.w::<K, _>(r2.sqrt());
            let [v_x, v_y, v_z, d] = F64x4::columns(b.map(|b| &b.motion));
            weight += w;
            dw += d * w;
            vw += Lanes::from_components([v_x, v_y, v_z]) * w;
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
