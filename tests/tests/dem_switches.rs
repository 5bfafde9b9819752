//! The seed's DEM switches, each with the effect it must have: `FIXED_DEM` (no grain moves),
//! `NO_DEM_CONTACTS` (grains pass through each other, walls still act), `DEM_BLOCK` (every grain
//! moves with the mean acceleration, as one rigid block); the sub-steps of the DEM stage
//! inside a longer (fluid) interval; and a grain whose motion turns non-finite, named by the
//! step's finiteness test whether the second half kick runs inside the contact sum or after it.

use glam::DVec3;
use sphdem_core::dem::contact::{Coulomb, Linear, RollingResistance};
use sphdem_core::dem::params::DemParams;
use sphdem_core::dem::particle::DemParticle;
use sphdem_core::dem::restitution::spring_dashpot;
use sphdem_core::dem::scheme::DemScheme;
use sphdem_core::dem::simulation::{DemHooks, DemSimulation, Grains};
use sphdem_core::dem::wall::Wall;
use sphdem_core::prelude::*;

const R: f64 = 0.5e-3;

macro_rules! scheme {
    ($name:ident, $($c:ident = $v:expr),*) => {
        struct $name;
        impl DemScheme for $name {
            type Law = Linear;
            $(const $c: bool = $v;)*
        }
    };
}
scheme!(Plain, FRICTION = true);
scheme!(Fixed, FIXED_DEM = true);
scheme!(Ghostly, NO_DEM_CONTACTS = true);
scheme!(Block, DEM_BLOCK = true);

fn params() -> DemParams<Linear> {
    let m = 2500.0 * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let (k, gamma) = spring_dashpot(1e-4, 0.5, 0.5 * m);
    DemParams {
        law: Linear { k, gamma, kt: k },
        friction: Coulomb {
            mu: 0.5,
            gamma_t: 0.0,
        },
        rolling: RollingResistance { mu_r: 0.0 },
        dt: 2e-6,
        gravity: DVec3::new(0.0, 0.0, -9.81),
        v_char: 1.0,
    }
}

/// Two grains on a collision course above a floor: 1 falls onto 2, which sits 0.1 R above it.
fn sim<S: DemScheme<Law = Linear>>() -> DemSimulation<S> {
    let mut p = Params::periodic_box(3, 10, 1.0);
    p.rmin = [-0.005; 3];
    p.rmax = [0.005; 3];
    p.rmin[2] = 0.0;
    p.periodic = [false; 3];
    let grains = vec![
        DemParticle::sphere(
            1,
            DVec3::new(0.0, 0.0, 3.3 * R),
            DVec3::new(0.0, 0.0, -0.5),
            R,
            2500.0,
        ),
        DemParticle::sphere(2, DVec3::new(0.0, 0.0, 1.1 * R), DVec3::ZERO, R, 2500.0),
    ];
    let halo = SerialHalo::new(p.boundaries::<DVec3>());
    let walls = vec![Wall::plane(DVec3::ZERO, DVec3::Z)];
    DemSimulation::new(
        grains,
        p,
        params(),
        walls,
        Globals::default(),
        Box::new(halo),
    )
    .unwrap()
}

fn run<S: DemScheme<Law = Linear>>(steps: usize) -> (DemSimulation<S>, Vec<DemParticle>) {
    let mut s = sim::<S>();
    let start = s.data.locals().to_vec();
    for _ in 0..steps {
        s.step(&mut NoHooks).unwrap();
    }
    (s, start)
}

fn grain(s: &DemSimulation<impl DemScheme>, tag: u64) -> DemParticle {
    *s.data.locals().iter().find(|p| p.tag == tag).unwrap()
}

#[test]
fn fixed_dem_grains_never_move() {
    let (s, start) = run::<Fixed>(500);
    for p in &start {
        assert_eq!(grain(&s, p.tag).r, p.r);
        assert_eq!(grain(&s, p.tag).v, p.v);
    }
}

/// The closest approach of grains 1 and 2 over `steps` steps.
fn closest<S: DemScheme<Law = Linear>>(steps: usize) -> (f64, DemSimulation<S>) {
    let mut s = sim::<S>();
    let mut min = f64::INFINITY;
    for _ in 0..steps {
        s.step(&mut NoHooks).unwrap();
        min = min.min((grain(&s, 1).r - grain(&s, 2).r).length());
    }
    (min, s)
}

