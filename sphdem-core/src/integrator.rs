//! The DKD leapfrog of the original (original-behaviour.md section 2.6) with its hooks.
//!
//! With δ0 the previous timestep and δ1 the new one, a step is
//! - start:  r += δ0/2·v̂;  v0 = v;  v, v̂ += δ0/2·f;  ρ += δ0/2·dρ/dt;  t += δ0/2;  zero forces;
//!   the density reinitialisation when due (`REINIT_DENS_*`, [`crate::sph::reinit`]);
//! - middle: rebuild; P = EOS(ρ); f += pressure + viscosity at the midpoint; δ1 = min of the
//!   limits; v = v̂ = v0 + (δ0 + δ1)/2·f (×0.98 while t < DAMPTIME);
//! - end:    r += δ1/2·v̂;  t += δ1/2;  rebuild;  dρ/dt at the end state (with `DELTA_SPH`, the
//!   density diffusion of [`crate::sph::density_diffusion`]; with `CORRECTED_GRADIENT`, the
//!   corrected ∇W of [`crate::sph::corrected_gradient`]);  ρ += δ1/2·dρ/dt;
//!   with `PARTICLE_SHIFTING`, the particle shift (its sums come from the same neighbour sweep).
//!
//! With `VAR_H` ([`crate::sph::grad_h`]) h = HFAC (m/ρ)^{1/d} is set again after each half update
//! of ρ (after the reinitialisation and the shift), the grad-h factors Ω are computed in a sweep
//! before the midpoint forces (and within the continuity sum), and the pressure force and
//! continuity equation take their grad-h forms.
//!
//! "Rebuild" refreshes the ghosts and reuses the Verlet lists while no particle has moved more
//! than half their skin; otherwise it migrates, re-sorts and rebuilds everything. Both pair
//! sums run unfiltered through the near lists (the Verlet candidates within a 5 % skin of the
//! support), rebuilt from the Verlet lists whenever a particle has moved half that skin since
//! they were built: about every third sweep at a CFL timestep.
//!
//! So positions follow r_{n+1} = r_n + δ0/2 v_n + δ1/2 v_{n+1} and velocities are kicked once by the
//! midpoint force. The first step has δ0 = 0. sphBoundary particles drift with their v̂ and are
//! never kicked. Everything a step needs is in the particles and `Globals`, so a run restarted
//! from a restart file continues bit for bit.

use crate::boundary::dummy::{WallExtrapolation, WallState};
use crate::boundary::BoundaryForce;
use crate::data::ParticleData;
use crate::error::SimError;
use crate::globals::Globals;
use crate::halo::Halo;
use crate::hooks::CustomSim;
use crate::kernel::{KernelShape, KernelValue, Normalised, ScaledKernel};
use crate::lanes::{Group, Lanes, Real, Wide, GROUP};
use crate::neighbours::{equal_smoothing_lengths, Located, NearLists};
use crate::params::Params;
use crate::particle::{if_sph_or_sph_boundary, Kind, Particle};
use crate::scheme::Scheme;
use crate::species::Species;
use crate::sph::continuity::dddt_term;
use crate::sph::corrected_gradient::{CorrectionSums, GradientCorrection};
use crate::sph::density_diffusion::diffusion_term;
use crate::sph::eos::{tait_pressure, Exponent};
use crate::sph::grad_h::{self, omega, omega_term, smoothing_length};
use crate::sph::pair_state::{EndState, ForceState};
use crate::sph::pressure::pressure_term;
use crate::sph::reinit::{self, DensityReinit};
use crate::sph::shifting::ShiftSums;
use crate::sph::viscosity::{ViscConsts, Viscosity};
use crate::sph::Pair;
use crate::timestep;
use crate::vector::Vector;
use rayon::prelude::*;
use std::marker::PhantomData;
use std::time::Instant;

/// What the force sum produces for one particle.
#[derive(Copy, Clone, Debug, Default)]
struct ForceSum<V: Vector> {
    fp: V,
    fv: V,
    /// Largest signal velocity over the pairs.
    vsig: f64,
    /// Smallest h̄ over the pairs.
    hbar: f64,
}

/// What the end-of-step sum produces for one particle.
#[derive(Copy, Clone, Debug, Default)]
struct EndSum<V: Vector> {
    dddt: f64,
    /// Ω at the end state (`VAR_H`).
    omega: f64,
    shift: ShiftSums<V>,
}

