//! `./setup NAME [--ny N]`: fluid at rest in the channel (seed section 3.2).

use clap::Parser;
use poiseuille::{initial_particles, params, Case};
use sphdem_mpi::driver::{exit_on_error, write_initial, DriverError, SetupArgs};

/// Write the initial data of the Poiseuille channel.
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
    let result = if cli.case.ny < 8 {
        Err(DriverError::Usage(format!(
            "--ny {} is too small: use at least 8 particles across the channel",
            cli.case.ny
        )))
    } else {
        write_initial(&cli.setup, initial_particles(&cli.case), params(&cli.case))
    };
    exit_on_error("setup", result);
}
