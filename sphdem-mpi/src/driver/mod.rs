//! The `setup` and `run` programs of every project.

mod coupled;
mod dem;
mod error;
mod processes;
mod progress;
mod run;
mod setup;
mod threads;

pub use coupled::{grains_base, run_coupled, write_coupled_initial, CouplingSetup};
pub use dem::{dem_simulation, run_dem, write_dem_initial, DemReport, DemWalls};
pub use error::{exit_on_error, DriverError};
use processes::{refuse_multiple_ranks, Processes};
pub use progress::Progress;
pub use run::{restart_path, run, RunArgs, RunReport};
pub use setup::{write_initial, SetupArgs};
pub use threads::join_thread_pool;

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
