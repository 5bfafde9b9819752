//! The DEM stage: grains in their own container (own cell grid, lists, halo and ghosts), their
//! contacts with each other and with the walls a project declares, and velocity Verlet with
//! rotation (Allen & Tildesley, the scheme of LIGGGHTS):
//!
//! 1. v ← v + (Δt/2) a, ω ← ω + (Δt/2) α; r ← r + Δt v (half kick, drift);
//! 2. refresh the neighbour structure (Verlet lists, and near lists within a thin skin of
//!    contact range) and ghosts; contact forces and torques (of the other grains, the declared
//!    walls and the wall particles' surface) at the new positions, with the velocities predicted to the full step, v + (Δt/2) a_old (the
//!    half-step velocity alone makes the dashpot first-order accurate: at e = 0.1 and
//!    Δt = t_c/50 it gives e = 0.087); gravity; the [`DemHooks::after_forces`] hook;
//! 3. v ← v + (Δt/2) a, ω ← ω + (Δt/2) α (second half kick).
//!
//! The contact sum gathers: each grain sums the forces of the bodies it touches and writes only
//! to itself, in the canonical neighbour order, so a run is bit-identical on any number of
//! threads and ranks; the pair arithmetic of [`Contact::between`] and [`Coulomb::force`] makes
//! a's force on b exactly the negation of b's on a. [`DemSimulation::advance`] sub-steps the
//! stage over a longer (fluid) interval.

use super::contact::{reduced, Contact, NormalLaw};
use super::params::{DemParams, LawConstants};
use super::particle::{
    Body, ContactState, DemMotion, DemParticle, MAX_CONTACTS, MAX_WALLS, NO_CONTACT,
    PARTICLE_WALL_TAG, WALL_TAG,
};
use super::particle_walls::{ParticleWalls, WallParticle};
use super::scheme::DemScheme;
use super::wall::{in_band, Wall};
use crate::data::ParticleData;
use crate::error::SimError;
use crate::globals::Globals;
use crate::halo::exact_sum::split_independent_sum;
use crate::halo::Halo;
use crate::neighbours::{NearLists, Sweep, VerletLists, BALANCE, PIECE};
use crate::params::Params;
use crate::particle::Kind;
use crate::prefetch::prefetch;
use crate::species::Species;
use glam::DVec3;
use rayon::prelude::*;
use std::marker::PhantomData;
use std::time::Instant;

/// The grains as a step holds them, for the project's hooks: this rank's grains, their motion
/// and their fixed properties (same order), and the globals.
pub struct Grains<'a> {
    /// The motion of each grain (r, v, ω, and the accelerations F/m, T/I).
    pub motion: &'a mut [DemMotion],
    /// The fixed properties of each grain.
    pub bodies: &'a [Body],
    /// The global variables (time, step, dt).
    pub globals: &'a Globals,
}

