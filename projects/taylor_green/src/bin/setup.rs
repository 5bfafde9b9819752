//! `./setup NAME [--nx N] [--re R] ...`: the initial Taylor–Green lattice (seed section 3.2).

use clap::Parser;
use sphdem_mpi::driver::{exit_on_error, write_initial, SetupArgs};
use taylor_green::{initial_particles, params, Case};

/// Write the initial data of the Taylor–Green vortex.
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    #[command(flatten)]
    setup: SetupArgs,
    #[command(flatten)]
    case: Case,
}

fn main() {
    let cli = Cli::parse();
    let result = if cli.case.nx < 4 {
        Err(sphdem_mpi::driver::DriverError::Usage(format!(
            "--nx {} is too small: use at least 4 particles per side",
            cli.case.nx
        )))
    } else {
        write_initial(&cli.setup, initial_particles(&cli.case), params(&cli.case))
    };
    exit_on_error("setup", result);
}
