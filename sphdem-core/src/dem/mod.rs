//! Discrete element method (seed section 6): grains with their own container, contact laws,
//! walls, the restitution helpers, placement helpers and the DEM stage.
//!
//! - [`contact`]: the kinematics of a sphere–sphere or sphere–wall contact ([`contact::Contact`])
//!   and the force laws that act on it: normal laws behind [`contact::NormalLaw`] (linear
//!   spring–dashpot, Hertz–Mindlin, lubrication), the Cundall–Strack tangential spring with
//!   Coulomb friction and the constant-torque rolling resistance;
//! - [`restitution`]: conversions between the stiffness and damping of the linear spring–dashpot
//!   and its collision time and coefficient of restitution;
//! - [`wall`]: the wall primitives a project declares (planes, cylinders) and their overlap with a
//!   sphere;
//! - [`particle_walls`]: the wall surface reconstructed from wall particles (the fluid's
//!   boundary particles, or a project's own) and a grain's contact with it;
//! - [`particle`]: the grain, its fields declared once; [`params`] and [`scheme`]: its run-time
//!   constants and compile-time switches; [`placement`]: the seed's helpers that fill regions
//!   with grains; [`simulation`]: the DEM stage (contacts, velocity Verlet with rotation,
//!   sub-steps).
//!
//! Conventions: the normal `n` points from the other body (b, or the wall) to body a; the overlap
//! δ is positive in contact and negative across a gap; every force and torque is the one on a,
//! and the one on b is its exact negation. The DEM is three-dimensional.

pub mod contact;
pub mod params;
pub mod particle;
pub mod particle_walls;
pub mod placement;
pub mod restitution;
pub mod scheme;
pub mod simulation;
pub mod wall;
