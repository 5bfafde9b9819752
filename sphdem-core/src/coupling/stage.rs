//! The coupling stage: the fluid step with the grains in it (seed section 6.2.2; Robinson,
//! Ramaioli & Luding 2014, `coupling-and-dem.md` §1), as hooks of the fluid's step
//! ([`crate::integrator::Simulation::step`]):
//!
//! - **before_middle** (the fluid at t_n + δ0/2, the grains at t_n): gravity on the fluid; the
//!   porosity ε_a of every owned fluid particle from the grains ([`super::porosity`]), which
//!   the forces stage's refresh then carries to the ghosts, so the equation of state of every
//!   particle reads its ε (P from ρ̂/ε);
//! - **after_forces**: the ghosts' pressure and viscous accelerations refreshed; at each grain
//!   the fluid velocity, porosity and stress divergence by Shepard interpolation
//!   ([`super::interpolation`]) and its coupling force f_j = V_j(−∇P + ∇·τ)_j + f_d (drag of
//!   the slip u_j − v_j, with v_j predicted to the middle of the coming step); the grain's
//!   acceleration f_j/m_j held for the whole step; and the
//!   reaction −f_j, shared among the fluid particles around it by the coupling kernel
//!   ([`super::reaction`]), added to theirs (not with `LIQ_DEM_ONE_WAY_COUPLE`; with
//!   `LIQ_DEM_SEPARATE_DRAGS` the fluid takes instead its own drag from the solids' velocity and
//!   ε times its pressure and viscous forces, [`super::separate_drags`]);
//! - **timestep_limit**: τ_p/5 of the lightest grain (or, with `LIQ_DEM_VARIABLE_TIMESTEP`,
//!   0.1 |u − v|/|a_drag|);
//! - **after_end** (the fluid at t_{n+1}): with `WALL_PARTICLE_CONTACTS`, the surface of the
//!   fluid's wall particles (owned and ghosts) given to the grains again if the fluid was rebuilt
//!   or its walls move ([`crate::dem::particle_walls`]); the DEM stage sub-steps at its own DEM_DT from t_n
//!   to t_{n+1} ([`DemSimulation::run_until`]; the last sub-step shortened), never at a
//!   fraction of the fluid step (§5 item 1). Each sub-step adds the held acceleration f_j/m_j
//!   to both half kicks, so over the step the grains gain exactly the impulse Σ f_j (δ0+δ1)/2
//!   that the fluid's kick takes from it: fluid plus grains conserve momentum to rounding.
//!
//! Every sum gathers in the canonical order, so a coupled run is bit-identical on any number of
//! threads and ranks. Before the release time the grains are held where they are (the fluid
//! settles around them) and only the fluid steps.

use super::constants::CouplingConstants;
use super::drag::{sphere_volume, DragLaw};
use super::interpolation::{fluid_at_grains, fluid_samples, FluidAtGrain, FluidSample};
use super::porosity::{porosity, solids, Solid};
use super::reaction::{reacting, reaction, Reacting};
use super::scheme::CouplingScheme;
use super::separate_drags::{moving, separate_drags, Moving};
use crate::cross::CrossLists;
use crate::data::ParticleData;
use crate::dem::particle::DemParticle;
use crate::dem::particle_walls::{ParticleWalls, WallParticle};
use crate::dem::scheme::DemScheme;
use crate::dem::simulation::{block_acceleration, DemSimulation};
use crate::error::SimError;
use crate::halo::Carried;
use crate::hooks::{CustomOutput, CustomSim, NoHooks};
use crate::kernel::{KernelShape, Wendland};
use crate::particle::{Kind, Particle};
use crate::scheme::Scheme;
use glam::DVec3;
use rayon::prelude::*;
use std::time::Instant;

/// The coupling kernel: Wendland C2, as the seed.
type CouplingKernel = Wendland;