/// Whether `p`'s density evolves by continuity: a fluid particle, or an sphBoundary particle
/// unless the walls are dummies, whose density comes from the fluid's pressure.
#[inline(always)]
fn evolves_density<S: Scheme>(p: &Particle<S::V>) -> bool {
    p.iam == Kind::Sph || (p.iam == Kind::SphBoundary && !S::DUMMY_WALLS)
}

/// A simulation: particles, parameters and the compile-time scheme `S`.
pub struct Simulation<S: Scheme> {
    /// The particles, their neighbour structure and the globals.
    pub data: ParticleData<S::V>,
    /// The run-time constants.
    pub params: Params,
    visc: ViscConsts,
    inv_w_psep: f64,
    force_states: Vec<ForceState<S::V>>,
    forces: Vec<ForceSum<S::V>>,
    /// The near lists every pair sum runs through.
    near: NearLists<S::V>,
    end_states: Vec<EndState<S::V>>,
    end_sums: Vec<EndSum<S::V>>,
    /// Ω of each local particle (`VAR_H`), before the midpoint forces.
    omegas: Vec<f64>,
    reinit: DensityReinit<S::V>,
    corrections: Vec<GradientCorrection>,
    /// The state each local wall particle takes from the fluid (dummy walls; `None` for the
    /// other particles).
    walls: Vec<Option<WallState<S::V>>>,
    /// The repulsive walls' push on each local particle.
    pushes: Vec<S::V>,
    _scheme: PhantomData<S>,
}

/// The symmetrised pair quantities of (a, b) for kernel `K` (of one pair, or of several side by side),
/// with a's kernel factors `ka` (h_a included) and velocity `vhat_a`, b's smoothing length `h_b`
/// and velocity `vhat_b`: ∇W_ab = r_ab (F(r, h_a) + F(r, h_b))/2 and h̄ = (h_a + h_b)/2, and the
/// one-sided factors [F(r, h_a), F(r, h_b)] (for `VAR_H`). With `EQUAL_H` (h_b = h_a for every
/// pair of the sweep) these are F(r, h_a) and h_a, the same values without reading h_b.
#[inline(always)]
fn pair<K: Normalised<V>, V: Vector, W: crate::lanes::PairVector, const EQUAL_H: bool>(
    ka: &ScaledKernel<W::R>,
    vhat_a: W,
    h_b: W::R,
    vhat_b: W,
    dr: W,
    r: W::R,
) -> (Pair<W>, [W::R; 2]) {
    let f_a = ka.f::<K>(r);
    let f_b = if EQUAL_H {
        f_a
    } else {
        ScaledKernel::new::<K, V>(h_b).f::<K>(r)
    };
    let f = if EQUAL_H { f_a } else { (f_a + f_b) * 0.5 };
    let pair = Pair {
        dr,
        r,
        dv: vhat_a - vhat_b,
        grad_w: dr * f,
        hbar: if EQUAL_H { ka.h } else { (ka.h + h_b) * 0.5 },
    };
    (pair, [f_a, f_b])
}

/// The kernel gradient of a's continuity sum: ∇_a W_ab(h_a) = r_ab F(r, h_a) with `VAR_H`
/// ([`crate::sph::grad_h`]), else the symmetrised one.
#[inline(always)]
fn continuity_gradient<S: Scheme, W: crate::lanes::PairVector>(pair: &Pair<W>, f_a: W::R) -> W {
    if S::VAR_H {
        pair.dr * f_a
    } else {
        pair.grad_w
    }
}

/// The end stage's half drift of particle `p` (fluid and SPH-boundary particles move with v̂),
/// `half` = δ1/2.
#[inline(always)]
fn half_drift<V: Vector>(p: &mut Particle<V>, half: f64) {
    if if_sph_or_sph_boundary(p) {
        p.r += p.vhat * half;
    }
}

/// With `VAR_H`, h = HFAC (m/ρ)^{1/d} for every local particle in the SPH sums.
fn follow_density<S: Scheme>(data: &mut ParticleData<S::V>, hfac: f64) {
    if S::VAR_H {
        data.locals_mut()
            .par_iter_mut()
            .filter(|p| if_sph_or_sph_boundary(p))
            .for_each(|p| p.h = smoothing_length(hfac, p.mass, p.dens, S::V::NDIM));
    }
}

