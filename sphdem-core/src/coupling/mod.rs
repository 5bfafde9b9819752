//! The SPH–DEM coupling of `LIQ_DEM` (seed section 6.2.2): grains in a fluid through the locally
//! averaged Navier–Stokes equations (Robinson, Ramaioli & Luding, "Fluid–particle flow
//! simulations using two-way-coupled mesoscale SPH–DEM and validation", Int. J. Multiphase Flow
//! 59, 121–134, 2014).
//!
//! This module holds the pieces of the model: the coupling constants and their checks (with the
//! coupling time-step limit), the drag laws and the terminal velocities they give (which the
//! validation cases compare against), the porosity of the fluid from the grains, the fluid
//! seen by each grain, and the grains' reaction on the fluid.

pub mod constants;
pub mod drag;
pub mod interpolation;
pub mod porosity;
pub mod reaction;
pub mod terminal;
