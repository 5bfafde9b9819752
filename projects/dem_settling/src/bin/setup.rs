//! `./setup NAME [--maxtime T] [--outstep N] [--layers K]`: the lattice of grains.

use clap::Parser;
use dem_settling::{dem_params, grains, params, walls, Case, Settling};
use sphdem_mpi::driver::{exit_on_error, write_dem_initial, SetupArgs};

/// Write the initial data of the settling bed.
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
    let result = write_dem_initial::<Settling>(
        &cli.setup,
        grains(&cli.case),
        params(&cli.case),
        dem_params(),
        walls(),
    );
    exit_on_error("setup", result.map(|_| ()));
}