/// Code a DEM project inserts into the step.
pub trait DemHooks {
    /// False if [`DemHooks::after_forces`] does nothing: the second half kick then runs inside
    /// the contact sum, one pass over the grains fewer.
    const AFTER_FORCES: bool = true;
    /// After the contact forces and gravity, before the second half kick: accelerations added
    /// to `f` here act on this step. Positions are at the full step, velocities at the half step.
    fn after_forces(&mut self, _grains: Grains<'_>) {}
    /// After the step: every grain has its full-step velocity. (A state made non-finite here is
    /// reported by the next step's rebuild.)
    fn after_step(&mut self, _grains: Grains<'_>) {}
}

/// Hooks that do nothing.
impl DemHooks for crate::hooks::NoHooks {
    const AFTER_FORCES: bool = false;
}

/// The tangential springs of one grain (with friction), towards the bodies it touched at the
/// last contact evaluation, in the order of the contact sum (by tag: grains, then walls).
#[derive(Copy, Clone, Debug)]
struct History {
    touching: [u64; MAX_CONTACTS],
    springs: [DVec3; MAX_CONTACTS],
}

impl History {
    const EMPTY: History = History {
        touching: [NO_CONTACT; MAX_CONTACTS],
        springs: [DVec3::ZERO; MAX_CONTACTS],
    };

    fn of(g: &DemParticle) -> Self {
        History {
            touching: g.touching,
            springs: g.springs,
        }
    }
}

/// The skin of the grains' near lists, a fraction of the contact reach (which holds 5 % for the
/// coming half step already, see [`DemSimulation::new`]): thin, because grains in a bed or on
/// a lattice sit at about a diameter from their neighbours, so that a grain's next neighbours
/// beyond contact are a few percent of a diameter out, where a thick skin would keep them in
/// every contact sum. The lists are [`NearLists::widened`]: they hold while no grain moves
/// more than half its gap to the nearest grain they leave out (at least 0.01 R), so a bed
/// falling as one keeps them for as long as its grains keep their distances.
const NEAR_SKIN: f64 = 0.01;

/// How many grains ahead the drift's pass prefetches its arrays (twice as far for the small
/// entries of the reference positions): about 150 ns of its work, a little more than a miss to
/// memory takes (12 ahead was measured slower, see the README).
const AHEAD: usize = 6;

/// The slots of a history in use for a grain touching `contacts` bodies (only with friction).
#[inline(always)]
fn held<S: DemScheme>(contacts: u32) -> usize {
    if S::FRICTION {
        (contacts as usize).min(MAX_CONTACTS)
    } else {
        0
    }
}

/// The working state of a run of steps: compact arrays in the particles' order, stepped in place
/// of the grains and written back to them before every rebuild and at the end of every public
/// call, so a step streams through a few dense arrays and never through the contact histories
/// of grains that touch nothing.
#[derive(Default)]
struct Working {
    /// Whether the arrays hold the grains (from a check-out to the next [`Working::clear`]).
    checked_out: bool,
    /// The motion and fixed properties of each owned grain.
    motion: Vec<DemMotion>,
    bodies: Vec<Body>,
    /// Whether each owned grain is one that moves (`Kind::Dem`; with `FIXED_DEM` none moves
    /// regardless): the one thing the drift's pass needs of the bodies, a byte where a body
    /// takes 48.
    moves: Vec<bool>,
    /// The inverse mass and moment of inertia of each owned grain, what the contact sum's kick
    /// needs of its body besides `moves`.
    inertia: Vec<Inertia>,
    /// What the contacts read of every grain, owned and ghosts: the state at the last contact
    /// evaluation with the velocities predicted to the full step, v + (Δt/2) a and
    /// ω + (Δt/2) α (see the module documentation). A ghost's is its owner's mapped through
    /// the face: written beside the owner's in the drift's pass when all ghosts are images made
    /// on this rank ([`Halo::images`]), else refreshed through the halo after it. It is exactly
    /// the state predicted from the ghost's own motion, since the faces of grains are periodic
    /// or between ranks (a shift, which leaves vectors as they are).
    predicted: Vec<ContactState>,
    /// The number of bodies each owned grain touched at the last contact evaluation (more than
    /// `MAX_CONTACTS` only on the way to an error), apart from the histories so that a grain
    /// touching nothing never reads its history.
    contacts: Vec<u32>,
    /// One per owned grain: the histories of the last contact evaluation, and the buffer the
    /// next one writes (the two swap after each evaluation, so no history is ever copied).
    history: Vec<History>,
    next: Vec<History>,
    /// With `COUPLED`, each owned grain's acceleration from the fluid (the mean over the block
    /// with `DEM_BLOCK`); empty otherwise.
    fluid: Vec<DVec3>,
    /// With wall particles, each owned grain's candidate surface points, within the largest
    /// kernel radius and the Verlet skin (built at each check-out, so they hold until the next
    /// rebuild).
    wall_lists: VerletLists,
    /// Each owned grain's declared walls (indices into the walls, in their order) that it can
    /// reach before it has moved the Verlet skin ([`Wall::within_reach`]), built at each
    /// check-out: a grain moves less than the skin from there before the next rebuild (half
    /// of it from the rebuild's positions, which the check-out's are within half of), so the
    /// contact sum visits these walls only and skips the same ones it skipped over all.
    reachable_walls: VerletLists,
    /// Each owned grain's candidates of the Verlet lists within the near skin of contact range
    /// (built over the predicted states): the contact sum runs over these. A bed falling freely
    /// or resting on a loose lattice has Verlet candidates but nothing within the near skin, so
    /// its contact sums visit nothing; the test each candidate still passes in the sum keeps
    /// the contacts, and their order, those of the Verlet lists.
    near: NearLists<DVec3>,
    /// How many of the grains, from the first, the last drift's pass found the near lists
    /// holding for: the owned grains, and their ghosts with them when the pass wrote those
    /// ([`Halo::images`]); the contact sum starts by testing the others. 0 when the lists failed
    /// for one of them, or there was no drift since the last contact sum.
    near_tested: usize,
}

/// The velocities of a grain of motion `m` predicted to the full step, v + (Δt/2) a and
/// ω + (Δt/2) α at a half step `half` = Δt/2, if it `moves` (is a `Kind::Dem` grain); those of
/// a grain that does not move (`FIXED_DEM`, or a boundary grain) as they are.
#[inline(always)]
fn predicted_velocities<S: DemScheme>(m: &DemMotion, moves: bool, half: f64) -> (DVec3, DVec3) {
    if S::FIXED_DEM || !moves {
        (m.v, m.omega)
    } else {
        (m.v + m.f * half, m.omega + m.torque * half)
    }
}

/// The state the contacts read of a grain of motion `m` and body `b`, predicted to the full step
/// (`half` = Δt/2).
#[inline(always)]
fn predicted<S: DemScheme>(m: &DemMotion, b: &Body, half: f64) -> ContactState {
    let (v, omega) = predicted_velocities::<S>(m, b.iam == Kind::Dem, half);
    ContactState::of(m, b, v, omega)
}

impl Working {
    /// Forget the working state (nothing is written back until the next check-out).
    fn clear(&mut self) {
        self.checked_out = false;
        self.motion.clear();
        self.bodies.clear();
        self.moves.clear();
        self.inertia.clear();
        self.predicted.clear();
        self.contacts.clear();
        self.history.clear();
        self.next.clear();
    }
}

/// The contact sum of one grain a: the force and torque of the bodies it touches, and its new
/// contact history, written into the other buffer.
struct ContactSum<'a> {
    count: &'a mut u32,
    /// The history before this evaluation (the first `held` slots are in use).
    old: &'a History,
    held: usize,
    new: &'a mut History,
    radius: f64,
    force: DVec3,
    torque: DVec3,
    contacts: usize,
}

impl<'a> ContactSum<'a> {
    /// An empty sum for a grain of radius `radius` that touched `count` bodies with the history
    /// `old`, writing its new count over `count` and its new history into `new`.
    #[inline(always)]
    fn new<S: DemScheme>(
        count: &'a mut u32,
        old: &'a History,
        new: &'a mut History,
        radius: f64,
    ) -> Self {
        ContactSum {
            held: held::<S>(*count),
            count,
            old,
            new,
            radius,
            force: DVec3::ZERO,
            torque: DVec3::ZERO,
            contacts: 0,
        }
    }

    /// The tangential spring towards body `tag` before this evaluation (zero if none).
    #[inline(always)]
    fn old_spring(&self, tag: u64) -> DVec3 {
        self.old.touching[..self.held]
            .iter()
            .position(|&t| t == tag)
            .map_or(DVec3::ZERO, |k| self.old.springs[k])
    }

    /// Add the force of one body (tag `other`, contact `c`, reduced mass and radius, angular
    /// velocity ω_b) on the grain, whose predicted angular velocity is ω_a.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn add<S: DemScheme>(
        &mut self,
        omega_a: DVec3,
        other: u64,
        c: &Contact,
        m_eff: f64,
        r_eff: f64,
        omega_b: DVec3,
        p: &DemParams<S::Law>,
    ) {
        let fn_mag = p.law.step_force(c.overlap, c.vn, m_eff, r_eff, p.dt);
        self.force += c.n * fn_mag;
        if c.overlap <= 0.0 {
            return;
        }
        if S::FRICTION {
            let mut spring = self.old_spring(other);
            let kt = p.law.tangential_stiffness(c.overlap, r_eff);
            let ft = p.friction.force(&mut spring, c.n, c.vt, p.dt, kt, fn_mag);
            self.force += ft;
            // the arm from a's centre to the contact point is −R_a n
            self.torque += (c.n * -self.radius).cross(ft);
            let k = self.contacts;
            if k < MAX_CONTACTS {
                self.new.touching[k] = other;
                self.new.springs[k] = spring;
            }
        }
        if S::ROLLING {
            self.torque += p.rolling.torque(omega_a, omega_b, r_eff, fn_mag);
        }
        self.contacts += 1;
    }