/// The grains in the fluid: the DEM stage and the coupling between them, as the fluid step's
/// hooks (with the project's own fluid hooks `H` inside).
pub struct Coupling<C: CouplingScheme, H = NoHooks> {
    /// The grains.
    pub dem: DemSimulation<C::Dem>,
    /// The coupling constants.
    pub constants: CouplingConstants,
    /// The drag law.
    pub drag: C::Drag,
    /// Gravity on the fluid (the grains' is the DEM's).
    pub gravity: DVec3,
    /// The grains are held where they are until this time.
    pub release: f64,
    /// The project's fluid hooks.
    pub hooks: H,
    /// From the fluid into the grains (porosity, reaction), within the coupling radius.
    to_grains: CrossLists<DVec3>,
    /// From the grains into the fluid (interpolation, Shepard sums).
    to_fluid: CrossLists<DVec3>,
    eps: Vec<f64>,
    seen: Vec<Option<FluidAtGrain>>,
    coupling: Vec<Carried<DVec3>>,
    accel: Vec<DVec3>,
    /// What each sum reads of the other species, packed.
    solids: Vec<Solid>,
    samples: Vec<FluidSample>,
    reacting: Vec<Reacting>,
    moving: Vec<Moving>,
    /// The coupling limit on the next timestep.
    limit: f64,
    /// The DEM stage's failure in the last step (hooks cannot return one), taken by
    /// [`Coupling::take_failure`].
    failure: Option<SimError>,
    /// With wall particles the grains collide with: the fluid's rebuild count when their
    /// surface was made, and whether they move (then it is made again every step).
    walls_made: Option<(u64, bool)>,
}

impl<C: CouplingScheme, H> Coupling<C, H> {
    /// The coupling of the grains of `dem` with the fluid `fluid` (whose ghosts are made deep
    /// enough here), checked: the fluid scheme in superficial-density form, the grains'
    /// scheme coupled, and the constants ([`CouplingConstants::check`] for the smallest and
    /// lightest grain and DEM_DT).
    pub fn new(
        fluid: &mut ParticleData<DVec3, Particle<DVec3>>,
        mut dem: DemSimulation<C::Dem>,
        constants: CouplingConstants,
        drag: C::Drag,
        release: f64,
        hooks: H,
    ) -> Result<Self, SimError> {
        if !<C::Fluid as Scheme>::LIQ_DEM || !<C::Dem as DemScheme>::COUPLED {
            return Err(SimError::Config(
                "a coupled scene needs LIQ_DEM in both its fluid scheme (Scheme::LIQ_DEM) and \
                 its DEM scheme (DemScheme::COUPLED); set both in customConstants.rs"
                    .into(),
            ));
        }
        let (d, density) = extreme_grains(&dem);
        if d.is_finite() {
            constants.check(d, density, dem.dem.dt)?;
        }
        // a fluid particle near a face sums the grains within the coupling radius, a grain the
        // fluid within the coupling radius and the fluid's kernel support (and the cross
        // lists' skin); an owner of either species drifts up to half its Verlet skin out of
        // its sub-domain before a rebuild migrates it, so the other's ghosts reach that much
        // deeper too
        let reach = constants.radius * (1.0 + crate::cross::CROSS_SKIN);
        dem.data.set_ghost_margin(reach + 0.5 * fluid.skin());
        dem.data.rebuild()?;
        let reach = reach + 0.5 * dem.data.skin();
        let walls = fluid.locals().iter().filter(|p| is_wall(p));
        let (mut count, moving) = walls.fold(([0.0], false), |(n, moving), p| {
            ([n[0] + 1.0], moving || p.vhat != DVec3::ZERO)
        });
        fluid.halo().sum_all(&mut count);
        let moving = fluid.halo().min_all(if moving { 0.0 } else { 1.0 }) == 0.0;
        let spacing = match constants.wall_spacing {
            _ if !<C::Dem as DemScheme>::WALL_PARTICLE_CONTACTS || count[0] == 0.0 => None,
            Some(s) => Some(s),
            None => {
                return Err(SimError::Config(format!(
                    "the fluid has {} wall particles, which the grains collide with \
                     (WALL_PARTICLE_CONTACTS): set CouplingConstants::wall_spacing to their \
                     spacing BFAC·PSEP, or turn the contacts off with \
                     LIQ_DEM_CUSTOM_WALL_CONTACTS",
                    count[0]
                )))
            }
        };
        // the grains' wall surface needs the fluid's wall particles within
        // `ParticleWalls::wall_pad` of the sub-domain
        let margin = spacing.map_or(reach, |s| {
            reach.max(ParticleWalls::wall_pad(dem.particle_wall_reach(), s))
        });
        fluid.set_ghost_margin(margin);
        fluid.rebuild()?;
        let walls_made = match spacing {
            Some(s) => {
                dem.load_wall_particles(&fluid_walls(fluid), s)?;
                dem.refuse_hidden_walls(count[0] as usize)?;
                dem.start()?;
                Some((fluid.rebuilds(), moving))
            }
            None => None,
        };
        let gravity = dem.dem.gravity;
        let limit = if d.is_finite() {
            constants.time_step_limit(d, density)
        } else {
            f64::INFINITY
        };
        Ok(Coupling {
            dem,
            constants,
            drag,
            gravity,
            release,
            hooks,
            to_grains: CrossLists::default(),
            to_fluid: CrossLists::default(),
            eps: Vec::new(),
            seen: Vec::new(),
            coupling: Vec::new(),
            accel: Vec::new(),
            solids: Vec::new(),
            samples: Vec::new(),
            reacting: Vec::new(),
            moving: Vec::new(),
            limit,
            failure: None,
            walls_made,
        })
    }

