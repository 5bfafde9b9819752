//! One error type for the programs, printed as one line.

use sphdem_core::error::SimError;
use sphdem_io::IoError;
use std::fmt;

/// Why `setup` or `run` stopped.
#[derive(Debug)]
pub enum DriverError {
    /// A file could not be read or written.
    Io(IoError),
    /// The simulation failed (blow-up, bad parameters).
    Sim(SimError),
    /// The command line asks for something impossible.
    Usage(String),
    /// Another rank reports the error (every rank found the same one).
    Reported,
}

impl fmt::Display for DriverError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DriverError::Io(e) => write!(f, "{e}"),
            DriverError::Sim(e) => write!(f, "{e}"),
            DriverError::Usage(m) => write!(f, "{m}"),
            DriverError::Reported => write!(f, "stopped; rank 0 reports why"),
        }
    }
}

impl std::error::Error for DriverError {}

impl From<IoError> for DriverError {
    fn from(e: IoError) -> Self {
        DriverError::Io(e)
    }
}
impl From<SimError> for DriverError {
    fn from(e: SimError) -> Self {
        DriverError::Sim(e)
    }
}

/// Print `error: …` on one line and exit with status 1 if `result` is an error. Under MPI only
/// the rank that found the error prints it.
pub fn exit_on_error<T>(program: &str, result: Result<T, DriverError>) -> T {
    match result {
        Ok(t) => t,
        Err(DriverError::Reported | DriverError::Sim(SimError::OtherRank)) => std::process::exit(1),
        Err(e) => {
            eprintln!("{program}: error: {e}");
            std::process::exit(1);
        }
    }
}