    /// Store the sum: the grain's accelerations (a grain that `moves` only) with gravity and
    /// its contact count (the slots of the new history beyond it are stale, never read).
    /// Returns the accelerations (F/m + g, T/I; those the grain has if it does not move), and
    /// the number of bodies it touches.
    #[inline(always)]
    fn finish(
        self,
        motion: &mut DemMotion,
        moves: bool,
        inertia: &Inertia,
        gravity: DVec3,
    ) -> (Accelerations, u32) {
        let a = if moves {
            let a = Accelerations {
                f: self.force * inertia.inv_mass + gravity,
                torque: self.torque * inertia.inv_inertia,
            };
            (motion.f, motion.torque) = (a.f, a.torque);
            a
        } else {
            Accelerations::of(motion)
        };
        *self.count = self.contacts as u32;
        (a, self.contacts as u32)
    }
}

/// What the contact sums of a pass read besides each grain's own state: the other grains'
/// states through the near lists, the declared walls with each grain's reachable ones, the wall
/// particles' surface with each grain's candidate points, and the constants.
struct Scene<'a, S: DemScheme> {
    grains: Sweep<'a, ContactState>,
    walls: &'a [Wall],
    reachable: &'a VerletLists,
    surface: Option<(&'a ParticleWalls, &'a VerletLists)>,
    p: DemParams<S::Law>,
}

impl<S: DemScheme> Scene<'_, S> {
    /// Whether grain i has nothing within reach (no candidate grain, wall or surface point):
    /// its sum is then empty, gravity alone. Reads its lists only, not its state.
    #[inline(always)]
    fn nothing_near(&self, i: usize) -> bool {
        // (without contacts between grains the near lists are never built)
        (S::NO_DEM_CONTACTS || !self.grains.has_candidates(i))
            && self.reachable.of(i).is_empty()
            && self.surface.is_none_or(|(_, lists)| lists.of(i).is_empty())
    }

    /// The contact sum of grain i, of predicted state `a`, over everything within its reach,
    /// finished ([`ContactSum::finish`]). Not inlined, so that a grain with nothing near (in
    /// free flight) skips the set-up of the contact terms and the registers they take.
    #[inline(never)]
    fn sum(
        &self,
        i: usize,
        a: &ContactState,
        mut sum: ContactSum<'_>,
        motion: &mut DemMotion,
        moves: bool,
        inertia: &Inertia,
    ) -> (Accelerations, u32) {
        let p = &self.p;
        if !S::NO_DEM_CONTACTS {
            for n in self.grains.neighbours(i, a.r, a.radius) {
                let b = n.p;
                let c = Contact::between(n.dr, a.radius, b.radius, a.v, b.v, a.omega, b.omega);
                let (m_eff, r_eff) = (reduced(a.mass, b.mass), reduced(a.radius, b.radius));
                sum.add::<S>(a.omega, b.tag, &c, m_eff, r_eff, b.omega, p);
            }
        }
        for &k in self.reachable.of(i) {
            let wall = &self.walls[k as usize];
            let (n, delta) = wall.touch(a.r, a.radius);
            if !in_band(delta, a.radius) {
                continue;
            }
            let c = Contact::with_wall(n, delta, a.radius, a.v, a.omega, wall.velocity());
            // a wall is a body of infinite mass and radius: m* = m, R* = R
            let tag = WALL_TAG + k as u64;
            sum.add::<S>(a.omega, tag, &c, a.mass, a.radius, DVec3::ZERO, p);
        }
        // the surface of the wall particles, a wall as the ones above
        if let Some((n, delta, v_wall)) = self.surface.and_then(|(w, lists)| {
            let candidates = lists.of(i).iter().copied();
            w.touch_among(a.r, a.radius, p.law.wall_reach(a.radius), candidates)
        }) {
            let c = Contact::with_wall(n, delta, a.radius, a.v, a.omega, v_wall);
            let tag = PARTICLE_WALL_TAG;
            sum.add::<S>(a.omega, tag, &c, a.mass, a.radius, DVec3::ZERO, p);
        }
        sum.finish(motion, moves, inertia, p.gravity)
    }
}

/// The inverse mass and moment of inertia of a grain, 1/m and 1/I (a step multiplies by them:
/// F·(1/m), T·(1/I)).
#[derive(Copy, Clone, Debug, Default)]
struct Inertia {
    inv_mass: f64,
    inv_inertia: f64,
}

/// A grain's linear and angular accelerations, F/m and T/I: handed from its contact sum to its
/// kick as values, so that the kick does not read back what the sum has just stored (a load
/// that straddles two stores waits for both).
#[derive(Copy, Clone)]
struct Accelerations {
    f: DVec3,
    torque: DVec3,
}

impl Accelerations {
    /// The accelerations stored in `m`.
    #[inline(always)]
    fn of(m: &DemMotion) -> Self {
        Accelerations {
            f: m.f,
            torque: m.torque,
        }
    }
}

/// A DEM simulation: grains, the box, the DEM constants, the walls and the scheme `S`.
pub struct DemSimulation<S: DemScheme> {
    /// The grains, their neighbour structure and the globals.
    pub data: ParticleData<DVec3, DemParticle>,
    /// The box and the run's output schedule.
    pub params: Params,
    /// The DEM constants.
    pub dem: DemParams<S::Law>,
    /// The walls the project declares (at most `MAX_WALLS`, checked in [`DemSimulation::new`]).
    walls: Vec<Wall>,
    /// The surface of the wall particles the grains collide with, if any are given
    /// ([`DemSimulation::set_wall_particles`]; in a coupled scene the fluid's).
    particle_walls: Option<ParticleWalls>,
    work: Working,
    _scheme: PhantomData<S>,
}

