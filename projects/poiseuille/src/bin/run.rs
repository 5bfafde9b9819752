//! `./run NAME STEP OUT`: run the Poiseuille channel from output STEP of NAME.

use clap::Parser;
use poiseuille::{Channel, Hooks};
use sphdem_mpi::driver::{exit_on_error, run, RunArgs};

/// Run the Poiseuille channel.
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    #[command(flatten)]
    run: RunArgs,
}

fn main() {
    let cli = Cli::parse();
    exit_on_error("run", run::<Channel, _>(&cli.run, Hooks::new).map(|_| ()));
}
