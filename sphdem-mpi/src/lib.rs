//! # sphdem-mpi: decomposition and the `setup` / `run` drivers
//!
//! - [`decomposition`]: `split_domain`, the regular grid of sub-domains and their neighbour tables
//!   (seed section 3.2.2);
//! - `mpi_halo` (feature `mpi`): the halo between ranks; `wire`: particles as messages;
//! - [`launcher`]: `mpirun` from Rust, for tests and tools;
//! - [`driver`]: what every project's `setup` and `run` binaries do: parse the command line, read
//!   and write the files of seed section 5 through `sphdem-io`, step the simulation with progress
//!   and ETA, and turn every failure into one clear line.
//!
//! The MPI halo (rsmpi, behind the `mpi` feature) implements `sphdem_core::halo::Halo` between
//! ranks; without the feature the drivers run on one process with `SerialHalo`, and refuse to start
//! under `mpirun` with more than one rank rather than run P independent copies.

pub mod decomposition;
pub mod driver;
pub mod launcher;
#[cfg(feature = "mpi")]
pub mod mpi_halo;
#[cfg(feature = "mpi")]
pub mod wire;