    /// The coupling length h_c (the coupling radius over the kernel support).
    pub fn coupling_length(&self) -> f64 {
        self.constants.radius / <CouplingKernel as KernelShape>::SUPPORT
    }

    /// The porosity of every owned fluid particle from the grains as they are now, held at the
    /// floor (the number held, over all ranks, goes to the fluid's globals).
    pub fn update_porosity(&mut self, fluid: &mut ParticleData<DVec3, Particle<DVec3>>) {
        let t0 = Instant::now();
        let grains = &self.dem.data;
        self.to_grains.refresh(fluid, grains, self.constants.radius);
        let h_c = self.coupling_length();
        solids(grains, &mut self.solids);
        let clamped = porosity::<CouplingKernel>(
            fluid,
            &self.solids,
            &self.to_grains,
            h_c,
            self.constants.floor,
            &mut self.eps,
        );
        let mut total = [clamped as f64];
        fluid.halo().sum_all(&mut total);
        fluid.globals.porosity_clamped = total[0] as u64;
        fluid
            .locals_mut()
            .par_iter_mut()
            .zip(self.eps.par_iter())
            .for_each(|(p, &e)| p.porosity = e);
        fluid.globals.timers.coupling += t0.elapsed().as_secs_f64();
    }

    /// The coupling forces on the grains and their reaction on the fluid (see the module
    /// documentation): the fluid's owned particles hold their midpoint pressure and viscous
    /// accelerations, and its lists are valid.
    fn couple(&mut self, fluid: &mut ParticleData<DVec3, Particle<DVec3>>) {
        let t0 = Instant::now();
        self.couple_untimed(fluid);
        fluid.globals.timers.coupling += t0.elapsed().as_secs_f64();
    }