impl<S: Scheme> Simulation<S> {
    /// A simulation of `particles` (all owned by this rank) with the halo `halo`.
    pub fn new(
        particles: Vec<Particle<S::V>>,
        params: Params,
        globals: Globals,
        halo: Box<dyn Halo<S::V>>,
    ) -> Result<Self, SimError> {
        params.validate()?;
        if params.ndim != S::V::NDIM {
            return Err(SimError::Config(format!(
                "the data is {}-dimensional but this program was built for NDIM = {}",
                params.ndim,
                S::V::NDIM
            )));
        }
        let support = <S::Kernel as KernelShape>::SUPPORT;
        if let Some(BoundaryForce::Normal(normal)) = S::REPULSIVE_WALLS {
            if S::VAR_H {
                return Err(SimError::Config(
                    "VAR_H does not work with the seed's boundary force (BoundaryForce::Normal \
                     needs support·h to reach 2 PSEP at all times, and VAR_H shrinks h where the \
                     fluid compresses); turn one of them off in the project's Scheme"
                        .into(),
                ));
            }
            normal.check_reach(&particles, params.psep, support)?;
            normal.check_normals(&particles)?;
        }
        let visc = ViscConsts::new::<S::Kernel, S::V>(params.viscosity, params.spsound)
            .with_alpha_artificial(S::ALPHA_ARTIFICIAL);
        let inv_w_psep = 1.0 / <S::Kernel as KernelShape>::k(1.0 / params.hfac);
        if S::VAR_H && S::LIQ_DEM {
            return Err(SimError::Config(
                "VAR_H does not work with LIQ_DEM (the superficial density does not set a \
                 particle's volume); turn one of them off in the project's Scheme"
                    .into(),
            ));
        }
        let mut sim = Simulation {
            data: ParticleData::new(particles, support, halo, globals),
            params,
            visc,
            inv_w_psep,
            force_states: Vec::new(),
            forces: Vec::new(),
            near: NearLists::default(),
            end_states: Vec::new(),
            end_sums: Vec::new(),
            omegas: Vec::new(),
            reinit: DensityReinit::default(),
            corrections: Vec::new(),
            walls: Vec::new(),
            pushes: Vec::new(),
            _scheme: PhantomData,
        };
        follow_density::<S>(&mut sim.data, sim.params.hfac);
        sim.data.set_variable_h(S::VAR_H);
        sim.data.rebuild()?;
        Ok(sim)
    }

    /// The global variables.
    pub fn globals(&self) -> &Globals {
        &self.data.globals
    }

    /// One full step with the user's hooks, as a schedule of named stages (DESIGN.md, "Species
    /// and stages"); each hook sits at a stage boundary and states what it may rely on
    /// ([`CustomSim`]):
    ///
    /// before_start → **drift** (½ drift, predictor, ρ half update, forces zeroed, density
    /// reinitialisation when due) →
    /// before_middle → **forces** (refresh, EOS, the walls' extrapolation with `DUMMY_WALLS`, pressure
    /// and viscous sums, timestep) →
    /// after_forces → **kick** → before_end → **end** (½ drift, refresh, continuity, shifting) →
    /// after_end.
    ///
    /// The step ends with the blow-up check of every owner's state ([`ParticleData::check_finite`],
    /// collective), after after_end. With hooks that do nothing there ([`CustomSim::BEFORE_END`],
    /// [`CustomSim::AFTER_END`]) the kick's pass also makes the end's half drift, and the end's
    /// last pass makes the check's test (the named error still comes from `check_finite`): the
    /// same arithmetic in fewer passes.
    pub fn step<H: CustomSim<S::V>>(&mut self, hooks: &mut H) -> Result<(), SimError> {
        let t0 = Instant::now();
        hooks.before_start(&mut self.data);
        self.start()?;
        hooks.before_middle(&mut self.data);
        let dt_force = self.forces()?;
        hooks.after_forces(&mut self.data);
        self.kick(dt_force.min(hooks.timestep_limit()), !H::BEFORE_END);
        hooks.before_end(&mut self.data);
        let sound = self.end(H::BEFORE_END, !H::AFTER_END)?;
        hooks.after_end(&mut self.data);
        // (the end's pass found every owner's state finite where it checked)
        let sound = H::AFTER_END || self.data.halo().min_all(f64::from(u8::from(sound))) == 1.0;
        if !sound || H::AFTER_END {
            self.data.check_finite()?;
        }
        self.data.globals.timers.step += t0.elapsed().as_secs_f64();
        Ok(())
    }

