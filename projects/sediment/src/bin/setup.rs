//! `./setup NAME [--nx N] [--fluid F] [--maxtime T] [--outstep K]`: the water column and the
//! grain (seed section 6.2.2).

use clap::Parser;
use sediment::{dem_params, grain_box, grains, initial_fluid, params, walls, Case, Grain};
use sphdem_mpi::driver::{exit_on_error, write_coupled_initial, DriverError, SetupArgs};

/// Write the initial data of the settling grain.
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
    let case = &cli.case;
    let result = if case.nx < 6 {
        Err(DriverError::Usage(format!(
            "--nx {} is too small: use at least 6 fluid particles across the column",
            case.nx
        )))
    } else {
        write_coupled_initial::<Grain>(
            &cli.setup,
            initial_fluid(case),
            params(case),
            grains(),
            grain_box(case),
            dem_params(case.fluid),
            walls(),
        )
    };
    exit_on_error("setup", result);
}
