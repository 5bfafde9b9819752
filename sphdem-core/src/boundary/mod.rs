//! Walls made of particles (seed section 3.1.2; issue 13): the seed's `sphBoundary` kind as
//! dummy particles whose pressure and velocity are extrapolated from the fluid (Adami, Hu &
//! Adams 2012, [`dummy`]), its `boundary` kind as particles that repel the fluid (Monaghan &
//! Kajtar 2009, [`repulsive`], or the seed's own force along per-particle wall normals,
//! [`normal_repulsion`]), and the generators that lay them out in as many layers as the
//! kernel reaches ([`generators`]).
//!
//! Wall particles live in the fluid's container, as particles of kind
//! [`crate::particle::Kind::SphBoundary`]: they take part in exactly the fluid's sums, with the
//! fluid's cutoff, cell grid, lists and ghosts, so a container of their own would only turn
//! every fluid term into a cross-species sum over the same cells.

pub mod clearance;
pub mod dummy;
pub mod generators;
pub mod normal_repulsion;
pub mod repulsive;

pub use clearance::check_clearance;
pub use dummy::WallExtrapolation;
pub use generators::{
    boundary_box, boundary_line, boundary_particles, box_walls, check_wall_layers, circle_walls,
    cylinder_walls, line_walls, plane_walls, wall_layers, wall_particles, FluidSide,
};
pub use normal_repulsion::NormalRepulsion;
pub use repulsive::Repulsion;

/// The force of the seed's `boundary` particles on the fluid (the scheme's `REPULSIVE_WALLS`).
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum BoundaryForce {
    /// Monaghan & Kajtar's (2009) force along r_ak, no normals needed ([`repulsive`]).
    MonaghanKajtar(Repulsion),
    /// The seed's force along each boundary particle's wall normal ([`normal_repulsion`]).
    Normal(NormalRepulsion),
}
