//! `setup` and `run` of a DEM project: the grains' step-0 restart (with the DEM constants as
//! field data), and the run that steps the DEM stage to MAXTIME with outputs (`.vtu`, `.pvd`,
//! Globals) and restarts on the schedule of MAXTIME/OUTSTEP. One process (threads inside it);
//! decomposing a DEM run over MPI ranks is not wired into these programs yet.

use super::{join_thread_pool, DriverError, Progress, RunArgs, SetupArgs};
use glam::DVec3;
use sphdem_core::dem::params::DemParams;
use sphdem_core::dem::particle::DemParticle;
use sphdem_core::dem::scheme::DemScheme;
use sphdem_core::dem::simulation::{DemHooks, DemSimulation};
use sphdem_core::dem::wall::Wall;
use sphdem_core::globals::Globals;
use sphdem_core::halo::SerialHalo;
use sphdem_core::params::Params;
use sphdem_io::restart::{read_restart, write_restart, Restart};
use sphdem_io::{naming, output, pvd, vtk};
use std::time::Instant;

/// A DEM simulation of scheme `S` from the restart `restart`, with the project's walls.
pub fn dem_simulation<S: DemScheme>(
    restart: Restart<DVec3, DemParticle>,
    walls: Vec<Wall>,
) -> Result<DemSimulation<S>, DriverError> {
    let dem = DemParams::<S::Law>::from_fields(|n| restart.extra(n).map(<[f64]>::to_vec))
        .map_err(|name| {
            DriverError::Usage(format!(
                "the restart holds no DEM constant {name}; it was not written by a DEM project's setup"
            ))
        })?;
    let halo = SerialHalo::new(restart.params.boundaries::<DVec3>());
    Ok(DemSimulation::new(
        restart.particles,
        restart.params,
        dem,
        walls,
        restart.globals,
        Box::new(halo),
    )?)
}

fn restart_of<S: DemScheme>(sim: &DemSimulation<S>) -> Restart<DVec3, DemParticle> {
    let mut r = Restart::new(
        sim.data.locals().to_vec(),
        sim.params.clone(),
        sim.globals().clone(),
        1,
    );
    r.extra = sim.dem.to_fields();
    r
}

/// Check the grains and constants (the same checks as `run`: overlaps, walls cutting grains, a
/// time step above t_c/10) and write the step-0 restart of `grains` under the name of `args`.
pub fn write_dem_initial<S: DemScheme>(
    args: &SetupArgs,
    grains: Vec<DemParticle>,
    params: Params,
    dem: DemParams<S::Law>,
    walls: Vec<Wall>,
) -> Result<DemSimulation<S>, DriverError> {
    super::refuse_multiple_ranks(
        "setup writes the initial files on one process",
        "run setup without mpirun",
    )?;
    super::require_parent_dir(&args.name)?;
    let path = naming::restart_vtu(&args.name, 0, 0);
    if path.exists() && !args.force {
        return Err(DriverError::Usage(format!(
            "{} exists; choose another NAME or pass --force to replace it",
            path.display()
        )));
    }
    let halo = SerialHalo::new(params.boundaries::<DVec3>());
    let sim = DemSimulation::<S>::new(
        grains,
        params,
        dem,
        walls,
        Globals::default(),
        Box::new(halo),
    )?;
    write_restart(&path, &restart_of(&sim))?;
    Ok(sim)
}

/// What a finished DEM run reports.
#[derive(Clone, Debug)]
pub struct DemReport {
    /// Steps taken.
    pub steps: u64,
    /// Number of grains.
    pub grains: usize,
    /// Wall-clock seconds spent stepping (excluding file output).
    pub step_seconds: f64,
    /// The last output number written.
    pub last_output: u64,
}

/// Run a DEM project as `run NAME STEP OUT` does: continue from restart `STEP` of `NAME` to
/// MAXTIME (or `--maxtime`), writing output k at time k·MAXTIME/OUTSTEP and a restart every
/// RESTART_EVERY_N_STEPS outputs; `hooks` are the project's.
pub fn run_dem<S: DemScheme>(
    args: &RunArgs,
    walls: Vec<Wall>,
    hooks: &mut impl DemHooks,
) -> Result<DemReport, DriverError> {
    super::refuse_multiple_ranks(
        "a DEM run is one process for now (threads inside it)",
        "run it without mpirun; --threads sets the threads",
    )?;
    let _ = join_thread_pool(None);
    let input = naming::restart_vtu(&args.input, args.step, 0);
    if !input.exists() {
        return Err(DriverError::Usage(format!(
            "{} not found: no restart at step {}; run ./setup {} first",
            input.display(),
            args.step,
            args.input
        )));
    }
    super::require_parent_dir(&args.output)?;
    let first_output = naming::output_vtu(&args.output, args.step + 1, 0);
    if first_output.exists() && !args.overwrite && args.output != args.input {
        return Err(DriverError::Usage(format!(
            "{} exists; pass --overwrite to replace that run, or choose another OUT",
            first_output.display()
        )));
    }
    let restart = read_restart::<DVec3, DemParticle>(&input)?;
    let mut sim = dem_simulation::<S>(restart, walls)?;
    let interval = sim.params.output_interval();
    let maxtime = args.maxtime.unwrap_or(sim.params.maxtime);
    let (t0, step0) = (sim.globals().time, sim.globals().step);
    let mut progress = Progress::new(t0, maxtime, step0, args.quiet);
    let mut series = Vec::new();
    let mut out = sim.globals().out_step;
    let mut seconds = 0.0;
    let eps = 1e-9 * sim.dem.dt;
    while sim.globals().time < maxtime - eps {
        let next = ((out + 1) as f64 * interval).min(maxtime);
        let start = Instant::now();
        while sim.globals().time < next - eps {
            let left = next - sim.globals().time;
            if left < sim.dem.dt * (1.0 + 1e-9) {
                sim.advance(left, hooks)?;
            } else {
                sim.step(hooks)?;
            }
            progress.update(sim.globals().time, sim.globals().step);
        }
        seconds += start.elapsed().as_secs_f64();
        out += 1;
        sim.data.globals.out_step = out;
        let t = sim.globals().time;
        let path = naming::output_vtu(&args.output, out, 0);
        let vtu = output::write_output(
            &path,
            vtk::Encoding::Raw,
            sim.data.locals(),
            t,
            |r| r,
            |v, _| v,
        )?;
        let pvtu = naming::output_pvtu(&args.output, out);
        vtk::write_pvtu(&pvtu, &vtu, &[naming::file_name(&path)])?;
        series.push((t, naming::file_name(&pvtu)));
        pvd::write_pvd(&naming::pvd(&args.output), &series)?;
        if out % sim.params.restart_every_n_steps.max(1) == 0 || t >= maxtime - eps {
            // a run restarted from this file starts with a full rebuild at these positions;
            // rebuilding here too keeps this run's sums in the order of the restarted one
            sim.data.rebuild()?;
            write_restart(
                &naming::restart_vtu(&args.output, out, 0),
                &restart_of(&sim),
            )?;
        }
    }
    progress.finish();
    Ok(DemReport {
        steps: sim.globals().step - step0,
        grains: sim.data.locals().len(),
        step_seconds: seconds,
        last_output: out,
    })
}
