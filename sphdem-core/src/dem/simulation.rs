//! The DEM stage: grains in their own container (own cell grid, lists, halo and ghosts), their
//! contacts with each other and with the walls a project declares, and velocity Verlet with
//! rotation (Allen & Tildesley, the scheme of LIGGGHTS):
//!
//! 1. v ← v + (Δt/2) a, ω ← ω + (Δt/2) α; r ← r + Δt v (half kick, drift);
//! 2. refresh the neighbour structure and ghosts; contact forces and torques at the new
//!    positions, with the velocities predicted to the full step, v + (Δt/2) a_old (the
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
use super::particle::{DemParticle, MAX_CONTACTS, NO_CONTACT, WALL_TAG};
use super::scheme::DemScheme;
use super::wall::Wall;
use crate::data::ParticleData;
use crate::error::SimError;
use crate::globals::Globals;
use crate::halo::Halo;
use crate::neighbours::Located;
use crate::params::Params;
use crate::particle::Kind;
use glam::DVec3;
use rayon::prelude::*;
use std::marker::PhantomData;
use std::time::Instant;

/// Code a DEM project inserts into the step.
pub trait DemHooks {
    /// After the contact forces and gravity, before the second half kick: body forces added to
    /// `f` here act on this step. Ghosts are in step with their owners' positions and
    /// half-step velocities; the lists are valid.
    fn after_forces(&mut self, _data: &mut ParticleData<DVec3, DemParticle>) {}
    /// After the step: every grain has its full-step velocity.
    fn after_step(&mut self, _data: &mut ParticleData<DVec3, DemParticle>) {}
}

/// Hooks that do nothing.
impl DemHooks for crate::hooks::NoHooks {}

/// What a grain's contacts read of the other body: its position, radius, mass and tag, and its
/// velocities predicted to the full step, v + (Δt/2) a and ω + (Δt/2) α (see the module
/// documentation). Packed for all grains, ghosts included, once per contact evaluation.
#[derive(Copy, Clone, Debug, Default)]
struct Predicted {
    r: DVec3,
    v: DVec3,
    omega: DVec3,
    radius: f64,
    mass: f64,
    tag: u64,
}

impl Predicted {
    /// The predicted state of grain `g` at a half step `half` = Δt/2 (the velocities of a grain
    /// that does not move, `FIXED_DEM` or a boundary grain, are taken as they are).
    #[inline(always)]
    fn of<S: DemScheme>(g: &DemParticle, half: f64) -> Self {
        let (v, omega) = if S::FIXED_DEM || g.iam != Kind::Dem {
            (g.v, g.omega)
        } else {
            (g.v + g.f * half, g.omega + g.torque * half)
        };
        Predicted {
            r: g.r,
            v,
            omega,
            radius: g.radius,
            mass: g.mass,
            tag: g.tag,
        }
    }
}

impl Located<DVec3> for Predicted {
    #[inline(always)]
    fn position(&self) -> DVec3 {
        self.r
    }
    #[inline(always)]
    fn smoothing_length(&self) -> f64 {
        self.radius
    }
}

/// The contact sum of one grain a, built in place: the force and torque of the bodies it
/// touches, and its new contact history written over the old, which is read from a copy.
struct ContactSum<'a> {
    grain: &'a mut DemParticle,
    /// The history as it was before this evaluation (the first `held` slots are in use).
    old_touching: [u64; MAX_CONTACTS],
    old_springs: [DVec3; MAX_CONTACTS],
    held: usize,
    force: DVec3,
    torque: DVec3,
    contacts: usize,
}