impl<S: DemScheme> DemSimulation<S> {
    /// A simulation of `grains` (all owned by this rank) in the box of `params`, with the halo
    /// `halo` and the walls `walls`. Refused, with one line naming the values: a time step above
    /// t_c/10, and at step 0 two grains that overlap or a wall that cuts through a grain.
    pub fn new(
        grains: Vec<DemParticle>,
        params: Params,
        dem: DemParams<S::Law>,
        walls: Vec<Wall>,
        globals: Globals,
        halo: Box<dyn Halo<DVec3, DemParticle>>,
    ) -> Result<Self, SimError> {
        params.validate()?;
        if let Some(face) = (0..6).find(|&f| !params.periodic[f / 2] && params.ghost[f] != 0) {
            return Err(SimError::Config(format!(
                "GHOST[{face}] = {} makes a mirror face, which DEM grains cannot use (a grain \
                 would touch its own image); set it to 0 and declare a Wall::plane there",
                params.ghost[face]
            )));
        }
        if walls.len() > MAX_WALLS {
            return Err(SimError::Config(format!(
                "{} walls are declared, more than the {MAX_WALLS} a contact history tells apart; \
                 make walls of particles instead (DemSimulation::set_wall_particles)",
                walls.len()
            )));
        }
        if let Some(g) = grains.iter().find(|g| g.tag >= WALL_TAG) {
            return Err(SimError::Config(format!(
                "grain tag {} is reserved for walls in the contact history (tags from {WALL_TAG} \
                 up); number the grains below it",
                g.tag
            )));
        }
        // the law's reach for equal radii, and 5 % more: a contact that begins within the
        // coming half step is seen (see `LawConstants::step_force`)
        let support = 1.05 * dem.law.reach(1.0, 1.0);
        let mut sim = DemSimulation {
            data: ParticleData::new(grains, support, halo, globals),
            params,
            dem,
            walls,
            particle_walls: None,
            work: Working {
                near: NearLists::with_skin(NEAR_SKIN).widened(),
                ..Default::default()
            },
            _scheme: PhantomData,
        };
        sim.check_time_step()?;
        sim.data.rebuild()?;
        sim.start()?;
        sim.data.globals.dt = sim.dem.dt;
        Ok(sim)
    }

    /// A run continued from a later restart holds contacts and its accelerations: only the
    /// initial state (step 0) is checked, and given the accelerations a(0) of its positions and
    /// velocities, which the first half kick needs.
    pub(crate) fn start(&mut self) -> Result<(), SimError> {
        if self.data.globals.step == 0 {
            let overlap = self.first_overlap();
            self.data.halo().agree(overlap)?;
            let dt = self.dem.dt;
            self.check_out();
            self.predict(0.5 * dt);
            self.contact_forces(dt, false)?;
            self.check_in();
        }
        Ok(())
    }

    /// Let the grains collide with the wall particles `walls` (every one of the scene, the same
    /// on every rank), laid out at the lattice spacing `spacing`, through the surface
    /// reconstructed from them ([`crate::dem::particle_walls`]): with
    /// [`DemScheme::WALL_PARTICLE_CONTACTS`] (the default), in place of any given before. The
    /// walls stay where they are; their velocity moves their surface (a belt). Along a periodic
    /// axis the walls within the box are kept (a lattice whose spacing divides the box's length
    /// continues across the face) and the grains see their images. Call it after [`DemSimulation::new`], and again
    /// after a restart (the walls are not in the grains' restart). A wall needs at least two
    /// layers: the particles of a single layer have no free side, so the grains see only its
    /// edges. Refused: a spacing that is not a positive number, walls of which no particle has a
    /// free side, and at step 0 a grain that the surface cuts through.
    pub fn set_wall_particles(
        &mut self,
        walls: &[WallParticle],
        spacing: f64,
    ) -> Result<(), SimError> {
        // the walls `ParticleWalls::new` needs
        let pad = ParticleWalls::wall_pad(self.particle_wall_reach(), spacing);
        let periodic = |d: usize| self.params.periodic[d];
        let (rmin, rmax) = (self.params.rmin, self.params.rmax);
        let mut all: Vec<WallParticle> = walls
            .iter()
            .filter(|w| (0..3).all(|d| !periodic(d) || (w.r[d] >= rmin[d] && w.r[d] < rmax[d])))
            .copied()
            .collect();
        for d in (0..3).filter(|&d| periodic(d)) {
            let (lo, hi) = (rmin[d], rmax[d]);
            let shift = DVec3::AXES[d] * (hi - lo);
            let images: Vec<WallParticle> = all
                .iter()
                .flat_map(|w| {
                    let up = (w.r[d] < lo + pad).then_some(WallParticle {
                        r: w.r + shift,
                        ..*w
                    });
                    let down = (w.r[d] > hi - pad).then_some(WallParticle {
                        r: w.r - shift,
                        ..*w
                    });
                    up.into_iter().chain(down)
                })
                .collect();
            all.extend(images);
        }
        self.load_wall_particles(&all, spacing)?;
        self.refuse_hidden_walls(walls.len())?;
        self.start()
    }

    /// The surface of the wall particles `walls` (with their periodic images: every one within
    /// reach of this rank's sub-domain), for the grains of this scene (collective).
    pub(crate) fn load_wall_particles(
        &mut self,
        walls: &[WallParticle],
        spacing: f64,
    ) -> Result<(), SimError> {
        let reach = self.particle_wall_reach();
        let (lower, upper) = self.data.halo().sub_domain();
        self.particle_walls = Some(ParticleWalls::new(walls, spacing, reach, lower, upper)?);
        Ok(())
    }

    /// Refuse, on every rank together, `walls` > 0 wall particles (the same number on every
    /// rank) of which none has a free side on any rank (a single layer without edges): the
    /// grains would not see them.
    pub(crate) fn refuse_hidden_walls(&self, walls: usize) -> Result<(), SimError> {
        let mut surface = [self.particle_walls().map_or(0, |w| w.surface_points()) as f64];
        self.data.halo().sum_all(&mut surface);
        if walls > 0 && surface[0] == 0.0 {
            return Err(SimError::Config(format!(
                "none of the {walls} wall particles has a free side, so the grains would not see \
                 them: lay a wall out in at least two layers (the generators' `layers`)"
            )));
        }
        Ok(())
    }

    /// ρ(R_max), the law's reach over a wall for the largest grain over all ranks, and 5 % more:
    /// the particle-wall contacts' kernels reach at most 2s beyond it.
    pub(crate) fn particle_wall_reach(&self) -> f64 {
        let r_max = self
            .data
            .locals()
            .iter()
            .fold(0.0f64, |r, g| r.max(g.radius));
        let r_max = -self.data.halo().min_all(-r_max);
        1.05 * self.dem.law.wall_reach(r_max)
    }

