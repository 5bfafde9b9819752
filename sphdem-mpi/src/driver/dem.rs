//! `setup` and `run` of a DEM project: the grains' step-0 restart (with the DEM constants as
//! field data), and the run that steps the DEM stage to MAXTIME with outputs (`.vtu`, `.pvtu`,
//! `.pvd`) and restarts on the schedule of MAXTIME/OUTSTEP, on any number of MPI ranks (the box
//! split as for the fluid; the grains migrate and have ghosts through their own halo).

use super::run::{agreed_over, check_names};
use super::{join_thread_pool, DriverError, Processes, Progress, RunArgs, SetupArgs};
use crate::decomposition::owner;
use glam::DVec3;
use sphdem_core::dem::params::DemParams;
use sphdem_core::dem::particle::DemParticle;
use sphdem_core::dem::particle_walls::WallParticle;
use sphdem_core::dem::scheme::DemScheme;
use sphdem_core::dem::simulation::{DemHooks, DemSimulation};
use sphdem_core::dem::wall::Wall;
use sphdem_core::error::SimError;
use sphdem_core::globals::Globals;
use sphdem_core::halo::{Halo, SerialHalo};
use sphdem_core::params::Params;
use sphdem_io::restart::{add_restart_pieces, read_restart, write_restart, Restart};
use sphdem_io::{naming, output, pvd, vtk};
use std::time::Instant;

/// The DEM constants a restart holds, or one line saying it is not a DEM restart.
fn dem_params_of<S: DemScheme>(
    restart: &Restart<DVec3, DemParticle>,
) -> Result<DemParams<S::Law>, DriverError> {
    DemParams::<S::Law>::from_fields(|n| restart.extra(n).map(<[f64]>::to_vec)).map_err(|name| {
        DriverError::Usage(format!(
            "the restart holds no DEM constant {name}; it was not written by a DEM project's setup"
        ))
    })
}

/// The walls of a DEM scene: the planes and cylinders it declares, and walls of particles
/// (every one, the same on every rank) with their lattice spacing, which the grains collide with
/// through the surface reconstructed from them ([`DemSimulation::set_wall_particles`]). Neither
/// travels in a restart: `setup` and `run` give the same.
#[derive(Clone, Debug, Default)]
pub struct DemWalls {
    /// The declared walls.
    pub walls: Vec<Wall>,
    /// The wall particles (none: no wall of particles).
    pub particles: Vec<WallParticle>,
    /// Their lattice spacing.
    pub spacing: f64,
}

impl From<Vec<Wall>> for DemWalls {
    /// Declared walls only.
    fn from(walls: Vec<Wall>) -> Self {
        DemWalls {
            walls,
            ..Default::default()
        }
    }
}

impl DemWalls {
    /// The DEM simulation of `grains` with these walls ([`DemSimulation::new`], then
    /// [`DemSimulation::set_wall_particles`] if there are wall particles; collective).
    pub fn simulation<S: DemScheme>(
        self,
        grains: Vec<DemParticle>,
        params: Params,
        dem: DemParams<S::Law>,
        globals: Globals,
        halo: Box<dyn Halo<DVec3, DemParticle>>,
    ) -> Result<DemSimulation<S>, SimError> {
        let mut sim = DemSimulation::new(grains, params, dem, self.walls, globals, halo)?;
        if !self.particles.is_empty() {
            sim.set_wall_particles(&self.particles, self.spacing)?;
        }
        Ok(sim)
    }
}

