//! `sphdem compare pysph taylor_green --nx N`: PySPH's Taylor–Green example (EDAC scheme) and
//! sphdem's, the same nx, Re = 100 and end time t = 2, one after the other on one core, with
//! both speeds (particle-steps per second), both errors (relative error of max|v| against
//! max|v|(0)·e^(−8π²t/Re), at the end and the largest over the outputs, the same measure for
//! both) and the ratio of the speeds. Absolute speeds differ several times between machines of
//! one kind; the ratio of two codes run one after the other on the same core holds much better.
//!
//! PySPH 1.0b2 is installed with pip into a virtual environment under `target/pysph-venv` of the
//! workspace the first time (`python3 -m venv`, then `pip install --pre pysph==1.0b2`, which
//! builds PySPH with Cython: several minutes); later runs find it there.

use crate::{io_err, make_dir};
use sphdem_mpi::driver::DriverError;
use std::path::{Path, PathBuf};
use std::process::Command;
use taylor_green::{decay, Case};

/// The PySPH release compared with.
const PYSPH: &str = "pysph==1.0b2";

/// Python that runs PySPH's Taylor–Green example with the arguments it is given, then prints
/// the solver's run time (PySPH's own timing of the time loop, output writing included) and
/// iterations, and the time and max|v| of every output (as the example's post-processing
/// computes them, without its matplotlib plots), each line marked as ours.
const RUN_PYSPH: &str = r#"
import json, sys
import numpy as np
from pysph.examples.taylor_green import TaylorGreen
from pysph.solver.utils import iter_output
app = TaylorGreen(fname="taylor_green")
app.run(sys.argv[1:])
info = json.load(open(app.info_filename))
print("sphdem-compare", info["cpu_time"], app.solver.count)
for sd, fluid in iter_output(app.output_files, "fluid"):
    print("sphdem-compare", sd["t"], np.sqrt(fluid.u ** 2 + fluid.v ** 2).max())
"#;

/// One code's run: particle-steps per second and the errors of max|v|.
struct Outcome {
    particles: usize,
    steps: u64,
    seconds: f64,
    final_error: f64,
    worst_error: f64,
}

impl Outcome {
    fn speed(&self) -> f64 {
        self.particles as f64 * self.steps as f64 / self.seconds
    }

    /// From output times `t` and max|v| at them, with viscosity `nu`.
    fn from_decay(
        particles: usize,
        steps: u64,
        seconds: f64,
        t: &[f64],
        v: &[f64],
        nu: f64,
    ) -> Self {
        let err: Vec<f64> = t
            .iter()
            .zip(v)
            .map(|(t, x)| x / (v[0] * taylor_green::exact_decay(*t, nu)) - 1.0)
            .collect();
        Outcome {
            particles,
            steps,
            seconds,
            final_error: err.last().copied().unwrap_or(f64::NAN),
            worst_error: err.iter().skip(1).fold(0.0, |m, e| m.max(e.abs())),
        }
    }
}

/// Run `command`, its output going to the terminal; an error naming `what` and the fix if it
/// cannot start or fails.
fn run(command: &mut Command, what: &str, fix: &str) -> Result<(), DriverError> {
    let status = command
        .status()
        .map_err(|e| DriverError::Usage(format!("cannot run {what} ({e}); {fix}")))?;
    if !status.success() {
        return Err(DriverError::Usage(format!(
            "{what} failed ({status}); {fix}"
        )));
    }
    Ok(())
}

/// The virtual environment with PySPH, made and filled if it is not there yet.
fn install() -> Result<PathBuf, DriverError> {
    let venv = Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/pysph-venv");
    let python = venv.join("bin/python");
    if !python.exists() {
        eprintln!("compare: python3 -m venv {}", venv.display());
        run(
            Command::new("python3").arg("-m").arg("venv").arg(&venv),
            "python3 -m venv",
            "install python3 and its venv module (Debian: apt-get install python3-venv python3-dev)",
        )?;
    }
    eprintln!("compare: pip install --pre {PYSPH} (the first time builds PySPH: several minutes)");
    run(
        Command::new(&python).args([
            "-m",
            "pip",
            "install",
            "--disable-pip-version-check",
            "--quiet",
            "--pre",
            PYSPH,
        ]),
        "pip install --pre pysph==1.0b2",
        "it needs PyPI, a C++ compiler and the Python headers (apt-get install g++ python3-dev)",
    )?;
    Ok(python)
}

