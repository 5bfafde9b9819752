//! `./run NAME STEP OUT`: run the impact tests from output STEP of NAME.

use clap::Parser;
use dem_impacts::{walls, Impacts};
use sphdem_core::hooks::NoHooks;
use sphdem_mpi::driver::{exit_on_error, run_dem, RunArgs};

/// Run the impact tests.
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
        run_dem::<Impacts>(&cli.run, walls(), &mut NoHooks).map(|_| ()),
    );
}
