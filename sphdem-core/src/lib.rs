//! # sphdem-core: the SPH-DEM method
//!
//! The physics of sphdem, generic over the dimension (NDIM = 1, 2, 3, through [`vector::Vector`])
//! and over a compile-time [`scheme::Scheme`] that a project's `customConstants.rs` implements:
//! kernels, the equation of state, continuity, pressure and viscosity, the cell-grid neighbour
//! search, the [`halo::Halo`] abstraction with its serial implementation (periodic and mirror
//! boundaries), the DKD leapfrog integrator and the user API of the seed (`traverse`,
//! `neighbours_group`, `CustomSim`, `CustomOutput`).
//!
//! It is not: file input/output (`sphdem-io`), MPI (`sphdem-mpi`), or a command-line program.

pub mod boundary;
pub mod coupling;
pub mod cross;
pub mod data;
pub mod dem;
pub mod diagnostics;
pub mod error;
pub mod fields;
pub mod globals;
pub mod halo;
pub mod hooks;
pub mod huge_pages;
pub mod integrator;
pub mod kernel;
pub mod lanes;
pub mod neighbours;
pub mod params;
pub mod particle;
pub mod prefetch;
pub mod random;
pub mod scheme;
pub mod species;
pub mod sph;
pub mod timestep;
pub mod vector;

/// The names a project needs, in one `use`.
pub mod prelude {
    pub use crate::data::ParticleData;
    pub use crate::error::SimError;
    pub use crate::globals::Globals;
    pub use crate::halo::{Boundaries, Halo, SerialHalo};
    pub use crate::hooks::{CustomOutput, CustomSim, NoHooks};
    pub use crate::integrator::Simulation;
    pub use crate::neighbours::{Neighbour, Neighbours};
    pub use crate::params::Params;
    pub use crate::particle::{if_all, if_sph, if_sph_or_sph_boundary, Kind, Particle};
    pub use crate::scheme::Scheme;
    pub use crate::vector::{Vec1, Vector};
}
