//! `./run NAME STEP OUT`: run the bouncing sphere from output STEP of NAME.

use clap::Parser;
use dem_bounce::{walls, Apexes, Bounce};
use sphdem_mpi::driver::{exit_on_error, run_dem, RunArgs};

/// Run the bouncing sphere.
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    #[command(flatten)]
    run: RunArgs,
}

fn main() {
    let cli = Cli::parse();
    let mut apexes = Apexes::default();
    exit_on_error("run", run_dem::<Bounce>(&cli.run, walls(), &mut apexes));
    for (n, (t, h)) in apexes.apexes.iter().enumerate() {
        println!("apex {}: t = {t:.5} s, gap {h:.6e} m", n + 1);
    }
}
