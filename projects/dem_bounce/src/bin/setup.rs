//! `./setup NAME [--restitution E] [--maxtime T] [--outstep N]`: the sphere at its drop height.

use clap::Parser;
use dem_bounce::{dem_params, grains, params, walls, Bounce, Case};
use sphdem_mpi::driver::{exit_on_error, write_dem_initial, SetupArgs};

/// Write the initial data of the bouncing sphere.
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
    let result = write_dem_initial::<Bounce>(
        &cli.setup,
        grains(),
        params(&cli.case),
        dem_params(&cli.case),
        walls(),
    );
    exit_on_error("setup", result.map(|_| ()));
}
