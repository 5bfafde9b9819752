//! `sphdem scale taylor_green`: strong scaling under MPI. Builds the project's programs with
//! `--features mpi` (release), writes one initial state, runs it on each number of ranks (one
//! thread per rank, each count several times, interleaved, the fastest run counting: the machine's
//! speed drifts) and reads every rank's Globals file: wall time per step, parallel efficiency
//! T(1) / (P·T(P)), and the fraction of each rank's step spent in halo operations (exchange plus
//! waiting for slower ranks).

use super::{io_err, make_dir};
use sphdem_io::{globals_file, naming};
use sphdem_mpi::driver::DriverError;
use sphdem_mpi::launcher::{mpirun, succeed};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

/// Build `package`'s programs with MPI in release mode and return the target directory.
fn build(package: &str) -> Result<PathBuf, DriverError> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    eprintln!("scale: cargo build --release -p {package} --features mpi");
    let status = Command::new(&cargo)
        .args(["build", "--release", "-p", package, "--features", "mpi"])
        .status()
        .map_err(|e| DriverError::Usage(format!("cannot run {cargo}: {e}")))?;
    if !status.success() {
        return Err(DriverError::Usage(format!(
            "building {package} with --features mpi failed; install libopenmpi-dev libclang-dev"
        )));
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    Ok(std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"))
        .join("release"))
}

fn finish(mut command: Command, what: &str) -> Result<(), DriverError> {
    succeed(&mut command, Duration::from_secs(3600))
        .map(|_| ())
        .map_err(|e| DriverError::Usage(format!("{what}: {e}")))
}

/// What one rank's Globals file says about the run: (steps, step seconds, halo seconds).
fn rank_timing(out: &str, rank: usize) -> Result<(f64, f64, f64), DriverError> {
    let path = naming::globals(out, rank);
    let table = globals_file::read_table(&path)?;
    let last = |name: &str| -> Result<f64, DriverError> {
        let (first, last) = table
            .column(name)
            .and_then(|c| Some((*c.first()?, *c.last()?)))
            .ok_or_else(|| io_err(&path, format!("no column {name}")))?;
        Ok(last - first)
    };
    Ok((last("step")?, last("wt_step")?, last("wt_halo")?))
}

/// One run on some number of ranks.
#[derive(Clone, Debug)]
struct Measured {
    steps: f64,
    /// Wall seconds per step on rank 0.
    per_step: f64,
    /// Share of the step in halo operations, mean and max over ranks.
    halo_mean: f64,
    halo_max: f64,
}

/// Run `init` on `p` ranks and read the timings of every rank's Globals file.
fn measure(bin: &Path, init: &str, dir: &Path, p: usize) -> Result<Measured, DriverError> {
    let out = dir.join(format!("ranks{p}")).to_string_lossy().into_owned();
    let mut run = mpirun(p, 1, &bin.join("taylor_green-run"));
    run.args([init, "0", &out, "--quiet", "--overwrite"]);
    finish(run, &format!("the run on {p} ranks"))?;
    let timings = (0..p)
        .map(|r| rank_timing(&out, r))
        .collect::<Result<Vec<_>, _>>()?;
    let (steps, seconds, _) = timings[0];
    let fractions: Vec<f64> = timings.iter().map(|&(_, s, h)| h / s.max(1e-12)).collect();
    Ok(Measured {
        steps,
        per_step: seconds / steps.max(1.0),
        halo_mean: fractions.iter().sum::<f64>() / p as f64,
        halo_max: fractions.iter().copied().fold(0.0, f64::max),
    })
}

/// Run the strong-scaling measurement of Taylor–Green at `nx` on each entry of `ranks`, each
/// `repeat` times (the fastest run counts).
pub fn scale(
    nx: usize,
    ranks: &[usize],
    steps: usize,
    repeat: usize,
    dir: &Path,
) -> Result<(), DriverError> {
    make_dir(dir)?;
    let bin = build("taylor_green")?;
    let init = dir.join("tg").to_string_lossy().into_owned();
    // one output after ~`steps` steps: dt ≈ 0.6 h / (2c) with h = 2/nx, c = 10
    let dt = 0.6 * (2.0 / nx as f64) / 20.0;
    let maxtime = format!("{:.6e}", dt * steps as f64);
    let mut setup = Command::new(bin.join("taylor_green-setup"));
    setup.arg(&init).args(["--nx", &nx.to_string(), "--force"]);
    setup.args(["--maxtime", &maxtime, "--outstep", "1"]);
    finish(setup, "setup")?;

    let csv_path = dir.join("scale_taylor_green.csv");
    let mut csv = csv::Writer::from_path(&csv_path).map_err(|e| io_err(&csv_path, e))?;
    let header = [
        "ranks",
        "steps",
        "seconds_per_step",
        "efficiency",
        "halo_fraction_mean",
        "halo_fraction_max",
    ];
    csv.write_record(header).map_err(|e| io_err(&csv_path, e))?;
    println!(
        "Taylor-Green nx = {nx} ({} particles), one thread per rank, {} cores on this machine, \
         fastest of {repeat} runs each",
        nx * nx,
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    println!(
        "{:>5} {:>6} {:>12} {:>10} {:>11} {:>10}",
        "ranks", "steps", "s / step", "efficiency", "halo mean", "halo max"
    );
    // Each rank count runs `repeat` times, the counts interleaved so that a slow spell of the
    // machine hits all of them alike; the fastest run of each count is reported.
    let mut best: Vec<Option<Measured>> = vec![None; ranks.len()];
    for _ in 0..repeat.max(1) {
        for (slot, &p) in best.iter_mut().zip(ranks) {
            let m = measure(&bin, &init, dir, p)?;
            if slot.as_ref().is_none_or(|b| m.per_step < b.per_step) {
                *slot = Some(m);
            }
        }
    }
    let mut t1 = None;
    let mut points = Vec::new();
    for (m, &p) in best.iter().flatten().zip(ranks) {
        let base = *t1.get_or_insert(m.per_step * p as f64);
        let efficiency = base / (p as f64 * m.per_step);
        points.push(crate::figures::ScalePoint {
            ranks: p,
            speed_up: base / m.per_step,
            efficiency,
        });
        println!(
            "{p:>5} {:>6} {:>12.4e} {:>9.1}% {:>10.1}% {:>9.1}%",
            m.steps,
            m.per_step,
            100.0 * efficiency,
            100.0 * m.halo_mean,
            100.0 * m.halo_max
        );
        let row = [
            p as f64,
            m.steps,
            m.per_step,
            efficiency,
            m.halo_mean,
            m.halo_max,
        ];
        csv.write_record(row.iter().map(|x| format!("{x:.6e}")))
            .map_err(|e| io_err(&csv_path, e))?;
    }
    csv.flush().map_err(|e| io_err(&csv_path, e))?;
    let png = dir.join("scale_taylor_green.png");
    let title = format!(
        "Taylor–Green vortex, nx = {nx} ({} particles): strong scaling, fastest of {repeat} runs",
        nx * nx
    );
    crate::figures::scale(&png, &title, &points)?;
    println!("csv: {}\nplot: {}", csv_path.display(), png.display());
    Ok(())
}
