//! Errors of the method: values, never panics (DESIGN.md, "Errors are values").

use std::fmt;

/// Why a simulation cannot go on.
#[derive(Clone, Debug, PartialEq)]
pub enum SimError {
    /// A particle's state is NaN or infinite, or it left the domain: the run has blown up.
    BlowUp {
        /// The step at which it was detected.
        step: u64,
        /// The simulated time.
        time: f64,
        /// The tag of the first offending particle.
        tag: u64,
        /// What is wrong with it.
        what: String,
    },
    /// The parameters cannot describe a valid simulation.
    Config(String),
    /// Another MPI rank stopped the run; that rank reports why.
    OtherRank,
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::BlowUp {
                step,
                time,
                tag,
                what,
            } => write!(
                f,
                "simulation blew up at step {step}, time {time:.6e}: particle tag {tag} {what}; \
                 reduce the timestep (CFL factor) or check the initial state"
            ),
            SimError::Config(msg) => write!(f, "invalid parameters: {msg}"),
            SimError::OtherRank => write!(
                f,
                "stopped because another MPI rank failed (it reports why)"
            ),
        }
    }
}

impl std::error::Error for SimError {}