    /// The walls the project declared.
    pub fn walls(&self) -> &[Wall] {
        &self.walls
    }

    /// The surface of the wall particles, if the grains have one.
    pub fn particle_walls(&self) -> Option<&ParticleWalls> {
        self.particle_walls.as_ref()
    }

    /// The global variables.
    pub fn globals(&self) -> &Globals {
        &self.data.globals
    }

    /// The shortest collision time of the scene: two grains of the smallest mass and radius
    /// (m* = m/2, the seed's `DEM_MIN_REDUCED_MASS`) meeting at the characteristic speed.
    pub fn collision_time(&self) -> Option<f64> {
        let (m, r) = self
            .data
            .locals()
            .iter()
            .fold((f64::INFINITY, f64::INFINITY), |(m, r), p| {
                (m.min(p.mass), r.min(p.radius))
            });
        let m = self.data.halo().min_all(m);
        let r = self.data.halo().min_all(r);
        if !m.is_finite() {
            return None;
        }
        self.dem
            .law
            .collision_time(0.5 * m, 0.5 * r, self.dem.v_char)
    }

    fn check_time_step(&self) -> Result<(), SimError> {
        let dt = self.dem.dt;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(SimError::Config(format!(
                "DEM_DT = {dt} must be a positive number"
            )));
        }
        match self.collision_time() {
            Some(tc) if dt > tc / 10.0 => Err(SimError::Config(format!(
                "the DEM time step {dt:.4e} s is above t_c/10 = {:.4e} s (collision time \
                 t_c = {tc:.4e} s); use t_c/50 = {:.4e} s, or a softer spring",
                tc / 10.0,
                tc / 50.0
            ))),
            _ => Ok(()),
        }
    }

    /// The first pair of grains, or grain and wall, that overlap, as an error naming them.
    fn first_overlap(&self) -> Result<(), SimError> {
        let locals = self.data.locals();
        for (i, a) in locals.iter().enumerate() {
            for (w, wall) in self.walls.iter().enumerate() {
                let (_, delta) = wall.touch(a.r, a.radius);
                if delta > 0.0 {
                    return Err(SimError::Config(format!(
                        "wall {w} ({}) cuts through grain tag {} at the start (overlap {delta:.3e} m); \
                         move the wall or the grains",
                        wall.name(),
                        a.tag
                    )));
                }
            }
            if let Some((_, delta, _)) = self
                .particle_walls()
                .filter(|_| S::WALL_PARTICLE_CONTACTS)
                .and_then(|w| w.touch(a.r, a.radius, self.dem.law.wall_reach(a.radius)))
                .filter(|&(_, delta, _)| delta > 0.0)
            {
                return Err(SimError::Config(format!(
                    "the wall particles' surface cuts through grain tag {} at the start (overlap \
                     {delta:.3e} m); move the walls or the grains",
                    a.tag
                )));
            }
            if S::NO_DEM_CONTACTS {
                continue;
            }
            for n in self.data.neighbours(i) {
                let delta = a.radius + n.p.radius - n.r;
                if delta > 0.0 {
                    let (t1, t2) = (a.tag.min(n.p.tag), a.tag.max(n.p.tag));
                    return Err(SimError::Config(format!(
                        "grains tag {t1} and tag {t2} overlap by {delta:.3e} m at the start; \
                         place them further apart"
                    )));
                }
            }
        }
        Ok(())
    }

    /// One DEM step of Δt = `DEM_DT` (velocity Verlet with rotation), with the project's hooks.
    pub fn step(&mut self, hooks: &mut impl DemHooks) -> Result<(), SimError> {
        let mut once = Some(self.dem.dt);
        self.run(hooks, |_| once.take())
    }

    /// Sub-step the DEM stage over `interval` (a fluid step): n = ⌈interval/DEM_DT⌉ steps of
    /// interval/n, each at most DEM_DT, so the contact resolution never follows the fluid's step.
    pub fn advance(&mut self, interval: f64, hooks: &mut impl DemHooks) -> Result<(), SimError> {
        if !(interval.is_finite() && interval > 0.0) {
            return Err(SimError::Config(format!(
                "a DEM stage cannot advance by {interval}: the interval must be a positive number"
            )));
        }
        let n = (interval / self.dem.dt).ceil().max(1.0) as u64;
        let dt = interval / n as f64;
        let mut left = n;
        self.run(hooks, |_| {
            left = left.checked_sub(1)?;
            Some(dt)
        })
    }

    /// Step to time `end` with steps of DEM_DT, the last one shortened to end exactly there (a
    /// step of at most DEM_DT·(1 + 1e-9) finishes the interval), calling `progress` with the
    /// globals before the first step and after each: a run between two outputs.
    pub fn run_until(
        &mut self,
        end: f64,
        hooks: &mut impl DemHooks,
        mut progress: impl FnMut(&Globals),
    ) -> Result<(), SimError> {
        let (dt, eps) = (self.dem.dt, 1e-9 * self.dem.dt);
        self.run(hooks, |g| {
            progress(g);
            let left = end - g.time;
            if left < eps {
                None
            } else if left < dt * (1.0 + 1e-9) {
                Some(left)
            } else {
                Some(dt)
            }
        })
    }

    /// Steps of the lengths `next` gives (given the globals; `None` ends the run), on the
    /// working state: the grains are checked out at the start and written back at the end,
    /// also when a step fails.
    fn run(
        &mut self,
        hooks: &mut impl DemHooks,
        mut next: impl FnMut(&Globals) -> Option<f64>,
    ) -> Result<(), SimError> {
        self.check_out();
        let mut result = Ok(());
        while let Some(dt) = next(&self.data.globals) {
            result = self.step_by(dt, hooks);
            if result.is_err() {
                break;
            }
        }
        self.check_in();
        result
    }

    /// Fill the working state from the grains (after a rebuild, or before a run of steps).
    fn check_out(&mut self) {
        let w = &mut self.work;
        let locals = self.data.locals();
        w.checked_out = true;
        w.motion.clear();
        w.motion.par_extend(locals.par_iter().map(|g| g.motion()));
        w.bodies.clear();
        w.bodies.par_extend(locals.par_iter().map(|g| g.body()));
        w.moves.clear();
        w.moves
            .par_extend(locals.par_iter().map(|g| g.iam == Kind::Dem));
        w.inertia.clear();
        w.inertia.par_extend(w.bodies.par_iter().map(|b| Inertia {
            inv_mass: b.inv_mass,
            inv_inertia: b.inv_inertia,
        }));
        w.contacts.clear();
        w.contacts
            .par_extend(locals.par_iter().map(|g| g.contacts as u32));
        // only the histories in use are read: those of grains that touch nothing stay stale
        w.history.resize(locals.len(), History::EMPTY);
        w.history
            .par_iter_mut()
            .zip(locals.par_iter())
            .filter(|(_, g)| held::<S>(g.contacts as u32) > 0)
            .for_each(|(h, g)| *h = History::of(g));
        w.next.resize(locals.len(), History::EMPTY);
        // the owned grains' radius, mass and tag, which the drift's pass leaves as they are
        w.predicted
            .resize(self.data.all().len(), ContactState::default());
        w.predicted[..locals.len()]
            .par_iter_mut()
            .zip(locals.par_iter())
            .for_each(|(p, g)| *p = g.ghost());
        let (walls, margin) = (&self.walls, self.data.skin());
        w.reachable_walls
            .fill(walls.len(), &mut vec![(); locals.len()], |i, list| {
                let g = &locals[i];
                let reachable = walls.iter().map(|w| w.within_reach(g.r, g.radius, margin));
                list.extend((0..).zip(reachable).filter(|&(_, r)| r).map(|(k, _)| k));
            });
        if let Some(walls) = self
            .particle_walls
            .as_ref()
            .filter(|_| S::WALL_PARTICLE_CONTACTS)
        {
            let motion = &w.motion;
            walls.list(
                &mut w.wall_lists,
                locals.len(),
                |i| motion[i].r,
                self.data.skin(),
            );
        }
        if S::COUPLED {
            w.fluid.clear();
            w.fluid.par_extend(locals.par_iter().map(|g| g.fluid));
            if S::DEM_BLOCK {
                let mean = block_mean(self.data.halo(), w.fluid.iter().copied().zip(&w.bodies));
                w.fluid.iter_mut().for_each(|a| *a = mean);
            }
        }
    }

    /// Write the working state back into the grains: each owned grain takes its motion and
    /// contact history, each ghost its owner's position and velocities (through the halo, in the
    /// buffer of the predicted states: they are predicted again before the next contact sum).
    fn check_in(&mut self) {
        if !self.work.checked_out {
            return;
        }
        let w = &mut self.work;
        let n = w.contacts.len();
        w.predicted[..n]
            .par_iter_mut()
            .zip(w.motion.par_iter().zip(w.bodies.par_iter()))
            .for_each(|(p, (m, b))| *p = ContactState::of(m, b, m.v, m.omega));
        self.data.sync_ghost_states(&mut w.predicted);
        let (locals, ghosts) = self.data.all_mut().split_at_mut(n);
        ghosts
            .par_iter_mut()
            .zip(w.predicted[n..].par_iter())
            .for_each(|(g, s)| g.set_ghost(s));
        locals
            .par_iter_mut()
            .zip(w.motion.par_iter())
            .enumerate()
            .for_each(|(i, (g, m))| {
                g.set_motion(m);
                // the slots in use, then those in use before freed (the slots beyond a grain's
                // count are free in the grain)
                let (h, now) = (&w.history[i], held::<S>(w.contacts[i]));
                let before = held::<S>(g.contacts as u32);
                g.contacts = w.contacts[i] as f64;
                g.touching[..now].copy_from_slice(&h.touching[..now]);
                g.springs[..now].copy_from_slice(&h.springs[..now]);
                for k in now..before {
                    (g.touching[k], g.springs[k]) = (NO_CONTACT, DVec3::ZERO);
                }
            });
    }

    fn step_by<H: DemHooks>(&mut self, dt: f64, hooks: &mut H) -> Result<(), SimError> {
        let t0 = Instant::now();
        let (moved, ghosts) = self.kick_drift(dt);
        let t1 = Instant::now();
        self.refresh(moved, ghosts, 0.5 * dt)?;
        self.data.globals.timers.rebuild += t1.elapsed().as_secs_f64();
        let t1 = Instant::now();
        // the second half kick runs inside the contact sum when nothing comes between them
        let fused = !H::AFTER_FORCES && !S::DEM_BLOCK;
        let mut sound = self.contact_forces(dt, fused)?;
        self.data.globals.timers.force += t1.elapsed().as_secs_f64();
        let n = self.work.contacts.len();
        if !fused {
            hooks.after_forces(Grains {
                motion: &mut self.work.motion[..n],
                bodies: &self.work.bodies[..n],
                globals: &self.data.globals,
            });
            sound = self.kick(dt);
        }
        self.data.globals.time += dt;
        self.data.globals.step += 1;
        self.data.globals.dt = dt;
        hooks.after_step(Grains {
            motion: &mut self.work.motion[..n],
            bodies: &self.work.bodies[..n],
            globals: &self.data.globals,
        });
        // a state that is not finite is named by the grains' own check (collective)
        let sound = self.data.halo().min_all(if sound { 1.0 } else { 0.0 }) == 1.0;
        if !sound {
            self.check_in();
            self.data.check_finite()?;
        }
        self.data.globals.timers.step += t0.elapsed().as_secs_f64();
        Ok(())
    }

    /// Bring the lists and ghosts up to date after the drift, given the largest displacement
    /// of an owned grain since the last rebuild and whether the drift's pass wrote the ghosts'
    /// predicted states (`ghosts`): while the lists hold, the ghosts take their owners'
    /// predicted states (which come from the drift), through the halo unless the drift wrote
    /// them; else the grains are written back, rebuilt and checked out again, and every
    /// predicted state computed. `half` = Δt/2.
    fn refresh(&mut self, moved: f64, ghosts: bool, half: f64) -> Result<(), SimError> {
        let moved = -self.data.halo().min_all(-moved);
        if self.data.lists_hold(moved) {
            if !ghosts {
                self.data.sync_ghost_states(&mut self.work.predicted);
            }
            return Ok(());
        }
        // the new lists are tested afresh (the near lists of the old ones never hold)
        self.work.near_tested = 0;
        self.check_in();
        if let Err(e) = self.data.rebuild() {
            // the rebuild may have moved, wrapped or sent away grains: the working state no
            // longer matches them, and must not be written back over them
            self.work.clear();
            return Err(e);
        }
        self.check_out();
        self.predict(half);
        Ok(())
    }

    /// Make the near lists hold every contact of the predicted states (as the contact sum
    /// starts): rebuilt from the Verlet lists unless they still hold. Each rank decides alone:
    /// the contact sum tests every candidate, so which build of the near lists it runs over
    /// never changes a result.
    fn hold_near_lists(&mut self) {
        let tested = std::mem::take(&mut self.work.near_tested);
        if S::NO_DEM_CONTACTS {
            return;
        }
        let (support, w) = (self.data.support(), &mut self.work);
        let n = w.contacts.len();
        let lists = self.data.lists();
        if !w.near.hold_from(lists, &w.predicted, tested, support) {
            w.near.build(lists, &w.predicted, n, support);
            if let Some(images) = self.data.halo().images().filter(|im| im.owners() == n) {
                w.near.share_budgets(images);
            }
        }
    }

    /// The predicted state ([`Working::predicted`]) of every grain, `half` = Δt/2: the owned
    /// grains' from their working motion, the ghosts' from their own (as the rebuild made them).
    fn predict(&mut self, half: f64) {
        let w = &mut self.work;
        let n = w.contacts.len();
        let (owned, ghosts) = w.predicted.split_at_mut(n);
        owned
            .par_iter_mut()
            .zip(w.motion.par_iter().zip(w.bodies.par_iter()))
            .for_each(|(p, (m, b))| *p = predicted::<S>(m, b, half));
        ghosts
            .par_iter_mut()
            .zip(self.data.all()[n..].par_iter())
            .for_each(|(p, g)| {
                let (v, omega) = predicted_velocities::<S>(&g.motion(), g.iam == Kind::Dem, half);
                *p = ContactState {
                    v,
                    omega,
                    ..g.ghost()
                };
            });
    }

    /// Step 1: half kick with the last accelerations, then drift, and the owned grains'
    /// predicted states, with their ghosts' when all ghosts are images of owned grains
    /// ([`Halo::images`]), each tested against the near lists ([`Working::near_tested`]).
    /// Returns the largest displacement of an owned grain since the last rebuild (infinite if
    /// a position is not finite, so the rebuild's check names it), and whether the ghosts'
    /// states were written.
    fn kick_drift(&mut self, dt: f64) -> (f64, bool) {
        let half = 0.5 * dt;
        let n = self.work.contacts.len();
        let (built, support) = (self.data.built_positions(), self.data.support());
        let w = &mut self.work;
        let (motion, moves) = (&mut w.motion[..n], &w.moves[..n]);
        let (owned, ghosts) = w.predicted.split_at_mut(n);
        let images = self.data.halo().images().filter(|im| im.owners() == n);
        let writer = images.map(|im| im.writer(ghosts));
        let (fluid, near) = (&w.fluid, &w.near);
        let displacement = |m: &DemMotion, r0: Option<&DVec3>| -> f64 {
            let d2 = r0.map_or(f64::INFINITY, |r0| (m.r - *r0).length_squared());
            if d2.is_nan() {
                f64::INFINITY
            } else {
                d2
            }
        };
        // in chunks, each a plain loop over its grains, then one over their images
        let (moved2, near_holds) = motion
            .par_chunks_mut(PIECE)
            .zip(moves.par_chunks(PIECE).zip(owned.par_chunks_mut(PIECE)))
            .enumerate()
            .map(move |(c, (motion, (moves, owned)))| {
                let first = c * PIECE;
                let (mut moved2, mut holds) = (0.0f64, true);
                let count = motion.len();
                let (moves, owned) = (&moves[..count], &mut owned[..count]);
                for k in 0..count {
                    prefetch(motion, k + AHEAD);
                    prefetch(owned, k + AHEAD);
                    prefetch(built, first + k + 2 * AHEAD);
                    near.prefetch_point(first + k + 2 * AHEAD);
                    let (i, m, p) = (first + k, &mut motion[k], &mut owned[k]);
                    if !S::FIXED_DEM && moves[k] {
                        m.v += kick_acceleration::<S>(m.f, fluid, i) * half;
                        m.omega += m.torque * half;
                        m.r += m.v * dt;
                    }
                    // (radius, mass and tag are the check-out's)
                    let (v, omega) = predicted_velocities::<S>(m, moves[k], half);
                    (p.r, p.v, p.omega) = (m.r, v, omega);
                    holds &= S::NO_DEM_CONTACTS || near.holds_point(i, p, support);
                    moved2 = moved2.max(displacement(m, built.get(i)));
                }
                if let Some(writer) = &writer {
                    let ghost_holds = |g, image: &ContactState| {
                        holds &= S::NO_DEM_CONTACTS || near.holds_point(n + g, image, support);
                    };
                    // SAFETY: each chunk of owners is one task's, so no two write an image
                    unsafe { writer.set(first..first + owned.len(), owned, ghost_holds) };
                }
                (moved2, holds)
            })
            .reduce(|| (0.0, true), |(d1, h1), (d2, h2)| (d1.max(d2), h1 && h2));
        let written = images.is_some();
        w.near_tested = match (near_holds, written) {
            (false, _) => 0,
            (true, false) => n,
            (true, true) => w.predicted.len(),
        };
        (moved2.sqrt(), written)
    }

    /// Step 3: the second half kick. Returns true if every owned grain's motion is finite.
    fn kick(&mut self, dt: f64) -> bool {
        let half = 0.5 * dt;
        let n = self.work.contacts.len();
        let (motion, moves) = (&mut self.work.motion[..n], &self.work.moves[..n]);
        let fluid = &self.work.fluid;
        motion
            .par_iter_mut()
            .zip(moves.par_iter())
            .enumerate()
            .map(|(i, (m, &moves))| {
                second_half_kick::<S>(m, Accelerations::of(m), moves, fluid, i, half)
            })
            .reduce(|| true, |a, b| a && b)
    }

    /// Step 2: the accelerations of every grain from its contacts, the walls and gravity, from
    /// the predicted states; with `kick`, each grain's second half kick (step 3) follows its
    /// sum at once. Returns true if every owned grain's motion is finite (checked with `kick`
    /// only).
    fn contact_forces(&mut self, dt: f64, kick: bool) -> Result<bool, SimError> {
        self.hold_near_lists();
        let p = DemParams { dt, ..self.dem };
        let half = 0.5 * dt;
        let w = &mut self.work;
        let (walls, gravity, data) = (&self.walls, p.gravity, &self.data);
        let particle_walls = self
            .particle_walls
            .as_ref()
            .filter(|_| S::WALL_PARTICLE_CONTACTS);
        let (predicted, moves, inertia, fluid, wall_lists, near) = (
            &w.predicted,
            &w.moves,
            &w.inertia,
            &w.fluid,
            &w.wall_lists,
            w.near.lists(),
        );
        let n = w.contacts.len();
        let scene = Scene::<S> {
            grains: data.packed_sweep(near, predicted),
            walls,
            reachable: &w.reachable_walls,
            surface: particle_walls.map(|w| (w, wall_lists)),
            p,
        };
        let (most, sound) = w.motion[..n]
            .par_iter_mut()
            .zip(w.contacts.par_iter_mut())
            .zip(w.history.par_iter().zip(w.next.par_iter_mut()))
            .zip(
                predicted[..n]
                    .par_iter()
                    .zip(moves.par_iter().zip(inertia.par_iter())),
            )
            .enumerate()
            .with_max_len(BALANCE)
            .map(
                move |(i, (((motion, count), (old, new)), (a, (&moves, inertia))))| {
                    // (the sum is made in each branch, so that the empty one stays in registers)
                    let (acc, touching) = if scene.nothing_near(i) {
                        // (the radius is the torque's arm, and there is no contact: a grain in
                        // free flight does not read its predicted state)
                        let sum = ContactSum::new::<S>(count, old, new, 0.0);
                        sum.finish(motion, moves, inertia, gravity)
                    } else {
                        let sum = ContactSum::new::<S>(count, old, new, a.radius);
                        scene.sum(i, a, sum, motion, moves, inertia)
                    };
                    let sound = !kick || second_half_kick::<S>(motion, acc, moves, fluid, i, half);
                    (touching, sound)
                },
            )
            .reduce(|| (0, true), |(c1, s1), (c2, s2)| (c1.max(c2), s1 && s2));
        std::mem::swap(&mut w.history, &mut w.next);
        // the first grain that touches more bodies than its history holds (with friction)
        let overflow = (S::FRICTION && most as usize > MAX_CONTACTS)
            .then(|| w.contacts.iter().position(|&c| c as usize > MAX_CONTACTS))
            .flatten();
        let local = match overflow {
            Some(i) => Err(SimError::BlowUp {
                step: self.data.globals.step,
                time: self.data.globals.time,
                tag: self.work.bodies[i].tag,
                what: format!(
                    "touches {} bodies, more than the {MAX_CONTACTS} its contact history holds \
                     (MAX_CONTACTS); the packing is overcompressed or the spring too soft",
                    self.work.contacts[i]
                ),
            }),
            None => Ok(()),
        };
        self.data.halo().agree(local)?;
        if S::DEM_BLOCK {
            self.block_motion();
        }
        Ok(sound)
    }

    /// `DEM_BLOCK`: every moving grain takes the mean acceleration of all (summed over the ranks)
    /// and no rotation, so the grains move as one rigid block. The sum is split-independent
    /// ([`crate::halo::exact_sum`]), so a block run is bit-identical on any number of threads
    /// and ranks.
    fn block_motion(&mut self) {
        let n = self.work.contacts.len();
        let (motion, bodies) = (&mut self.work.motion[..n], &self.work.bodies[..n]);
        let mean = block_mean(self.data.halo(), motion.iter().map(|m| m.f).zip(bodies));
        for (m, _) in motion
            .iter_mut()
            .zip(bodies)
            .filter(|(_, b)| b.iam == Kind::Dem)
        {
            m.f = mean;
            m.torque = DVec3::ZERO;
        }
    }
}

