//! `setup` and `run` of a coupled project (seed section 6.2.2): the fluid's files under NAME and
//! the grains' under NAME`Dem` (restarts, outputs and their `.pvd` series side by side, written
//! at the same outputs and read together, so a restart holds the fluid and the grains of one
//! instant), and the run that steps them through [`Coupling`].

use super::dem::{start_dem, write_dem_files, write_dem_initial};
use super::run::{run_with, Stepper};
use super::{write_initial, DriverError, RunArgs, RunReport, SetupArgs};
use glam::DVec3;
use sphdem_core::coupling::scheme::CouplingScheme;
use sphdem_core::coupling::stage::Coupling;
use sphdem_core::dem::params::DemParams;
use sphdem_core::dem::particle::DemParticle;
use sphdem_core::dem::scheme::DemScheme;
use sphdem_core::dem::wall::Wall;
use sphdem_core::error::SimError;
use sphdem_core::globals::Globals;
use sphdem_core::hooks::{CustomOutput, CustomSim};
use sphdem_core::params::Params;
use sphdem_core::particle::Particle;
use sphdem_core::prelude::Simulation;

/// The base name of the grains' files of a coupled run of base name `base`.
pub fn grains_base(base: &str) -> String {
    format!("{base}Dem")
}

/// Write the step-0 files of a coupled scene: the fluid's (`fluid` with `params`) under the
/// name of `args`, the grains' (`grains` in the box of `dem_box`, with the DEM constants `dem`
/// and the walls, checked as a DEM run checks them) under [`grains_base`] of it.
pub fn write_coupled_initial<D: DemScheme>(
    args: &SetupArgs,
    fluid: Vec<Particle<DVec3>>,
    params: Params,
    grains: Vec<DemParticle>,
    dem_box: Params,
    dem: DemParams<D::Law>,
    walls: Vec<Wall>,
) -> Result<(), DriverError> {
    let grain_args = SetupArgs {
        name: grains_base(&args.name),
        ..args.clone()
    };
    write_dem_initial::<D>(&grain_args, grains, dem_box, dem, walls)?;
    write_initial(args, fluid, params)
}

/// A coupled run between outputs: the coupling (which holds the grains and the project's hooks)
/// and the grains' output series.
struct CoupledRun<C: CouplingScheme, H> {
    coupling: Coupling<C, H>,
    series: Vec<(f64, String)>,
}

impl<C, H> Stepper<C::Fluid> for CoupledRun<C, H>
where
    C: CouplingScheme,
    H: CustomSim<DVec3> + CustomOutput<DVec3>,
{
    type Hooks = Coupling<C, H>;
    fn hooks(&mut self) -> &mut Coupling<C, H> {
        &mut self.coupling
    }
    fn step(&mut self, sim: &mut Simulation<C::Fluid>) -> Result<(), SimError> {
        self.coupling.step(sim)
    }
    fn write(
        &mut self,
        globals: &Globals,
        base: &str,
        rank: usize,
        ranks: usize,
        restart: bool,
    ) -> Result<(), DriverError> {
        let dem = &mut self.coupling.dem;
        dem.data.globals.out_step = globals.out_step;
        let base = grains_base(base);
        write_dem_files(dem, &base, rank, ranks, restart, &mut self.series)
    }
    fn rebuild(&mut self) -> Result<(), SimError> {
        self.coupling.dem.data.rebuild()
    }
}

/// What a coupled project gives its run, from the fluid's parameters: the coupling constants,
/// the drag law, the release time of the grains and the project's fluid hooks.
pub struct CouplingSetup<C: CouplingScheme, H> {
    /// The coupling constants.
    pub constants: sphdem_core::coupling::constants::CouplingConstants,
    /// The drag law.
    pub drag: C::Drag,
    /// The grains are held until this time.
    pub release: f64,
    /// The project's fluid hooks.
    pub hooks: H,
}

/// Run a coupled project as `run NAME STEP OUT` does, on every rank of the job: the fluid from
/// restart STEP of NAME and the grains from that of NAME`Dem`, stepped together through
/// [`Coupling`] to MAXTIME, the fluid's outputs under OUT and the grains' under OUT`Dem`. The
/// grains take the fluid's split of the box; `walls` and `make` give the project's walls and
/// coupling from the fluid's parameters. Bit-identical on any number of threads and ranks
/// (`DEM_BLOCK`: of threads; its block mean adds the ranks' partial sums).
pub fn run_coupled<C, H>(
    args: &RunArgs,
    walls: impl FnOnce(&Params) -> Vec<Wall>,
    make: impl FnOnce(&Params) -> CouplingSetup<C, H>,
) -> Result<RunReport, DriverError>
where
    C: CouplingScheme,
    H: CustomSim<DVec3> + CustomOutput<DVec3>,
{
    run_with::<C::Fluid, CoupledRun<C, H>>(args, |sim, processes, split| {
        let grain_args = RunArgs {
            input: grains_base(&args.input),
            output: grains_base(&args.output),
            split: Some(split.to_vec()),
            ..args.clone()
        };
        let (dem, _) = start_dem::<C::Dem>(processes, &grain_args, walls(&sim.params))?;
        let setup = make(&sim.params);
        let coupling = Coupling::new(
            &mut sim.data,
            dem,
            setup.constants,
            setup.drag,
            setup.release,
            setup.hooks,
        )?;
        Ok(CoupledRun {
            coupling,
            series: Vec::new(),
        })
    })
}
