//! `./setup NAME [--restitution E] [--friction MU]`: the head-on pair and the row of oblique
//! impacts.

use clap::Parser;
use dem_impacts::{dem_params, grains, params, walls, Case, Impacts};
use sphdem_mpi::driver::{exit_on_error, write_dem_initial, SetupArgs};

/// Write the initial data of the impact tests.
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
    let result = write_dem_initial::<Impacts>(
        &cli.setup,
        grains(),
        params(&cli.case),
        dem_params(&cli.case),
        walls(),
    );
    exit_on_error("setup", result.map(|_| ()));
}