    /// First half drift and the velocity predictor; the density reinitialisation when due.
    fn start(&mut self) -> Result<(), SimError> {
        let half = 0.5 * self.data.globals.dt;
        self.data.locals_mut().par_iter_mut().for_each(|p| {
            match p.iam {
                Kind::Sph => {
                    p.r += p.vhat * half;
                    p.v0 = p.v;
                    p.v += p.f * half;
                    p.vhat += p.f * half;
                }
                Kind::SphBoundary => {
                    p.r += p.vhat * half;
                    p.v0 = p.v;
                }
                _ => {}
            }
            if if_sph_or_sph_boundary(p) {
                p.dens += p.dddt * half;
            }
            p.f = S::V::ZERO;
            p.fp = S::V::ZERO;
            p.fv = S::V::ZERO;
            p.fb = S::V::ZERO;
            p.ff = S::V::ZERO;
        });
        self.data.globals.time += half;
        let g = &self.data.globals;
        if reinit::due(
            g.step,
            S::REINIT_DENS_EVERY_N_STEPS,
            S::REINIT_DENS_AT_N_STEPS,
        ) {
            self.reinit
                .apply::<S::Kernel>(&mut self.data, S::REINIT_DENS_MLS)?;
        }
        follow_density::<S>(&mut self.data, self.params.hfac);
        Ok(())
    }

    /// The forces stage: rebuild, midpoint forces; returns this rank's timestep limit.
    fn forces(&mut self) -> Result<f64, SimError> {
        self.timed_rebuild()?;
        let t0 = Instant::now();
        let dt_force = self.compute_forces();
        self.data.globals.timers.force += t0.elapsed().as_secs_f64();
        Ok(dt_force)
    }

    /// The kick stage: the new timestep (agreed on all ranks; `dt_force` is this rank's limit)
    /// and the kick with the midpoint accelerations; with `drift`, the end stage's half drift
    /// follows each particle's kick in the same pass.
    fn kick(&mut self, dt_force: f64, drift: bool) {
        let t0 = Instant::now();
        let g = &self.data.globals;
        let p = &self.params;
        let dt = self.data.halo().min_all(dt_force).min(p.output_interval());
        let kick = 0.5 * (g.dt + dt);
        let damp = if g.time < p.damptime { 0.98 } else { 1.0 };
        let half = 0.5 * dt;
        self.data.locals_mut().par_iter_mut().for_each(|p| {
            if p.iam == Kind::Sph {
                p.v = (p.v0 + p.f * kick) * damp;
                p.vhat = p.v;
            }
            if drift {
                half_drift(p, half);
            }
        });
        self.data.globals.dt = dt;
        self.data.globals.timers.force += t0.elapsed().as_secs_f64();
    }

    /// Second half drift (with `drift`; else the kick made it), rebuild, continuity (and the
    /// shifting sums, from the same neighbours), density update, shift. With `check`, returns
    /// whether every owner's state is finite afterwards (the test of
    /// [`ParticleData::check_finite`], in the last pass); else true.
    fn end(&mut self, drift: bool, check: bool) -> Result<bool, SimError> {
        let half = 0.5 * self.data.globals.dt;
        if drift {
            self.data
                .locals_mut()
                .par_iter_mut()
                .for_each(|p| half_drift(p, half));
        }
        self.data.globals.time += half;
        self.timed_rebuild()?;
        let t0 = Instant::now();
        self.compute_dddt();
        let coeff = self.params.shifting;
        let max_len = 0.2 * self.params.psep;
        let sound = self
            .data
            .locals_mut()
            .par_iter_mut()
            .zip(self.end_sums.par_iter())
            .map(|(p, sum)| {
                p.dddt = sum.dddt;
                if if_sph_or_sph_boundary(p) {
                    p.dens += p.dddt * half;
                }
                if S::VAR_H && evolves_density::<S>(p) {
                    p.omega = sum.omega;
                }
                if S::PARTICLE_SHIFTING && p.iam == Kind::Sph {
                    let s = &sum.shift;
                    let dr = s.displacement(coeff, p.h, max_len);
                    p.v += s.velocity_change(dr);
                    p.vhat = p.v;
                    p.dens += dr.dot(s.grad_dens);
                    p.r += dr;
                }
                !check || p.unsound().is_none()
            })
            .reduce(|| true, |a, b| a && b);
        follow_density::<S>(&mut self.data, self.params.hfac);
        if S::PARTICLE_SHIFTING || S::VAR_H {
            // hooks after the step see ghosts at their owners' shifted positions and new h
            self.data.sync_ghosts();
        }
        self.data.globals.step += 1;
        self.data.globals.timers.continuity += t0.elapsed().as_secs_f64();
        Ok(sound)
    }

