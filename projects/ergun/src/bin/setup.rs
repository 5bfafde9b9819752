//! `./setup NAME [--re R] [--porosity E] [--nx N] [--maxtime T] [--outstep K]`: the bed and the
//! fluid in the profile of the imposed pressure drop.

use clap::Parser;
use ergun::{setup, Case};
use sphdem_mpi::driver::{exit_on_error, SetupArgs};

/// Write the initial data of the fixed bed.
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
