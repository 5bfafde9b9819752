//! Discrete element method: contact laws, walls and the restitution helpers.
//!
//! Pure, stateless building blocks of DEM contact physics for spheres in 3D (`glam::DVec3`, f64):
//!
//! - [`contact`]: the kinematics of a sphere–sphere or sphere–wall contact ([`contact::Contact`])
//!   and the force laws that act on it: normal laws behind [`contact::NormalLaw`] (linear
//!   spring–dashpot, Hertz–Mindlin, lubrication), the Cundall–Strack tangential spring with
//!   Coulomb friction and the constant-torque rolling resistance;
//! - [`restitution`]: conversions between the stiffness and damping of the linear spring–dashpot
//!   and its collision time and coefficient of restitution;
//! - [`wall`]: the wall primitives a project declares (planes, cylinders) and their overlap with a
//!   sphere.
//!
//! Conventions: the normal `n` points from the other body (b, or the wall) to body a; the overlap
//! δ is positive in contact and negative across a gap; every force and torque is the one on a,
//! and the one on b is its exact negation.
//!
//! The integrator that stores the particles, finds the pairs, keeps the tangential springs and
//! sums the forces is not here.

pub mod contact;
pub mod restitution;
pub mod wall;
