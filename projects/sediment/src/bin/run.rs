//! `./run NAME STEP OUT`: run the settling grain from output STEP of NAME.

use clap::Parser;
use sediment::{coupling, walls, Sediment};
use sphdem_mpi::driver::{exit_on_error, run_coupled, RunArgs};

/// Run the settling grain.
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
        run_coupled(&cli.run, |_| walls(), coupling::<Sediment>).map(|_| ()),
    );
}