    fn timed_rebuild(&mut self) -> Result<(), SimError> {
        let t0 = Instant::now();
        self.data.refresh()?;
        self.data.globals.timers.rebuild += t0.elapsed().as_secs_f64();
        Ok(())
    }

    /// Pressure from the EOS, then pressure and viscous accelerations on every fluid particle,
    /// added to `f`. Returns the smallest local timestep limit.
    fn compute_forces(&mut self) -> f64 {
        let p = &self.params;
        let (prb, refd, gamma) = (p.prb, p.refd, Exponent::new(p.gamma));
        let eos = |q: &mut Particle<S::V>| {
            let intrinsic = if S::LIQ_DEM {
                q.dens / q.porosity
            } else {
                q.dens
            };
            q.press = tait_pressure(intrinsic, prb, refd, gamma)
        };
        let mut states = std::mem::take(&mut self.force_states);
        let pack = |p: &Particle<S::V>| ForceState::of(p, S::LIQ_DEM, S::DUMMY_WALLS, S::VAR_H);
        self.data.update_and_pack(&mut states, eos, pack);
        self.hold_near_lists(&states);
        if S::DUMMY_WALLS {
            self.extrapolate_walls();
            self.data.pack(&mut states, pack);
        }
        if S::VAR_H {
            self.grad_h_factors(&states);
            self.data.pack(&mut states, pack);
        }
        let mut forces = std::mem::take(&mut self.forces);
        if equal_smoothing_lengths(&states) {
            self.force_sums::<true>(&states, &mut forces);
        } else {
            self.force_sums::<false>(&states, &mut forces);
        }
        if let Some(repulsion) = S::REPULSIVE_WALLS {
            self.repel(repulsion);
        }
        let visc = self.visc;
        let cfl = self.params.cfl;
        let dt = self
            .data
            .locals_mut()
            .par_iter_mut()
            .zip(forces.par_iter())
            .map(|(p, s)| {
                p.fp = s.fp;
                p.fv = s.fv;
                p.f += s.fp + s.fv;
                let viscous = timestep::viscous(
                    <S::Viscosity as Viscosity<S::V>>::DIFFUSION_FACTOR,
                    p.h,
                    visc.nu,
                );
                timestep::cfl(cfl, s.hbar, s.vsig)
                    .min(viscous)
                    .min(timestep::acceleration(p.h, p.f.norm()))
            })
            .reduce(|| f64::INFINITY, f64::min);
        self.force_states = states;
        self.forces = forces;
        dt
    }

    /// The repulsive walls' force ([`crate::boundary::repulsive`] or
    /// [`crate::boundary::normal_repulsion`]) on every fluid particle from the boundary particles
    /// within its kernel's support, over the Verlet lists (which hold every kind), added to `fb`
    /// and `f`.
    fn repel(&mut self, force: BoundaryForce) {
        let mut pushes = std::mem::take(&mut self.pushes);
        let (psep, c) = (self.params.psep, self.params.spsound);
        self.data
            .gather(self.data.all(), &mut pushes, |_, a, neighbours| {
                let mut f = S::V::ZERO;
                if a.iam == Kind::Sph {
                    let kernel = KernelValue::new::<S::Kernel, S::V>(a.h);
                    for b in neighbours.filter(|b| b.p.iam == Kind::Boundary) {
                        f += match force {
                            BoundaryForce::MonaghanKajtar(repulsion) => {
                                let w = kernel.w::<S::Kernel, f64>(b.r);
                                repulsion.accel(b.dr, b.r, w, a.mass, b.p.mass)
                            }
                            BoundaryForce::Normal(normal) => normal.accel(
                                b.dr,
                                a.v - b.p.v,
                                b.p.normal,
                                a.mass,
                                b.p.mass,
                                psep,
                                c,
                            ),
                        };
                    }
                }
                f
            });
        self.data
            .locals_mut()
            .par_iter_mut()
            .zip(pushes.par_iter())
            .for_each(|(p, f)| {
                p.fb = *f;
                p.f += *f;
            });
        self.pushes = pushes;
    }