#[test]
fn without_contacts_grains_pass_through_each_other_but_not_the_floor() {
    let (min, s) = closest::<Ghostly>(1000);
    assert!(min < 0.5 * R, "closest approach {min}");
    assert!(grain(&s, 2).r.z > 0.9 * R, "grain 2 went through the floor");
    // with contacts grain 1 never comes closer than the overlap of a 0.5 m/s impact allows
    let (min, _) = closest::<Plain>(1000);
    assert!(min > 1.8 * R, "closest approach with contacts {min}");
}

#[test]
fn a_dem_block_moves_rigidly() {
    // the grains start with different velocities; the block changes them alike
    let (s, start) = run::<Block>(500);
    let v0 = |tag| start.iter().find(|p| p.tag == tag).unwrap().v;
    let dv1 = grain(&s, 1).v - v0(1);
    let dv2 = grain(&s, 2).v - v0(2);
    assert!((dv1 - dv2).length() < 1e-15, "{dv1} vs {dv2}");
    // grain 1 strikes grain 2 after 0.2 ms, but contact forces are internal to the block: its
    // velocity changes by g t alone (the floor is not reached)
    let g_t = -9.81 * s.globals().time;
    assert!((dv1.z - g_t).abs() < 1e-12, "{} vs {g_t}", dv1.z);
    assert_eq!(grain(&s, 1).omega, DVec3::ZERO);
}

#[test]
fn sub_steps_inside_a_fluid_step_never_exceed_the_dem_step() {
    // a fluid step of 7.3 DEM steps is taken as 8 equal sub-steps of 0.9125 DEM steps
    let mut s = sim::<Plain>();
    let dt = s.dem.dt;
    s.advance(7.3 * dt, &mut NoHooks).unwrap();
    assert_eq!(s.globals().step, 8);
    assert!((s.globals().time - 7.3 * dt).abs() < 1e-18);
    assert!(s.globals().dt <= dt);
    // and n whole DEM steps in one interval are the same as n steps
    let mut a = sim::<Plain>();
    let mut b = sim::<Plain>();
    a.advance(40.0 * dt, &mut NoHooks).unwrap();
    for _ in 0..40 {
        b.step(&mut NoHooks).unwrap();
    }
    assert_eq!(grain(&a, 1).r, grain(&b, 1).r);
}

/// Makes grain 1's ω (or, `AFTER_FORCES`, its v) NaN at step 20: after the step, where the
/// second half kick runs inside the contact sum (`FUSED`), or after the forces, where it runs
/// in a pass of its own.
struct Poison<const FUSED: bool>;

impl<const FUSED: bool> Poison<FUSED> {
    fn poison(grains: Grains<'_>, what: impl Fn(&mut sphdem_core::dem::particle::DemMotion)) {
        if grains.globals.step == 20 {
            let i = grains.bodies.iter().position(|b| b.tag == 1).unwrap();
            what(&mut grains.motion[i]);
        }
    }
}

impl<const FUSED: bool> DemHooks for Poison<FUSED> {
    const AFTER_FORCES: bool = !FUSED;
    fn after_forces(&mut self, grains: Grains<'_>) {
        Self::poison(grains, |m| m.v.y = f64::NAN);
    }
    fn after_step(&mut self, grains: Grains<'_>) {
        if FUSED {
            Self::poison(grains, |m| m.omega.x = f64::NAN);
        }
    }
}

/// The error of the first of 100 steps that fails, and the step it failed at.
fn first_failure<H: DemHooks>(mut hooks: H) -> (SimError, u64) {
    let mut s = sim::<Plain>();
    for _ in 0..100 {
        if let Err(e) = s.step(&mut hooks) {
            return (e, s.data.globals.step);
        }
    }
    panic!("the poisoned grain was not reported in 100 steps");
}

#[test]
fn a_grain_whose_motion_turns_non_finite_is_named() {
    for (e, step) in [
        first_failure(Poison::<true>),
        first_failure(Poison::<false>),
    ] {
        match e {
            SimError::BlowUp { tag, what, .. } => {
                assert_eq!(tag, 1, "{what}");
                assert!(what.contains("NaN"), "{what}");
            }
            other => panic!("expected a blow-up naming grain 1, got: {other}"),
        }
        assert!(step <= 21, "reported only at step {step}");
    }
}