/// PySPH's Taylor–Green, EDAC, at `nx`, Re = `re`, to `tf`, on one core, output in `out`.
fn pysph(python: &Path, nx: usize, re: f64, tf: f64, out: &Path) -> Result<Outcome, DriverError> {
    eprintln!("compare: PySPH taylor_green --scheme edac --nx {nx} --re {re} --tf {tf} (one core)");
    let _ = std::fs::remove_dir_all(out);
    // about 20 outputs: EDAC's dt here is 0.25 h / (c + U) with h = Δx, c = 10 U
    let pfreq = (tf / (0.25 / nx as f64 / 11.0) / 20.0).ceil() as u64;
    let text = Command::new(python)
        .args(["-c", RUN_PYSPH, "--scheme", "edac", "--quiet"])
        .args([
            "--nx",
            &nx.to_string(),
            "--re",
            &re.to_string(),
            "--tf",
            &tf.to_string(),
        ])
        .args(["--pfreq", &pfreq.to_string()])
        .arg("-d")
        .arg(out)
        .env("OMP_NUM_THREADS", "1")
        .stderr(std::process::Stdio::inherit())
        .output()
        .map_err(|e| io_err(python, format!("cannot run PySPH: {e}")))?;
    if !text.status.success() {
        return Err(io_err(
            out,
            format!(
                "PySPH's taylor_green failed ({}); see its messages above",
                text.status
            ),
        ));
    }
    let text = String::from_utf8_lossy(&text.stdout);
    let bad = || {
        io_err(
            out,
            format!("PySPH printed what this tool cannot read: {text:?}"),
        )
    };
    let mut lines = text
        .lines()
        .filter_map(|l| l.strip_prefix("sphdem-compare "));
    let head: Vec<f64> = lines
        .next()
        .ok_or_else(bad)?
        .split_whitespace()
        .map(|x| x.parse().map_err(|_| bad()))
        .collect::<Result<_, _>>()?;
    let (mut t, mut v) = (Vec::new(), Vec::new());
    for line in lines {
        let mut xs = line
            .split_whitespace()
            .map(|x| x.parse::<f64>().map_err(|_| bad()));
        t.push(xs.next().ok_or_else(bad)??);
        v.push(xs.next().ok_or_else(bad)??);
    }
    if head.len() != 2 || t.len() < 2 {
        return Err(bad());
    }
    let nu = 1.0 / re;
    Ok(Outcome::from_decay(
        nx * nx,
        head[1] as u64,
        head[0],
        &t,
        &v,
        nu,
    ))
}

/// sphdem's Taylor–Green at `nx` on one thread, in memory (as `bench`).
fn sphdem(nx: usize) -> Result<(Outcome, f64, f64), DriverError> {
    let case = Case {
        nx,
        ..Default::default()
    };
    eprintln!(
        "compare: sphdem taylor_green --nx {nx} --re {} (one thread)",
        case.re
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .map_err(|e| DriverError::Usage(format!("cannot start a thread: {e}")))?;
    let d = pool.install(|| decay(&case, case.outstep as usize))?;
    let nu = taylor_green::params(&case).viscosity;
    let outcome = Outcome::from_decay(d.particles, d.steps, d.step_seconds, &d.time, &d.max_v, nu);
    Ok((outcome, case.re, case.maxtime))
}

/// The CPU model, as `lscpu` names it.
fn cpu_model() -> String {
    Command::new("lscpu")
        .output()
        .ok()
        .and_then(|o| {
            String::from_utf8_lossy(&o.stdout)
                .lines()
                .find_map(|l| l.strip_prefix("Model name:").map(|m| m.trim().to_string()))
        })
        .unwrap_or_else(|| "unknown CPU".into())
}

/// Run both and print the comparison.
pub fn pysph_taylor_green(nx: usize, dir: &Path) -> Result<(), DriverError> {
    make_dir(dir)?;
    let python = install()?;
    let (ours, re, tf) = sphdem(nx)?;
    let theirs = pysph(&python, nx, re, tf, &dir.join("pysph_taylor_green"))?;
    println!(
        "Taylor–Green vortex, Re = {re}, nx = {nx} ({} particles), t = {tf}, one core of {}",
        nx * nx,
        cpu_model()
    );
    println!(
        "{:<20} {:>7} {:>9} {:>14} {:>12} {:>18}",
        "code", "steps", "time (s)", "part-steps/s", "err(t = 2)", "max|err| over run"
    );
    for (name, o) in [("sphdem", &ours), ("PySPH 1.0b2 EDAC", &theirs)] {
        println!(
            "{name:<20} {:>7} {:>9.2} {:>14.3e} {:>+11.3}% {:>17.3}%",
            o.steps,
            o.seconds,
            o.speed(),
            100.0 * o.final_error,
            100.0 * o.worst_error
        );
    }
    println!(
        "speed ratio sphdem / PySPH: {:.2} (particle-steps per second); time to t = {tf}: {:.2}× shorter",
        ours.speed() / theirs.speed(),
        theirs.seconds / ours.seconds
    );
    Ok(())
}
