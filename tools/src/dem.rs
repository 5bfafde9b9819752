//! The DEM cases of the `sphdem` command: `validate dem_bounce` (apex heights against the
//! rigid-body e^(2n) h0 and against the contact-with-gravity reference), `validate dem_impacts`
//! (head-on and oblique impacts against the rigid-body Coulomb solution) and
//! `bench dem_settling` (particle-steps/s of the settling bed on one thread and on all threads).

use crate::figures;
use dem_bounce::{exact_apex, reference_apexes, Apexes, Bounce};
use dem_impacts::Impacts;
use dem_settling::Settling;
use glam::DVec3;
use sphdem_core::dem::particle::DemParticle;
use sphdem_core::hooks::NoHooks;
use sphdem_io::restart::read_restart_all;
use sphdem_mpi::driver::{run_dem, write_dem_initial, DriverError, SetupArgs};
use std::path::Path;

/// The first five apexes of the bouncing sphere at restitution `e` (fewer where the sphere
/// comes to rest sooner) against e^(2n) h0 and the reference with gravity in contact; PASS when
/// every bounce's restitution √(h_n/h_(n−1)) is within 1e-3 of the reference's.
pub fn validate_bounce(e: f64, dir: &Path) -> Result<bool, DriverError> {
    std::fs::create_dir_all(dir)
        .map_err(|err| DriverError::Usage(format!("{}: {err}", dir.display())))?;
    // long enough for five bounces: the fall t0 = √(2 h0/g), then flights of 2 eⁿ t0
    let t0 = (2.0 * dem_bounce::custom_constants::DROP_HEIGHT / 9.81).sqrt();
    let flights: f64 = (1..=5).map(|n| 2.0 * e.powi(n)).sum();
    let case = dem_bounce::Case {
        restitution: e,
        maxtime: (t0 * (1.0 + flights) * 1.05).max(dem_bounce::custom_constants::MAXTIME),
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
    let report = run_dem::<Bounce>(
        &crate::run_from_start(&init, &out, true),
        dem_bounce::walls(),
        &mut apexes,
    )?;
    // five apexes, or as many as the reference has before the sphere comes to rest
    let reference = reference_apexes(&case, 5);
    let n = reference.len();
    if apexes.apexes.len() < n || n < 2 {
        return Err(DriverError::Usage(format!(
            "{} bounces by t = {} ({} expected); raise --maxtime",
            apexes.apexes.len(),
            case.maxtime,
            n
        )));
    }
    println!("DEM bounce, e = {e}, d = 1 mm, h0 = 10 d, t_c = 1e-4 s, dt = t_c/50");
    println!(
        "  apex   t (s)     gap (m)      e^(2n) h0    error     reference   error     bounce e    reference e"
    );
    let mut worst: f64 = 0.0;
    let mut bounces = Vec::new();
    let h0 = dem_bounce::custom_constants::DROP_HEIGHT;
    let (mut last, mut last_ref) = (h0, h0);
    for (k, (t, h)) in apexes.apexes.iter().take(n).enumerate() {
        let rigid = exact_apex(e, k + 1);
        // the restitution of this bounce, from the apexes before and after it
        let (e_k, e_ref) = ((h / last).sqrt(), (reference[k] / last_ref).sqrt());
        worst = worst.max((e_k - e_ref).abs());
        println!(
            "  {:>4}  {t:.5}  {h:.5e}  {rigid:.5e}  {:+.3} %  {:.5e}  {:+.3} %  {e_k:.6}    {e_ref:.6}",
            k + 1,
            100.0 * (h / rigid - 1.0),
            reference[k],
            100.0 * (h / reference[k] - 1.0),
        );
        bounces.push(figures::Bounce {
            apex: (*h, reference[k], rigid),
            restitution: (e_k, e_ref),
        });
        (last, last_ref) = (*h, reference[k]);
    }
    let png = dir.join("dem_bounce_apexes.png");
    figures::dem_bounce(
        &png,
        &format!("DEM sphere bouncing on a floor, d = 1 mm, h₀ = 10 d, e = {e}"),
        e,
        &bounces,
    )?;
    println!("  plot: {}", png.display());
    println!(
        "  {} steps in {:.2} s; files in {}",
        report.steps,
        report.step_seconds,
        dir.display()
    );
    let ok = worst < 1e-3;
    println!(
        "  {} (largest error of a bounce's restitution against the reference {worst:.1e}, bound 1e-3)",
        if ok { "PASS" } else { "FAIL" },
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
            run_dem::<Settling>(
                &crate::run_from_start(&init, &out, true),
                dem_settling::walls(),
                &mut NoHooks,
            )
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

/// The impact tests at restitution `e` and friction `mu`: the head-on pair's rebound against e
/// (and, at e = 1, its kinetic energy), and the oblique sweep against the rigid-body Coulomb
/// solution, with a plot; PASS when e is within 1e-3 and every sliding impact's rebound
/// velocity, spin and angle within 1 %.
pub fn validate_impacts(e: f64, mu: f64, dir: &Path) -> Result<bool, DriverError> {
    std::fs::create_dir_all(dir)
        .map_err(|err| DriverError::Usage(format!("{}: {err}", dir.display())))?;
    let case = dem_impacts::Case {
        restitution: e,
        friction: mu,
        ..Default::default()
    };
    let init = dir.join("impacts").to_string_lossy().into_owned();
    let out = dir.join("out").to_string_lossy().into_owned();
    write_dem_initial::<Impacts>(
        &SetupArgs {
            name: init.clone(),
            force: true,
        },
        dem_impacts::grains(),
        dem_impacts::params(&case),
        dem_impacts::dem_params(&case),
        dem_impacts::walls(),
    )?;
    let report = run_dem::<Impacts>(
        &crate::run_from_start(&init, &out, true),
        dem_impacts::walls(),
        &mut NoHooks,
    )?;
    let last = read_restart_all::<DVec3, DemParticle>(&out, report.last_output)?;
    let (rebound, energy, sweep) = dem_impacts::outcomes(&last.particles, &case);
    let e_pair = dem_impacts::pair_restitution(&case);
    println!("DEM impacts (Chung & Ooi 2011), wall e = {e}, μ = {mu}, v = 0.4 m/s, d = 1 mm, dt = t_c/50");
    println!(
        "  head-on pair: rebound speed / impact speed {rebound:.6} (its e = {e_pair:.6}, error {:+.1e}); kinetic energy after / before {energy:.6} (e² = {:.6}, error {:+.1e})",
        rebound - e_pair,
        e_pair * e_pair,
        energy - e_pair * e_pair
    );
    println!("  θ (°)  regime    v_t' (m/s)  rigid      ω'R (m/s)   rigid      rebound (°)  rigid");
    let mut worst: f64 = 0.0;
    for o in &sweep {
        if o.sliding {
            for (m, x) in [o.vt, o.spin, o.rebound_deg] {
                worst = worst.max((m / x - 1.0).abs());
            }
        }
        println!(
            "  {:5.1}  {:8}  {:+.4e}  {:+.4e}  {:+.4e}  {:+.4e}  {:+7.2}      {:+7.2}",
            o.theta_deg,
            if o.sliding { "sliding" } else { "sticking" },
            o.vt.0,
            o.vt.1,
            o.spin.0,
            o.spin.1,
            o.rebound_deg.0,
            o.rebound_deg.1
        );
    }
    let png = dir.join("dem_impacts_rebound.png");
    let speed = dem_impacts::custom_constants::SPEED;
    let points: Vec<figures::Impact> = sweep
        .iter()
        .map(|o| figures::Impact {
            theta: o.theta_deg,
            rebound: o.rebound_deg,
            spin: (o.spin.0 / speed, o.spin.1 / speed),
        })
        .collect();
    figures::dem_impacts(
        &png,
        &format!(
            "Oblique DEM impacts on a wall (Chung & Ooi 2011), e = {e}, μ = {mu}, v = {speed} m/s"
        ),
        &points,
    )?;
    println!("  plot: {}", png.display());
    let ok =
        (rebound - e_pair).abs() < 1e-3 && (energy - e_pair * e_pair).abs() < 1e-3 && worst < 0.01;
    println!(
        "  {} (head-on e and energy within 1e-3; sliding impacts within {:.3} % of the rigid body, bound 1 %)",
        if ok { "PASS" } else { "FAIL" },
        100.0 * worst
    );
    Ok(ok)
}