    /// The wall stage of dummy walls ([`crate::boundary::dummy`]): every local wall particle
    /// takes its pressure, density and viscous velocity from the fluid around it (the pressures
    /// of the equation of state just set, the body forces of the hooks before the forces), over
    /// the near lists; then the ghosts are refreshed, so the walls' ghosts carry the same.
    fn extrapolate_walls(&mut self) {
        let p = &self.params;
        let (prb, refd, gamma) = (p.prb, p.refd, p.gamma);
        let mut walls = std::mem::take(&mut self.walls);
        self.data.gather_in(
            self.near.lists(),
            self.data.all(),
            &mut walls,
            |_, a, neighbours| {
                if a.iam != Kind::SphBoundary {
                    return None;
                }
                let kernel = KernelValue::new::<S::Kernel, S::V>(a.h);
                let mut sum = WallExtrapolation::default();
                for b in neighbours.filter(|b| b.p.iam == Kind::Sph) {
                    // the intrinsic density (ε = 1 without LIQ_DEM)
                    let dens = b.p.dens / b.p.porosity;
                    let w = kernel.w::<S::Kernel, f64>(b.r);
                    sum.add(w, b.dr, b.p.press, dens, b.p.ff, b.p.v);
                }
                Some(sum.finish(a.vhat, prb, refd, gamma))
            },
        );
        self.data
            .locals_mut()
            .par_iter_mut()
            .zip(walls.par_iter())
            .for_each(|(p, wall)| {
                if let Some(wall) = wall {
                    p.press = wall.press;
                    p.dens = wall.dens;
                    p.v = wall.v;
                }
            });
        self.walls = walls;
        self.data.sync_ghosts();
    }

    /// The grad-h factor Ω_a = 1 + h_a/(dρ_a) Σ_b m_b ∂W_ab(h_a)/∂h (b = a included) of `VAR_H`
    /// ([`crate::sph::grad_h`]) of every local particle in the SPH sums from the packed `states`,
    /// over the near lists (∂W/∂h vanishes beyond the support), into `omega`; then the ghosts
    /// are refreshed, so the neighbours' Ω_b are those of their owners.
    fn grad_h_factors(&mut self, states: &[ForceState<S::V>]) {
        let mut out = std::mem::take(&mut self.omegas);
        let locals = self.data.locals();
        let near = self.near.lists();
        self.data
            .gather_in(near, states, &mut out, |i, a, neighbours| {
                if !if_sph_or_sph_boundary(&locals[i]) {
                    return 1.0;
                }
                let k = ScaledKernel::new::<S::Kernel, S::V>(a.h);
                let ka = k.splat::<Group>();
                let pad = a.weightless();
                let mut sum = Group::splat(0.0);
                neighbours.candidate_groups(&pad, |b, _, r2| {
                    let m_b = Group::from_fn(|k| b[k].mass);
                    sum += omega_term::<S::Kernel, S::V, _>(&ka, r2.sqrt(), m_b);
                });
                omega::<S::Kernel, S::V>(&k, a.mass, a.dens, sum.sum())
            });
        self.data
            .locals_mut()
            .par_iter_mut()
            .zip(out.par_iter())
            .for_each(|(p, o)| p.omega = *o);
        self.omegas = out;
        self.data.sync_ghosts();
    }

    /// Make the near lists hold every neighbour of the packed `states`: rebuilt from the Verlet
    /// lists unless they still hold (decided on all ranks together, so that every rank sums the
    /// same pairs in the same order).
    fn hold_near_lists<P: Located<S::V> + Sync>(&mut self, states: &[P]) {
        let support = <S::Kernel as KernelShape>::SUPPORT;
        let hold = self.near.hold(self.data.lists(), states, support);
        if self.data.halo().min_all(if hold { 1.0 } else { 0.0 }) < 1.0 {
            let t0 = Instant::now();
            let n = self.data.locals().len();
            self.near.build(self.data.lists(), states, n, support);
            self.data.globals.timers.rebuild += t0.elapsed().as_secs_f64();
        }
    }

