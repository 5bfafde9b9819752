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
    let top = sediment::custom_constants::RMAX[2] - sediment::custom_constants::DEM_RADIUS;
    let result = if case.nx < 6 {
        Err(DriverError::Usage(format!(
            "--nx {} is too small: use at least 6 fluid particles across the column",
            case.nx
        )))
    } else if !(case.height > sediment::custom_constants::DEM_RADIUS && case.height < top) {
        Err(DriverError::Usage(format!(
            "--height {} puts the grain outside the column; use a height in (R, 2L − R) = ({}, {top})",
            case.height,
            sediment::custom_constants::DEM_RADIUS
        )))
    } else if !(case.release >= 0.0 && case.release < case.maxtime()) {
        Err(DriverError::Usage(format!(
            "--release {} must lie in [0, MAXTIME = {})",
            case.release,
            case.maxtime()
        )))
    } else {
        write_coupled_initial::<Grain>(
            &cli.setup,
            initial_fluid(case),
            params(case),
            grains(case),
            grain_box(case),
            dem_params(case.fluid),
            walls(),
        )
    };
    exit_on_error("setup", result);
}