    fn couple_untimed(&mut self, fluid: &mut ParticleData<DVec3, Particle<DVec3>>) {
        let h_c = self.coupling_length();
        fluid.sync_ghosts();
        let grains = &mut self.dem.data;
        // nothing has moved since the porosity's lists were checked, but the forces stage's
        // rebuild may have re-sorted the fluid
        self.to_grains
            .follow_rebuilds(fluid, grains, self.constants.radius);
        let hmax = fluid
            .all()
            .iter()
            .map(|p| p.h)
            .fold(f64::MIN_POSITIVE, f64::max);
        // one radius on every rank, so every rank's lists hold the same pairs
        let hmax = -fluid.halo().min_all(-hmax);
        let support = <<C::Fluid as Scheme>::Kernel as KernelShape>::SUPPORT;
        let reach = self.constants.radius.max(support * hmax);
        self.to_fluid.refresh(grains, fluid, reach);
        fluid_samples::<<C::Fluid as Scheme>::Kernel>(fluid, &mut self.samples);
        fluid_at_grains::<<C::Fluid as Scheme>::Kernel, CouplingKernel>(
            grains,
            &self.samples,
            &self.to_fluid,
            h_c,
            &mut self.seen,
        );
        let (drag, fluid_constants) = (self.drag, self.constants.fluid);
        let n = grains.locals().len();
        self.coupling.clear();
        self.coupling.resize(grains.all().len(), Carried::default());
        let variable = C::VARIABLE_TIMESTEP;
        // the drag is held over the coming step, so it is taken at the grain's velocity
        // predicted to the middle of that step (explicit midpoint: second order in Δt/τ_p, and
        // stable to Δt = 2τ_p), with the last step as the estimate of the coming one
        // (grains that do not move, held or FIXED_DEM, are not predicted)
        let held = fluid.globals.time <= self.release || <C::Dem as DemScheme>::FIXED_DEM;
        let half = if held { 0.0 } else { 0.5 * fluid.globals.dt };
        // the fluid's force on a grain at its present velocity
        let force_now = |g: &DemParticle, at: &FluidAtGrain| {
            let d = 2.0 * g.radius;
            at.stress * sphere_volume(d)
                + drag.force(&fluid_constants, d, at.porosity, at.velocity - g.v)
        };
        // DEM_BLOCK: every grain moves with the block's mean acceleration, and is predicted
        // with it (summed over the ranks independently of the split, as the DEM's block mean)
        let block = if <C::Dem as DemScheme>::DEM_BLOCK && !held {
            let moving = grains.locals()[..n].iter().zip(&self.seen);
            let forces = moving.filter(|(g, _)| g.iam == Kind::Dem).map(|(g, seen)| {
                let f = seen.as_ref().map_or(DVec3::ZERO, |at| force_now(g, at));
                (f, g.mass)
            });
            Some(block_acceleration(grains.halo(), forces))
        } else {
            None
        };
        let limit = grains.locals_mut()[..n]
            .par_iter_mut()
            .zip(self.seen.par_iter())
            .zip(self.coupling[..n].par_iter_mut())
            .map(|((g, seen), out)| {
                let Some(at) = seen else {
                    g.fluid = DVec3::ZERO;
                    return f64::INFINITY;
                };
                let d = 2.0 * g.radius;
                let f_stress = at.stress * sphere_volume(d);
                let a_fluid = block.unwrap_or_else(|| force_now(g, at) / g.mass);
                let v_mid = g.v + (g.f + a_fluid) * half;
                let slip = at.velocity - v_mid;
                let f_drag = drag.force(&fluid_constants, d, at.porosity, slip);
                let f = f_stress + f_drag;
                g.fluid = f / g.mass;
                *out = Carried {
                    vector: f,
                    scalar: at.coupling_shepard,
                };
                let a_drag = f_drag.length() / g.mass;
                if variable && a_drag > 0.0 {
                    0.1 * slip.length() / a_drag
                } else {
                    f64::INFINITY
                }
            })
            .reduce(|| f64::INFINITY, f64::min);
        if C::VARIABLE_TIMESTEP {
            self.limit = limit;
        }
        if C::ONE_WAY {
            return;
        }
        if C::SEPARATE_DRAGS {
            moving(grains, &mut self.moving);
            separate_drags::<CouplingKernel, _>(
                fluid,
                &self.moving,
                &self.to_grains,
                h_c,
                &drag,
                &fluid_constants,
                &mut self.accel,
            );
        } else {
            grains.sync_carried(&mut self.coupling);
            reacting(grains, &self.coupling, &mut self.reacting);
            reaction::<CouplingKernel>(
                fluid,
                &self.reacting,
                &self.to_grains,
                h_c,
                &mut self.accel,
            );
        }
        fluid
            .locals_mut()
            .par_iter_mut()
            .zip(self.accel.par_iter())
            .filter(|(p, _)| p.iam == Kind::Sph)
            .for_each(|(p, a)| p.f += *a);
    }

    /// The DEM stage's error in the last fluid step, if any: the driver checks it after every
    /// step ([`Coupling::step`] does).
    pub fn take_failure(&mut self) -> Result<(), SimError> {
        self.failure.take().map_or(Ok(()), Err)
    }

    /// One coupled step: the fluid step of `fluid` with this coupling as its hooks, and the
    /// grains stepped to its end.
    pub fn step(
        &mut self,
        fluid: &mut crate::integrator::Simulation<C::Fluid>,
    ) -> Result<(), SimError>
    where
        H: CustomSim<DVec3>,
    {
        fluid.step(self)?;
        self.take_failure()
    }

    /// Give the grains the surface of the fluid's wall particles again if the fluid has been
    /// rebuilt since it was made, or its walls move (collective: every rank rebuilds together).
    fn remake_walls(
        &mut self,
        fluid: &ParticleData<DVec3, Particle<DVec3>>,
    ) -> Result<(), SimError> {
        let Some((made, moving)) = self.walls_made else {
            return Ok(());
        };
        if moving || made != fluid.rebuilds() {
            let spacing = self.constants.wall_spacing.unwrap_or_default();
            self.dem.load_wall_particles(&fluid_walls(fluid), spacing)?;
            self.walls_made = Some((fluid.rebuilds(), moving));
        }
        Ok(())
    }