    /// The pressure and viscous accelerations of every fluid particle from the packed `states`
    /// (`EQUAL_H`: every particle in the sums has one smoothing length), over the near lists.
    /// The signal velocity and the smallest h̄ are taken over the neighbours only.
    fn force_sums<const EQUAL_H: bool>(
        &self,
        states: &[ForceState<S::V>],
        forces: &mut Vec<ForceSum<S::V>>,
    ) {
        let visc = self.visc;
        let inv_w_psep = self.inv_w_psep;
        let support2 = Group::splat(<S::Kernel as KernelShape>::SUPPORT.powi(2));
        let locals = self.data.locals();
        let near = self.near.lists();
        self.data
            .gather_in(near, states, forces, |i, a, neighbours| {
                if locals[i].iam != Kind::Sph {
                    return ForceSum {
                        hbar: a.h,
                        ..Default::default()
                    };
                }
                // a group of neighbours per instruction: a's state in every lane, they side by side
                let ka = ScaledKernel::new::<S::Kernel, S::V>(a.h).splat::<Group>();
                let (a4, pad) = (
                    ForceState::<Lanes<S::V, Group>>::gather([a; GROUP]),
                    a.weightless(),
                );
                let reach2_a = support2 * a4.h * a4.h;
                let (mut fp, mut fv) = (
                    Lanes::<S::V, Group>::default(),
                    Lanes::<S::V, Group>::default(),
                );
                let (mut vsig, mut hbar) = (Group::splat(0.0), Group::splat(a.h));
                neighbours.candidate_groups(&pad, |group, dr, r2| {
                    let b = ForceState::<Lanes<S::V, Group>>::gather(group);
                    let r = r2.sqrt();
                    let (pr, [f_a, f_b]) =
                        pair::<S::Kernel, S::V, _, EQUAL_H>(&ka, a4.vhat, b.h, b.vhat, dr, r);
                    let anticlumping = if S::ANTICLUMPING {
                        Some(<S::Kernel as KernelShape>::k(r / pr.hbar) * inv_w_psep)
                    } else {
                        None
                    };
                    fp += if S::VAR_H {
                        let (own_a, own_b) = (a4.pressure, b.pressure);
                        grad_h::pressure_term(&pr, f_a, f_b, b.mass, own_a, own_b, anticlumping)
                    } else {
                        pressure_term(
                            &pr,
                            b.mass,
                            a4.pressure,
                            b.pressure,
                            a4.dens,
                            b.dens,
                            S::LIQ_DEM,
                            anticlumping,
                        )
                    };
                    let (accel, v) = S::Viscosity::accel(&pr, a4.dens, b.dens, b.mass, &visc);
                    fv += accel;
                    // the neighbours among the candidates (the others add zero to the forces)
                    let reach2 = if EQUAL_H {
                        reach2_a
                    } else {
                        let h = b.h.larger(a4.h);
                        support2 * h * h
                    };
                    // plain comparisons (neither can be NaN here): f64::max/min's NaN handling
                    // costs three instructions on the loop's critical path
                    vsig = r2.select_below(reach2, v, Group::splat(0.0)).larger(vsig);
                    // with one h, h̄ = h_a: the initial value
                    if !EQUAL_H {
                        hbar = r2.select_below(reach2, pr.hbar, hbar).smaller(hbar);
                    }
                });
                ForceSum {
                    fp: fp.sum(),
                    fv: fv.sum(),
                    vsig: vsig.largest(),
                    hbar: hbar.smallest(),
                }
            });
    }

    /// dρ/dt of every fluid and (unless they are dummy walls) SPH-boundary particle from the continuity equation, and (with
    /// `PARTICLE_SHIFTING`) the shifting sums, in one pass over the near lists.
    fn compute_dddt(&mut self) {
        let mut states = std::mem::take(&mut self.end_states);
        self.data.pack(&mut states, EndState::of);
        self.hold_near_lists(&states);
        if S::CORRECTED_GRADIENT {
            self.gradient_corrections(&states);
        }
        let mut sums = std::mem::take(&mut self.end_sums);
        if equal_smoothing_lengths(&states) {
            self.end_sums::<true>(&states, &mut sums);
        } else {
            self.end_sums::<false>(&states, &mut sums);
        }
        self.end_states = states;
        self.end_sums = sums;
    }

