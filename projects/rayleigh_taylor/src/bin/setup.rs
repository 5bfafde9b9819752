//! `./setup NAME [--porosity E] [--nx N] [--fluid F] [--maxtime T] [--outstep K]`: the layer
//! and the column.

use clap::Parser;
use rayleigh_taylor::{setup, Case};
use sphdem_mpi::driver::{exit_on_error, SetupArgs};

/// Write the initial data of the grain layer.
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
