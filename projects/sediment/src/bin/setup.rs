//! `./setup NAME [--nx N] [--fluid F] [--maxtime T] [--outstep K]`: the water column and the
//! grain (seed section 6.2.2).

use clap::Parser;
use sediment::{setup, Case};
use sphdem_mpi::driver::{exit_on_error, SetupArgs};

/// Write the initial data of the settling grain.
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
    exit_on_error("setup", setup(&cli.setup, &cli.case));
}
