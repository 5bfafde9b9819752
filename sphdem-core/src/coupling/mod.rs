//! The SPH–DEM coupling of `LIQ_DEM` (seed section 6.2.2): grains in a fluid through the locally
//! averaged Navier–Stokes equations (Robinson, Ramaioli & Luding, "Fluid–particle flow
//! simulations using two-way-coupled mesoscale SPH–DEM and validation", Int. J. Multiphase Flow
//! 59, 121–134, 2014).
//!
//! This module holds the pieces of the model: the coupling constants and their checks (with the
//! coupling time-step limit), the drag laws and the terminal velocities they give (which the
//! validation cases compare against), the porosity of the fluid from the grains, the fluid
//! seen by each grain, and the grains' reaction on the fluid; and the stage that puts them into
//! the fluid's step with the grains sub-stepped inside it ([`stage::Coupling`]).

pub mod constants;
pub mod drag;
pub mod interpolation;
pub mod porosity;
pub mod reaction;
pub mod scheme;
pub mod separate_drags;
pub mod stage;
pub mod terminal;

/// The containers of the coupling tests: fluid particles and grains in one box, rebuilt, the
/// grains' ghosts `grain_margin` deep.
#[cfg(test)]
pub(crate) fn test_scene(
    fluid: Vec<crate::particle::Particle<glam::DVec3>>,
    grains: Vec<crate::dem::particle::DemParticle>,
    bounds: crate::halo::Boundaries<glam::DVec3>,
    grain_margin: f64,
) -> (
    crate::data::ParticleData<glam::DVec3>,
    crate::data::ParticleData<glam::DVec3, crate::dem::particle::DemParticle>,
) {
    use crate::data::ParticleData;
    use crate::dem::particle::DemParticle;
    use crate::globals::Globals;
    use crate::halo::SerialHalo;
    let fluid_halo = Box::new(SerialHalo::new(bounds.clone()));
    let mut fluid = ParticleData::new(fluid, 2.0, fluid_halo, Globals::default());
    let grain_halo = Box::new(SerialHalo::<_, DemParticle>::new(bounds));
    let mut grains = ParticleData::new(grains, 2.1, grain_halo, Globals::default());
    grains.set_ghost_margin(grain_margin);
    fluid.rebuild().unwrap();
    grains.rebuild().unwrap();
    (fluid, grains)
}
