//! The `setup` and `run` programs of every project.

mod error;
mod progress;
mod run;
mod setup;

pub use error::{exit_on_error, DriverError};
pub use progress::Progress;
pub use run::{run, RunArgs, RunReport};
pub use setup::{write_initial, SetupArgs};

/// Stop at once, with one line saying how to rebuild, when started by `mpirun` with several ranks
/// in a build without MPI (rather than run P copies that write the same files).
pub fn refuse_unsupported_mpi_launch() -> Result<(), DriverError> {
    let size = ["OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "MPI_LOCALNRANKS"]
        .iter()
        .find_map(|k| std::env::var(k).ok())
        .and_then(|s| s.parse::<usize>().ok())
        .unwrap_or(1);
    if size > 1 {
        return Err(DriverError::Usage(format!(
            "started on {size} MPI ranks, but this build has no MPI support; run on one process, \
             or rebuild with `cargo build --features mpi` (needs libopenmpi-dev libclang-dev)"
        )));
    }
    Ok(())
}

/// The directory part of a base name must exist (files are never written into a missing one).
fn require_parent_dir(base: &str) -> Result<(), DriverError> {
    match std::path::Path::new(base).parent() {
        Some(dir) if !dir.as_os_str().is_empty() && !dir.is_dir() => {
            Err(DriverError::Usage(format!(
                "directory {} of {base:?} does not exist; create it first",
                dir.display()
            )))
        }
        _ => Ok(()),
    }
}
