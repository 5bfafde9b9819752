//! The DEM cases of the `sphdem` command: `validate dem_bounce` (apex heights against the
//! rigid-body e^(2n) h0 and against the contact-with-gravity reference) and `bench dem_settling`
//! (particle-steps/s of the settling bed on one thread and on all threads).

use dem_bounce::{exact_apex, reference_apexes, Apexes, Bounce};
use dem_settling::Settling;
use sphdem_core::hooks::NoHooks;
use sphdem_mpi::driver::{run_dem, write_dem_initial, DriverError, RunArgs, SetupArgs};
use std::path::Path;

fn run_args(init: &str, out: &str) -> RunArgs {
    RunArgs {
        input: init.into(),
        step: 0,
        output: out.into(),
        maxtime: None,
        overwrite: true,
        quiet: true,
        base64: false,
        split: None,
    }
}

/// The first five apexes of the bouncing sphere at restitution `e`: the relative error of each
/// against the reference; PASS when all are within `bound`.
pub fn validate_bounce(e: f64, dir: &Path, bound: f64) -> Result<bool, DriverError> {
    std::fs::create_dir_all(dir)
        .map_err(|err| DriverError::Usage(format!("{}: {err}", dir.display())))?;
    let case = dem_bounce::Case {
        restitution: e,
        ..Default::default()
    };
    let init = dir.join("bounce").to_string_lossy().into_owned();
    let out = dir.join("out").to_string_lossy().into_owned();
    write_dem_initial::<Bounce>(
        &SetupArgs {
            name: init.clone(),
            force: true,
        },
        dem_bounce::grains(),
        dem_bounce::params(&case),
        dem_bounce::dem_params(&case),
        dem_bounce::walls(),
    )?;
    let mut apexes = Apexes::default();
    let report = run_dem::<Bounce>(&run_args(&init, &out), dem_bounce::walls(), &mut apexes)?;
    let n = 5;
    if apexes.apexes.len() < n {
        return Err(DriverError::Usage(format!(
            "only {} bounces by t = {}; raise --maxtime",
            apexes.apexes.len(),
            case.maxtime
        )));
    }
    let reference = reference_apexes(&case, n);
    println!("DEM bounce, e = {e}, d = 1 mm, h0 = 10 d, t_c = 1e-4 s, dt = t_c/50");
    println!(
        "  apex   t (s)     gap (m)      e^(2n) h0    error    with gravity in contact   error"
    );
    let mut worst: f64 = 0.0;
    for (k, (t, h)) in apexes.apexes.iter().take(n).enumerate() {
        let rigid = exact_apex(e, k + 1);
        let err = h / reference[k] - 1.0;
        worst = worst.max(err.abs());
        println!(
            "  {:>4}  {t:.5}  {h:.5e}  {rigid:.5e}  {:+.3} %  {:.5e}               {:+.3} %",
            k + 1,
            100.0 * (h / rigid - 1.0),
            reference[k],
            100.0 * err
        );
    }
    println!(
        "  {} steps in {:.2} s; files in {}",
        report.steps,
        report.step_seconds,
        dir.display()
    );
    let ok = worst <= bound;
    println!(
        "  {} (largest error {:.3} % against the reference, bound {:.1} %)",
        if ok { "PASS" } else { "FAIL" },
        100.0 * worst,
        100.0 * bound
    );
    Ok(ok)
}

/// The settling bed (`--maxtime`, default 4 000 steps) on one thread and on all threads of the
/// pool; prints particle-steps/s of both and the speed-up.
pub fn bench_settling(maxtime: f64, layers: usize, dir: &Path) -> Result<(), DriverError> {
    std::fs::create_dir_all(dir)
        .map_err(|err| DriverError::Usage(format!("{}: {err}", dir.display())))?;
    let case = dem_settling::Case {
        maxtime,
        outstep: 1,
        layers,
        ..Default::default()
    };
    let init = dir.join("settle").to_string_lossy().into_owned();
    write_dem_initial::<Settling>(
        &SetupArgs {
            name: init.clone(),
            force: true,
        },
        dem_settling::grains(&case),
        dem_settling::params(&case),
        dem_settling::dem_params(),
        dem_settling::walls(),
    )?;
    let all = rayon::current_num_threads();
    let mut speeds = Vec::new();
    for threads in [1, all] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| DriverError::Usage(format!("cannot start {threads} threads: {e}")))?;
        let out = dir
            .join(format!("out{threads}"))
            .to_string_lossy()
            .into_owned();
        let report = pool.install(|| {
            run_dem::<Settling>(&run_args(&init, &out), dem_settling::walls(), &mut NoHooks)
        })?;
        let speed = report.grains as f64 * report.steps as f64 / report.step_seconds;
        println!(
            "dem_settling: {} grains, {} steps, {threads} thread(s): {:.2} s, {speed:.3e} particle-steps/s",
            report.grains, report.steps, report.step_seconds
        );
        speeds.push(speed);
    }
    println!("  speed-up on {all} threads: {:.2}x", speeds[1] / speeds[0]);
    Ok(())
}
