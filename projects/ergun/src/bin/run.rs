//! `./run NAME STEP OUT`: run the fixed bed from output STEP of NAME.

use clap::Parser;
use sphdem_mpi::driver::{exit_on_error, RunArgs};

/// Run the fixed bed.
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    #[command(flatten)]
    run: RunArgs,
}

fn main() {
    let cli = Cli::parse();
    exit_on_error("run", ergun::run(&cli.run).map(|_| ()));
}
