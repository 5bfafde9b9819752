//! The user hooks of seed section 3.3: `CustomSim` (code inserted around the integrator's phases,
//! and filters applied to outputs) and `CustomOutput` (post-processing before each output).

use crate::data::ParticleData;
use crate::globals::Globals;
use crate::particle::{if_sph, Particle};
use crate::vector::Vector;

/// Code a project inserts into the step (the seed's `CcustomSimBase`). Every method does nothing by
/// default. The order within a step is before_start, drift, before_middle, forces, after_forces,
/// (timestep_limit), kick, before_end, end, after_end (original-behaviour.md section 2.6;
/// [`crate::integrator::Simulation::step`]). The time is `data.globals.time`. A hook that changes
/// owners' fields leaves the ghosts stale until the next refresh, which the next stage does;
/// [`ParticleData::sync_ghosts`] refreshes them at once.
pub trait CustomSim<V: Vector> {
    /// False if [`CustomSim::before_end`] does nothing: the kick's pass then also makes the end
    /// stage's half drift, one pass over the particles fewer. A hook that overrides
    /// `before_end` must leave this true (the hook would otherwise run after the drift).
    const BEFORE_END: bool = true;
    /// False if [`CustomSim::after_end`] does nothing: the end stage's last pass then checks
    /// each particle's state for a blow-up, instead of a pass of its own after the hook. A hook
    /// that overrides `after_end` must leave this true (a state it made non-finite would
    /// otherwise be found only by the next step).
    const AFTER_END: bool = true;
    /// Before the first half drift: the state at the end of the last step (t = t_n), as
    /// after_end left it.
    fn before_start(&mut self, _data: &mut ParticleData<V>) {}
    /// After the half drift (t = t_n + δ0/2), before the forces: `f` and its parts are zero;
    /// positions have moved, so ghosts are stale and lists may not hold until the forces stage
    /// refreshes them. Body forces added here (to `f` and `ff`) act on the kick and enter the
    /// acceleration limit of the timestep.
    fn before_middle(&mut self, _data: &mut ParticleData<V>) {}
    /// Between the force sums and the kick (t = t_n + δ0/2): `fp`, `fv` hold this step's
    /// pressure and viscous accelerations and `f` their sum with what before_middle added; ghosts
    /// are in step with their owners' midpoint positions and the lists are valid. Accelerations
    /// added to `f` here act on this kick (body and coupling forces belong here) but do not
    /// enter this step's timestep limit.
    fn after_forces(&mut self, _data: &mut ParticleData<V>) {}
    /// A limit of this hook's own on the next timestep δ1 (e.g. the coupling's τ_p/5), asked
    /// after [`CustomSim::after_forces`]; the step takes the smallest over the ranks of this and
    /// the fluid's limits. None by default.
    fn timestep_limit(&self) -> f64 {
        f64::INFINITY
    }
    /// After the kick, before the second half drift: v is the new velocity, `globals.dt` the new
    /// timestep δ1; ghosts carry the old velocities.
    fn before_end(&mut self, _data: &mut ParticleData<V>) {}
    /// After the step (t = t_{n+1}): positions, velocities and densities of the owners are
    /// final; the lists are valid for the positions; ghosts hold their owners' state from the end
    /// stage's refresh, before the density update (with `PARTICLE_SHIFTING` or `VAR_H` they are
    /// refreshed after the shift and the new h, and are in step).
    fn after_end(&mut self, _data: &mut ParticleData<V>) {}
    /// The velocity written to output files for a particle at `r` (applied to outputs only,
    /// never to the state; the original defined but never called it).
    fn v_filter(&self, v: V, _r: V) -> V {
        v
    }
    /// The position written to output files.
    fn r_filter(&self, r: V) -> V {
        r
    }
}

/// Post-processing run just before each output is written (the seed's `CcustomOutputBase`).
pub trait CustomOutput<V: Vector> {
    /// Called before the files of an output are written.
    fn calc_output(&mut self, _data: &mut ParticleData<V>) {}
}

/// Hooks that do nothing.
#[derive(Copy, Clone, Debug, Default)]
pub struct NoHooks;

impl<V: Vector> CustomSim<V> for NoHooks {
    const BEFORE_END: bool = false;
    const AFTER_END: bool = false;
}
impl<V: Vector> CustomOutput<V> for NoHooks {}

/// A uniform body acceleration g on every fluid particle (the seed's addGravity, section 4):
/// added to `f` and `ff` before the forces, so it enters the kick, the timestep's acceleration
/// limit and the dummy walls' hydrostatic pressure ([`crate::boundary::dummy`]).
#[derive(Copy, Clone, Debug, Default)]
pub struct Gravity<V> {
    /// The acceleration g.
    pub g: V,
}

impl<V: Vector> CustomSim<V> for Gravity<V> {
    const BEFORE_END: bool = false;
    const AFTER_END: bool = false;
    fn before_middle(&mut self, data: &mut ParticleData<V>) {
        let g = self.g;
        data.traverse(
            move |p: &mut Particle<V>, _: &Globals| {
                p.ff += g;
                p.f += g;
            },
            if_sph,
        );
    }
}

impl<V: Vector> CustomOutput<V> for Gravity<V> {}