    /// dρ/dt and the shifting sums of every particle from the packed `states` (`EQUAL_H`: every
    /// particle in the sums has one smoothing length), over every candidate of the near lists:
    /// every term is proportional to ∇W, so those beyond the support are exactly zero.
    fn end_sums<const EQUAL_H: bool>(
        &self,
        states: &[EndState<S::V>],
        sums: &mut Vec<EndSum<S::V>>,
    ) {
        let locals = self.data.locals();
        let near = self.near.lists();
        let delta_c = Group::splat(S::DELTA_SPH.unwrap_or(0.0) * self.params.spsound);
        let corrections = &self.corrections;
        self.data.gather_in(near, states, sums, |i, a, neighbours| {
            if !evolves_density::<S>(&locals[i]) {
                return EndSum::default();
            }
            let l = if S::CORRECTED_GRADIENT {
                corrections[i]
            } else {
                GradientCorrection::IDENTITY
            };
            // a group of neighbours per instruction: a's state in every lane, they side by side
            let k = ScaledKernel::new::<S::Kernel, S::V>(a.h);
            let ka = k.splat::<Group>();
            let (a4, pad) = (
                EndState::<Lanes<S::V, Group>>::gather([a; GROUP]),
                a.weightless(),
            );
            let mut dddt = Group::splat(0.0);
            // with VAR_H: the diffusion apart from the continuity sum, which Ω divides; Σ m ∂W/∂h
            let (mut diffusion, mut omega_sum) = (Group::splat(0.0), Group::splat(0.0));
            let mut shift = ShiftSums::<Lanes<S::V, Group>>::default();
            neighbours.candidate_groups(&pad, |group, dr, r2| {
                let b = EndState::<Lanes<S::V, Group>>::gather(group);
                let r = r2.sqrt();
                let (pr, [f_a, _]) =
                    pair::<S::Kernel, S::V, _, EQUAL_H>(&ka, a4.vhat, b.h, b.vhat, dr, r);
                let grad_w = continuity_gradient::<S, _>(&pr, f_a);
                let grad_w = if S::CORRECTED_GRADIENT {
                    l.apply(grad_w)
                } else {
                    grad_w
                };
                dddt += dddt_term(&Pair { grad_w, ..pr }, b.mass);
                if S::DELTA_SPH.is_some() {
                    let d = diffusion_term(&pr, a4.dens, b.dens, b.vol, delta_c);
                    if S::VAR_H {
                        diffusion += d;
                    } else {
                        dddt += d;
                    }
                }
                if S::VAR_H {
                    omega_sum += omega_term::<S::Kernel, S::V, _>(&ka, r, b.mass);
                }
                if S::PARTICLE_SHIFTING {
                    shift.add(&pr, b.vol, a4.v - b.v, a4.dens - b.dens);
                }
            });
            if S::VAR_H {
                let omega = omega::<S::Kernel, S::V>(&k, a.mass, a.dens, omega_sum.sum());
                EndSum {
                    dddt: dddt.sum() / omega + diffusion.sum(),
                    omega,
                    shift: shift.sum(),
                }
            } else {
                EndSum {
                    dddt: dddt.sum(),
                    omega: 1.0,
                    shift: shift.sum(),
                }
            }
        });
    }

    /// The correction matrices L_a of `CORRECTED_GRADIENT` ([`crate::sph::corrected_gradient`])
    /// of every local particle from the packed end-of-step `states`, over the near lists: the
    /// pairs and gradients of the continuity sum (the unequal-h form of [`pair`] gives the same
    /// values as the equal-h one when all h are equal; with `VAR_H` the one-sided ∇W(h_a)).
    fn gradient_corrections(&mut self, states: &[EndState<S::V>]) {
        let mut out = std::mem::take(&mut self.corrections);
        let locals = self.data.locals();
        let near = self.near.lists();
        self.data
            .gather_in(near, states, &mut out, |i, a, neighbours| {
                if !evolves_density::<S>(&locals[i]) {
                    return GradientCorrection::IDENTITY;
                }
                let ka = ScaledKernel::new::<S::Kernel, S::V>(a.h).splat::<Group>();
                let (a4, pad) = (
                    EndState::<Lanes<S::V, Group>>::gather([a; GROUP]),
                    a.weightless(),
                );
                let mut m = CorrectionSums::<Lanes<S::V, Group>>::default();
                neighbours.candidate_groups(&pad, |group, dr, r2| {
                    let b = EndState::<Lanes<S::V, Group>>::gather(group);
                    let (pr, [f_a, _]) =
                        pair::<S::Kernel, S::V, _, false>(&ka, a4.vhat, b.h, b.vhat, dr, r2.sqrt());
                    m.add(pr.dr, continuity_gradient::<S, _>(&pr, f_a), b.vol);
                });
                GradientCorrection::of(&m.sum())
            });
        self.corrections = out;
    }
}