    /// Step the grains to the fluid's time (held until the release time).
    fn advance_grains(&mut self, time: f64) -> Result<(), SimError> {
        if time <= self.release {
            self.dem.data.globals.time = time;
            return Ok(());
        }
        if self.dem.globals().time < self.release {
            self.dem.data.globals.time = self.release;
        }
        self.dem.run_until(time, &mut NoHooks, |_| {})
    }
}

/// Whether a fluid particle is a wall particle the grains collide with (sphBoundary, boundary).
fn is_wall(p: &Particle<DVec3>) -> bool {
    matches!(p.iam, Kind::SphBoundary | Kind::Boundary)
}

/// The fluid's wall particles (sphBoundary and boundary kinds, owned and ghosts) as the grains see
/// them: at their positions, moving with their prescribed velocity v̂.
fn fluid_walls(fluid: &ParticleData<DVec3, Particle<DVec3>>) -> Vec<WallParticle> {
    fluid
        .all()
        .iter()
        .filter(|p| is_wall(p))
        .map(|p| WallParticle {
            tag: p.tag,
            r: p.r,
            v: p.vhat,
        })
        .collect()
}

/// The largest grain diameter d_max and the smallest ρ_p d² (the grain of the shortest Stokes
/// relaxation time), over all ranks, as a diameter and density: (d_max, min ρ_p d² / d_max²)
/// (infinite without grains).
fn extreme_grains<S: DemScheme>(dem: &DemSimulation<S>) -> (f64, f64) {
    let (d_max, rho_d2) = dem
        .data
        .locals()
        .iter()
        .fold((0.0f64, f64::INFINITY), |(d, k), g| {
            let dg = 2.0 * g.radius;
            (d.max(dg), k.min(g.mass / sphere_volume(dg) * dg * dg))
        });
    let halo = dem.data.halo();
    let (d_max, rho_d2) = (-halo.min_all(-d_max), halo.min_all(rho_d2));
    if !rho_d2.is_finite() {
        return (f64::INFINITY, 0.0);
    }
    (d_max, rho_d2 / (d_max * d_max))
}

impl<C: CouplingScheme, H: CustomSim<DVec3>> CustomSim<DVec3> for Coupling<C, H> {
    const BEFORE_END: bool = H::BEFORE_END;
    fn before_start(&mut self, data: &mut ParticleData<DVec3>) {
        self.hooks.before_start(data);
    }
    fn before_middle(&mut self, data: &mut ParticleData<DVec3>) {
        let g = self.gravity;
        data.locals_mut()
            .par_iter_mut()
            .filter(|p| p.iam == Kind::Sph)
            .for_each(|p| {
                p.f += g;
                p.ff += g;
            });
        self.hooks.before_middle(data);
        self.update_porosity(data);
    }
    fn after_forces(&mut self, data: &mut ParticleData<DVec3>) {
        self.couple(data);
        self.hooks.after_forces(data);
    }
    fn timestep_limit(&self) -> f64 {
        self.limit.min(self.hooks.timestep_limit())
    }
    fn before_end(&mut self, data: &mut ParticleData<DVec3>) {
        self.hooks.before_end(data);
    }
    fn after_end(&mut self, data: &mut ParticleData<DVec3>) {
        let t0 = Instant::now();
        let advanced = self
            .remake_walls(data)
            .and_then(|()| self.advance_grains(data.globals.time));
        if let Err(e) = advanced {
            self.failure.get_or_insert(e);
        }
        data.globals.timers.grains += t0.elapsed().as_secs_f64();
        self.hooks.after_end(data);
    }
    fn v_filter(&self, v: DVec3, r: DVec3) -> DVec3 {
        self.hooks.v_filter(v, r)
    }
    fn r_filter(&self, r: DVec3) -> DVec3 {
        self.hooks.r_filter(r)
    }
}

impl<C: CouplingScheme, H: CustomOutput<DVec3>> CustomOutput<DVec3> for Coupling<C, H> {
    fn calc_output(&mut self, data: &mut ParticleData<DVec3>) {
        self.hooks.calc_output(data);
    }
}
