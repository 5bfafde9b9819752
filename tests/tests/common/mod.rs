//! Helpers shared by the integration tests: a fresh directory and the Taylor–Green drivers.

#![allow(dead_code)]

use sphdem_mpi::driver::{run, write_initial, DriverError, RunArgs, RunReport, SetupArgs};
use std::path::PathBuf;
use taylor_green::{initial_particles, params, Case, Hooks, TaylorGreen};

/// A new empty directory under the system's temporary directory.
pub fn fresh_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sphdem-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `setup` of the Taylor–Green case into `base`.
pub fn setup(base: &str, case: &Case) -> Result<(), DriverError> {
    let args = SetupArgs {
        name: base.to_string(),
        force: false,
    };
    write_initial(&args, initial_particles(case), params(case))
}

/// `run input step output` of the Taylor–Green case, quietly.
pub fn run_tg(input: &str, step: u64, output: &str) -> Result<RunReport, DriverError> {
    run_tg_with(input, step, output, false)
}

/// As [`run_tg`], choosing the output encoding.
pub fn run_tg_with(
    input: &str,
    step: u64,
    output: &str,
    base64: bool,
) -> Result<RunReport, DriverError> {
    let args = RunArgs {
        base64,
        ..run_args(input, step, output)
    };
    run::<TaylorGreen, _>(&args, Hooks::new)
}

/// The arguments of a quiet `run input step output` with every option at its default.
pub fn run_args(input: &str, step: u64, output: &str) -> RunArgs {
    RunArgs {
        input: input.to_string(),
        step,
        output: output.to_string(),
        maxtime: None,
        overwrite: false,
        quiet: true,
        base64: false,
        split: None,
    }
}

/// A path inside `dir` as a base name string.
pub fn base(dir: &std::path::Path, name: &str) -> String {
    dir.join(name).to_string_lossy().into_owned()
}
