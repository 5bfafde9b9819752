//! The user hooks of seed section 3.3: `CustomSim` (code inserted around the integrator's phases,
//! and filters applied to outputs) and `CustomOutput` (post-processing before each output).

use crate::data::ParticleData;
use crate::vector::Vector;

/// Code a project inserts into the step (the seed's `CcustomSimBase`). Every method does nothing by
/// default. The order within a step is before_start, start, before_middle, middle, before_end, end,
/// after_end (original-behaviour.md section 2.6). The time is `data.globals.time`.
pub trait CustomSim<V: Vector> {
    /// Before the first half drift.
    fn before_start(&mut self, _data: &mut ParticleData<V>) {}
    /// Before the midpoint force evaluation; body forces added here (to `f` and `ff`) act on the
    /// fluid's kick.
    fn before_middle(&mut self, _data: &mut ParticleData<V>) {}
    /// Before the second half drift.
    fn before_end(&mut self, _data: &mut ParticleData<V>) {}
    /// After the step.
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

impl<V: Vector> CustomSim<V> for NoHooks {}
impl<V: Vector> CustomOutput<V> for NoHooks {}
