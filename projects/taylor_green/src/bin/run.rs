//! `./run NAME STEP OUT`: run the Taylor–Green vortex from output STEP of NAME.

use clap::Parser;
use sphdem_mpi::driver::{exit_on_error, run, RunArgs};
use taylor_green::{Hooks, TaylorGreen};

/// Run the Taylor–Green vortex.
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    #[command(flatten)]
    run: RunArgs,
}

fn main() {
    let cli = Cli::parse();
    exit_on_error(
        "run",
        run::<TaylorGreen, _>(&cli.run, Hooks::new).map(|_| ()),
    );
}
