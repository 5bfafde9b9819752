//! `./run NAME STEP OUT`: run the grain layer from output STEP of NAME.

use clap::Parser;
use sphdem_mpi::driver::{exit_on_error, RunArgs};

/// Run the grain layer.
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    #[command(flatten)]
    run: RunArgs,
}

fn main() {
    let cli = Cli::parse();
    exit_on_error("run", rayleigh_taylor::run(&cli.run).map(|_| ()));
}
