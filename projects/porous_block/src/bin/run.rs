//! `./run NAME STEP OUT`: run the porous block from output STEP of NAME.

use clap::Parser;
use porous_block::BlockScene;
use sphdem_mpi::driver::{exit_on_error, run_coupled, RunArgs};

/// Run the porous block.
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
        run_coupled(
            &cli.run,
            porous_block::walls,
            sediment::coupling::<BlockScene>,
        )
        .map(|_| ()),
    );
}