/// A DEM simulation of scheme `S` from the restart `restart`, with the project's walls.
pub fn dem_simulation<S: DemScheme>(
    restart: Restart<DVec3, DemParticle>,
    walls: impl Into<DemWalls>,
) -> Result<DemSimulation<S>, DriverError> {
    let dem = dem_params_of::<S>(&restart)?;
    let halo = SerialHalo::new(restart.params.boundaries::<DVec3>());
    Ok(walls.into().simulation(
        restart.particles,
        restart.params,
        dem,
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
    walls: impl Into<DemWalls>,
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
    let sim =
        walls
            .into()
            .simulation::<S>(grains, params, dem, Globals::default(), Box::new(halo))?;
    write_restart(&path, &restart_of(&sim))?;
    Ok(sim)
}

/// What a finished DEM run reports.
#[derive(Clone, Debug)]
pub struct DemReport {
    /// Steps taken.
    pub steps: u64,
    /// The phase timers of this rank (seconds).
    pub timers: sphdem_core::globals::Timers,
    /// Number of grains on all ranks.
    pub grains: usize,
    /// Wall-clock seconds spent stepping (excluding file output), on rank 0.
    pub step_seconds: f64,
    /// The last output number written.
    pub last_output: u64,
    /// The split of the box over the ranks.
    pub split: Vec<usize>,
    /// This process's rank.
    pub rank: usize,
}

impl DemReport {
    /// Where this rank's stepping time went, one line: the contact sums (with the second half
    /// kick when it is fused into them), the neighbour refresh (ghost motion, rebuilds), the
    /// halo (its share of the refresh, plus the rebuilds at startup and after each restart
    /// written, which are outside the steps) and the rest (kicks, drift, checks), as shares of
    /// the step time.
    pub fn phases(&self) -> String {
        let t = &self.timers;
        let share = |x: f64| 100.0 * x / t.step.max(f64::MIN_POSITIVE);
        format!(
            "time per step: contacts {:.0} %, lists and ghosts {:.0} % (halo {:.0} %), kicks and drift {:.0} %",
            share(t.force),
            share(t.rebuild),
            share(t.halo),
            share(t.step - t.force - t.rebuild)
        )
    }
}

/// Run a DEM project as `run NAME STEP OUT` does, on every rank of the job (one process without
/// the `mpi` feature): continue from restart `STEP` of `NAME` (written by any number of ranks)
/// to MAXTIME (or `--maxtime`), writing output k at time k·MAXTIME/OUTSTEP (a `.vtu` per rank,
/// the `.pvtu` and `.pvd` on rank 0) and a restart every RESTART_EVERY_N_STEPS outputs; `hooks`
/// are the project's. Results are bit-identical on any number of threads and ranks.
pub fn run_dem<S: DemScheme>(
    args: &RunArgs,
    walls: impl Into<DemWalls>,
    hooks: &mut impl DemHooks,
) -> Result<DemReport, DriverError> {
    // as `run`: an existing pool is kept, and only the main thread joins a new one
    if std::thread::current().name() == Some("main") {
        let _ = join_thread_pool(None);
    }
    let processes = Processes::start()?;
    let result = run_dem_on::<S>(&processes, args, walls.into(), hooks);
    processes.report("run", result)
}

/// Read this rank's grains from the restart and build the simulation; collective.
pub(super) fn start_dem<S: DemScheme>(
    processes: &Processes,
    args: &RunArgs,
    walls: impl Into<DemWalls>,
) -> Result<(DemSimulation<S>, Vec<usize>), DriverError> {
    let input = check_names(args).and_then(|input| {
        let first = read_restart::<DVec3, DemParticle>(&input)?;
        let bounds = first.params.boundaries::<DVec3>();
        let split = processes.split(&bounds, args.split.as_deref())?;
        let (lo, hi) = (first.params.rmin, first.params.rmax);
        let rank = processes.rank();
        let restart = add_restart_pieces(first, &args.input, args.step, |p| {
            owner(&lo, &hi, &split, &p.r.to_array()) == rank
        })?;
        Ok((restart, split))
    });
    // a rank that cannot read its input stops every rank before the first exchange
    if processes.first_failure(input.is_err()).is_some() {
        return Err(input.err().unwrap_or(DriverError::Sim(SimError::OtherRank)));
    }
    let (mut restart, split) = input?;
    restart.globals.out_step = args.step;
    let dem = dem_params_of::<S>(&restart)?;
    let halo = processes.halo::<DVec3, DemParticle>(restart.params.boundaries(), &split);
    let sim = walls.into().simulation(
        restart.particles,
        restart.params,
        dem,
        restart.globals,
        halo,
    )?;
    Ok((sim, split))
}

fn run_dem_on<S: DemScheme>(
    processes: &Processes,
    args: &RunArgs,
    walls: DemWalls,
    hooks: &mut impl DemHooks,
) -> Result<DemReport, DriverError> {
    let (rank, ranks) = (processes.rank(), processes.size());
    let (mut sim, split) = start_dem::<S>(processes, args, walls)?;
    let interval = sim.params.output_interval();
    let maxtime = args.maxtime.unwrap_or(sim.params.maxtime);
    let (t0, step0) = (sim.globals().time, sim.globals().step);
    let quiet = args.quiet || rank != 0;
    let mut progress = Progress::new(t0, maxtime, step0, quiet);
    let mut series = Vec::new();
    let mut out = sim.globals().out_step;
    let eps = 1e-9 * sim.dem.dt;
    while sim.globals().time < maxtime - eps {
        // output k is due at k·interval, so a run and its restarts share one schedule
        let next = ((out + 1) as f64 * interval).min(maxtime);
        sim.run_until(next, hooks, |g| progress.update(g.time, g.step))?;
        out += 1;
        sim.data.globals.out_step = out;
        let t0 = Instant::now();
        let restart = out % sim.params.restart_every_n_steps.max(1) == 0 || next >= maxtime - eps;
        let written = write_dem_files(&sim, &args.output, rank, ranks, restart, &mut series);
        agreed_over(sim.data.halo(), written)?;
        if restart {
            // a run restarted from this file starts with a full rebuild at these positions;
            // rebuilding here too keeps this run's sums in the order of the restarted one
            sim.data.rebuild()?;
        }
        sim.data.globals.timers.io += t0.elapsed().as_secs_f64();
    }
    progress.finish();
    let mut count = [sim.data.locals().len() as f64];
    sim.data.halo().sum_all(&mut count);
    let g = sim.globals();
    Ok(DemReport {
        steps: g.step - step0,
        timers: g.timers,
        grains: count[0] as usize,
        step_seconds: g.timers.step,
        last_output: out,
        split,
        rank,
    })
}

/// The files of output `out`: this rank's `.vtu` (and restart), and on rank 0 the `.pvtu` of
/// all ranks' pieces and the `.pvd` series.
pub(super) fn write_dem_files<S: DemScheme>(
    sim: &DemSimulation<S>,
    base: &str,
    rank: usize,
    ranks: usize,
    restart: bool,
    series: &mut Vec<(f64, String)>,
) -> Result<(), DriverError> {
    let (t, out) = (sim.globals().time, sim.globals().out_step);
    let path = naming::output_vtu(base, out, rank);
    let vtu = output::write_output(
        &path,
        vtk::Encoding::Raw,
        sim.data.locals(),
        t,
        |r| r,
        |v, _| v,
    )?;
    if rank == 0 {
        let pvtu = naming::output_pvtu(base, out);
        let pieces: Vec<String> = (0..ranks)
            .map(|r| naming::file_name(&naming::output_vtu(base, out, r)))
            .collect();
        vtk::write_pvtu(&pvtu, &vtu, &pieces)?;
        series.push((t, naming::file_name(&pvtu)));
        pvd::write_pvd(&naming::pvd(base), series)?;
    }
    if restart {
        let mut r = restart_of(sim);
        r.pieces = ranks as u64;
        write_restart(&naming::restart_vtu(base, out, rank), &r)?;
    }
    Ok(())
}