impl<'a> ContactSum<'a> {
    /// An empty sum for `grain`, holding a copy of its history (copied only if it has one).
    #[inline(always)]
    fn new(grain: &'a mut DemParticle) -> Self {
        let held = grain
            .touching
            .iter()
            .position(|&t| t == NO_CONTACT)
            .unwrap_or(MAX_CONTACTS);
        let (mut old_touching, mut old_springs) =
            ([NO_CONTACT; MAX_CONTACTS], [DVec3::ZERO; MAX_CONTACTS]);
        if held > 0 {
            old_touching[..held].copy_from_slice(&grain.touching[..held]);
            old_springs[..held].copy_from_slice(&grain.springs[..held]);
        }
        ContactSum {
            grain,
            old_touching,
            old_springs,
            held,
            force: DVec3::ZERO,
            torque: DVec3::ZERO,
            contacts: 0,
        }
    }

    /// The tangential spring towards body `tag` before this evaluation (zero if none).
    #[inline(always)]
    fn old_spring(&self, tag: u64) -> DVec3 {
        self.old_touching[..self.held]
            .iter()
            .position(|&t| t == tag)
            .map_or(DVec3::ZERO, |k| self.old_springs[k])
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
            self.torque += (c.n * -self.grain.radius).cross(ft);
            let k = self.contacts;
            if k < MAX_CONTACTS {
                self.grain.touching[k] = other;
                self.grain.springs[k] = spring;
            }
        }
        if S::ROLLING {
            self.torque += p.rolling.torque(omega_a, omega_b, r_eff, fn_mag);
        }
        self.contacts += 1;
    }

    /// Store the sum in the grain: its accelerations (a moving grain only) with gravity, its
    /// contact count, and free slots behind its new history. True if it touches more bodies
    /// than the history holds (with friction).
    #[inline(always)]
    fn finish<S: DemScheme>(self, gravity: DVec3) -> bool {
        let a = self.grain;
        if a.iam == Kind::Dem {
            a.f = self.force / a.mass + gravity;
            a.torque = self.torque / a.inertia;
        }
        a.contacts = self.contacts as f64;
        let kept = if S::FRICTION {
            self.contacts.min(MAX_CONTACTS)
        } else {
            0
        };
        for k in kept..self.held {
            a.touching[k] = NO_CONTACT;
            a.springs[k] = DVec3::ZERO;
        }
        S::FRICTION && self.contacts > MAX_CONTACTS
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
    /// The walls the project declares.
    pub walls: Vec<Wall>,
    predicted: Vec<Predicted>,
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
            predicted: Vec::new(),
            _scheme: PhantomData,
        };
        sim.check_time_step()?;
        sim.data.rebuild()?;
        // a run continued from a later restart holds contacts and its accelerations: only the
        // initial state is checked, and given the accelerations a(0) of its positions and
        // velocities, which the first half kick needs
        if sim.data.globals.step == 0 {
            let overlap = sim.first_overlap();
            sim.data.halo().agree(overlap)?;
            let dt = sim.dem.dt;
            sim.contact_forces(dt)?;
            sim.data.sync_ghosts();
        }
        sim.data.globals.dt = sim.dem.dt;
        Ok(sim)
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
        let dt = self.dem.dt;
        self.step_by(dt, hooks)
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
        for _ in 0..n {
            self.step_by(dt, hooks)?;
        }
        Ok(())
    }

    fn step_by(&mut self, dt: f64, hooks: &mut impl DemHooks) -> Result<(), SimError> {
        let t0 = Instant::now();
        self.kick_drift(dt);
        let t1 = Instant::now();
        self.data.refresh()?;
        self.data.globals.timers.rebuild += t1.elapsed().as_secs_f64();
        let t1 = Instant::now();
        self.contact_forces(dt)?;
        self.data.globals.timers.force += t1.elapsed().as_secs_f64();
        hooks.after_forces(&mut self.data);
        self.kick(dt);
        self.data.globals.time += dt;
        self.data.globals.step += 1;
        self.data.globals.dt = dt;
        hooks.after_step(&mut self.data);
        self.data.check_finite()?;
        self.data.globals.timers.step += t0.elapsed().as_secs_f64();
        Ok(())
    }

    /// Step 1: half kick with the last accelerations, then drift.
    fn kick_drift(&mut self, dt: f64) {
        if S::FIXED_DEM {
            return;
        }
        let half = 0.5 * dt;
        self.data.locals_mut().par_iter_mut().for_each(|p| {
            if p.iam == Kind::Dem {
                p.v += p.f * half;
                p.omega += p.torque * half;
                p.r += p.v * dt;
            }
        });
    }

    /// Step 3: the second half kick.
    fn kick(&mut self, dt: f64) {
        if S::FIXED_DEM {
            return;
        }
        let half = 0.5 * dt;
        self.data.locals_mut().par_iter_mut().for_each(|p| {
            if p.iam == Kind::Dem {
                p.v += p.f * half;
                p.omega += p.torque * half;
            }
        });
    }

    /// Step 2: the accelerations of every grain from its contacts, the walls and gravity.
    fn contact_forces(&mut self, dt: f64) -> Result<(), SimError> {
        let p = DemParams { dt, ..self.dem };
        let half = 0.5 * dt;
        let mut predicted = std::mem::take(&mut self.predicted);
        self.data
            .pack(&mut predicted, |g| Predicted::of::<S>(g, half));
        let walls = &self.walls;
        let gravity = p.gravity;
        let all = &predicted;
        let overflow = self.data.update_from(all, |i, grain, neighbours| {
            let a = all[i];
            let mut sum = ContactSum::new(grain);
            if !S::NO_DEM_CONTACTS {
                for n in neighbours {
                    let b = n.p;
                    let c = Contact::between(n.dr, a.radius, b.radius, a.v, b.v, a.omega, b.omega);
                    let (m_eff, r_eff) = (reduced(a.mass, b.mass), reduced(a.radius, b.radius));
                    sum.add::<S>(a.omega, b.tag, &c, m_eff, r_eff, b.omega, &p);
                }
            }
            for (w, wall) in walls.iter().enumerate() {
                let (n, delta) = wall.touch(a.r, a.radius);
                if delta <= -a.radius {
                    continue;
                }
                let c = Contact::with_wall(n, delta, a.radius, a.v, a.omega, wall.velocity());
                // a wall is a body of infinite mass and radius: m* = m, R* = R
                let tag = WALL_TAG + w as u64;
                sum.add::<S>(a.omega, tag, &c, a.mass, a.radius, DVec3::ZERO, &p);
            }
            sum.finish::<S>(gravity)
        });
        self.predicted = predicted;
        let local = match overflow.map(|i| &self.data.locals()[i]) {
            Some(a) => Err(SimError::BlowUp {
                step: self.data.globals.step,
                time: self.data.globals.time,
                tag: a.tag,
                what: format!(
                    "touches {} bodies, more than the {MAX_CONTACTS} its contact history holds \
                     (MAX_CONTACTS); the packing is overcompressed or the spring too soft",
                    a.contacts
                ),
            }),
            None => Ok(()),
        };
        self.data.halo().agree(local)?;
        if S::DEM_BLOCK {
            self.block_motion();
        }
        Ok(())
    }

    /// `DEM_BLOCK`: every moving grain takes the mean acceleration of all (summed over the ranks)
    /// and no rotation, so the grains move as one rigid block. The sum over ranks adds the ranks'
    /// partial sums, so a block run is bit-identical on any number of threads but not of ranks.
    fn block_motion(&mut self) {
        let locals = self.data.locals();
        let mut sum = [0.0; 4];
        for a in locals.iter().filter(|a| a.iam == Kind::Dem) {
            sum[0] += a.f.x * a.mass;
            sum[1] += a.f.y * a.mass;
            sum[2] += a.f.z * a.mass;
            sum[3] += a.mass;
        }
        self.data.halo().sum_all(&mut sum);
        let mean = DVec3::new(sum[0], sum[1], sum[2]) / sum[3];
        for a in self
            .data
            .locals_mut()
            .iter_mut()
            .filter(|a| a.iam == Kind::Dem)
        {
            a.f = mean;
            a.torque = DVec3::ZERO;
        }
    }
}
