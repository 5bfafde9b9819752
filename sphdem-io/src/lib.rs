//! # sphdem-io: the files of seed section 5
//!
//! - `BDDDDD_NN.vtu` and `BDDDDD.pvtu`: outputs (Float32 arrays, VTK XML, appended raw binary);
//! - `BRestartDDDDD_NN.vtu`: restarts, every evolving quantity in Float64, positions included, with
//!   the run's parameters and globals as field data, so a restart continues bit for bit;
//! - `BGlobalsNN.dat`: one space-separated line per output, the first line names the columns;
//! - `BDomainNN.dat`: the extent of each rank's sub-domain and its neighbours;
//! - `B.pvd`: the whole output series for ParaView.
//!
//! Every file is written to a temporary name and renamed, so a crash never leaves a truncated file;
//! the Globals file is appended one line per output with a single write (readers skip a cut line).
//! This crate knows nothing of MPI or of the integrator.

pub mod atomic;
pub mod domain_file;
pub mod error;
pub mod globals_file;
pub mod naming;
pub mod output;
pub mod pvd;
pub mod restart;
pub mod vtk;

pub use error::IoError;