/// The mass-weighted mean of the accelerations of the moving grains among `grains` (each with
/// its body), summed over the ranks: the acceleration of a rigid block.
fn block_mean<'a>(
    halo: &dyn Halo<DVec3, DemParticle>,
    grains: impl Iterator<Item = (DVec3, &'a Body)> + Clone,
) -> DVec3 {
    let moving = grains.filter(|(_, b)| b.iam == Kind::Dem);
    block_acceleration(halo, moving.map(|(a, b)| (a * b.mass, b.mass)))
}

/// The acceleration Σf/Σm of a rigid block from the force f and mass m of each of this rank's
/// grains in it, summed over the ranks independently of the split
/// ([`crate::halo::exact_sum::split_independent_sum`]).
pub fn block_acceleration(
    halo: &dyn Halo<DVec3, DemParticle>,
    grains: impl Iterator<Item = (DVec3, f64)> + Clone,
) -> DVec3 {
    let sum = split_independent_sum(halo, grains.map(|(f, m)| [f.x, f.y, f.z, m]));
    DVec3::new(sum[0], sum[1], sum[2]) / sum[3]
}

/// The acceleration a kick applies to owned grain `i` of contact and body acceleration `f`:
/// `f`, and with `COUPLED` the fluid's on top (nothing read or added otherwise).
#[inline(always)]
fn kick_acceleration<S: DemScheme>(f: DVec3, fluid: &[DVec3], i: usize) -> DVec3 {
    if S::COUPLED {
        f + fluid[i]
    } else {
        f
    }
}

/// The second half kick of owned grain `i` of accelerations `a` (if it `moves`:
/// v ← v + (Δt/2)(a + a_fluid), ω ← ω + (Δt/2) α, `half` = Δt/2). Returns true if its motion is
/// finite (false also for a motion of components near f64::MAX: the caller then checks).
#[inline(always)]
fn second_half_kick<S: DemScheme>(
    m: &mut DemMotion,
    a: Accelerations,
    moves: bool,
    fluid: &[DVec3],
    i: usize,
    half: f64,
) -> bool {
    if !S::FIXED_DEM && moves {
        m.v += kick_acceleration::<S>(a.f, fluid, i) * half;
        m.omega += a.torque * half;
    }
    // one test of the sum: a NaN or an infinity among the terms makes it NaN or infinite (it
    // can overflow only where a term is near f64::MAX, and a false alarm costs a check only)
    (m.r + m.v + m.omega + a.f).element_sum().is_finite()
}
