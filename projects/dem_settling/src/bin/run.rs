//! `./run NAME STEP OUT`: run the settling bed from output STEP of NAME; prints the speed and
//! the packing fraction at the end.

use clap::Parser;
use dem_settling::{packing_fraction, walls, Settling};
use sphdem_core::hooks::NoHooks;

use sphdem_io::restart::read_restart_all;
use sphdem_mpi::driver::{exit_on_error, run_dem, DriverError, RunArgs};

/// Run the settling bed.
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    #[command(flatten)]
    run: RunArgs,
}

fn main() {
    let cli = Cli::parse();
    let report = exit_on_error("run", run_dem::<Settling>(&cli.run, walls(), &mut NoHooks));
    if report.rank != 0 {
        return;
    }
    let last = exit_on_error(
        "run",
        read_restart_all::<glam::DVec3, _>(&cli.run.output, report.last_output)
            .map_err(DriverError::from),
    );
    let speed = (report.grains as f64 * report.steps as f64) / report.step_seconds;
    println!(
        "{} grains on {} rank(s), {} steps in {:.2} s: {speed:.3e} particle-steps/s; packing fraction {:.3} at t = {:.4} s",
        report.grains,
        report.split.iter().product::<usize>(),
        report.steps,
        report.step_seconds,
        packing_fraction(&last.particles, last.params.rmax[0]),
        last.globals.time
    );
    println!("{}", report.phases());
}
