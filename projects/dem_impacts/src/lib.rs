//! # Particle-level DEM tests (Chung & Ooi 2011, Granular Matter 13, 643)
//!
//! Without gravity, in one scene: two equal spheres meeting head-on at ±v (test 1: the
//! rebound speed is e v and, at e = 1, the kinetic energy is kept), and a row of spheres that
//! strike a floor plane at speed v and angles θ = 2.5° … 87.5° from the normal, with Coulomb
//! friction μ on a Cundall–Strack spring (test 4). The rigid-body Coulomb solution (Wu, Thornton &
//! Li 2003; Chung & Ooi 2011) for a solid sphere, with ψ = tan θ:
//!
//! - sliding throughout, ψ > (7/2) μ (1 + e): v_t' = v_t − μ (1 + e) v_n and
//!   ω' R = (5/2) μ (1 + e) v_n;
//! - sticking (the contact point stops slipping), ψ ≤ (7/2) μ (1 + e): v_t' = ω' R = (5/7) v_t.
//!
//! In the sliding regime the DEM must match it; in the sticking regime the tangential spring's
//! elasticity makes it differ (the sphere can rebound backwards), which the sweep reports. The
//! default e = 1: with damping the unclamped linear dashpot ends each contact with a short
//! attractive pull, which adds to the normal impulse but, Coulomb's limit being μ max(F_n, 0),
//! not to the friction, so the spin comes out up to 1 % above μ(1 + e)v_n at e = 0.5.

#[path = "customConstants.rs"]
pub mod custom_constants;

use custom_constants::*;
use glam::DVec3;
use sphdem_core::dem::contact::{reduced, Coulomb, Linear, RollingResistance};
use sphdem_core::dem::params::DemParams;
use sphdem_core::dem::particle::DemParticle;
use sphdem_core::dem::restitution::{restitution, spring_dashpot};
use sphdem_core::dem::scheme::DemScheme;
use sphdem_core::dem::wall::Wall;
use sphdem_core::params::Params;

/// The compile-time scheme: `LINEAR` with friction.
pub struct Impacts;

impl DemScheme for Impacts {
    type Law = Linear;
    const FRICTION: bool = true;
}

/// The run-time choices of `setup`.
#[derive(clap::Args, Clone, Debug)]
pub struct Case {
    /// Coefficient of restitution e
    #[arg(long, default_value_t = RESTITUTION)]
    pub restitution: f64,
    /// Coulomb friction coefficient μ
    #[arg(long, default_value_t = FRICTION)]
    pub friction: f64,
    /// End time (s)
    #[arg(long, default_value_t = MAXTIME)]
    pub maxtime: f64,
    /// Number of outputs over [0, maxtime]
    #[arg(long, default_value_t = OUTSTEP)]
    pub outstep: u64,
}

impl Default for Case {
    fn default() -> Self {
        Case {
            restitution: RESTITUTION,
            friction: FRICTION,
            maxtime: MAXTIME,
            outstep: OUTSTEP,
        }
    }
}

/// Tag of the head-on pair's spheres (1 moves +x, 2 moves −x).
pub const HEAD_ON: [u64; 2] = [1, 2];

/// The tag of oblique impact k (at angle [`angle`]`(k)`).
pub fn oblique_tag(k: usize) -> u64 {
    10 + k as u64
}

/// The angle from the normal of oblique impact k, in radians.
pub fn angle(k: usize) -> f64 {
    ((k as f64 + 0.5) * 90.0 / ANGLES as f64).to_radians()
}

/// Every sphere starts this long before it touches what it strikes, so all impacts happen
/// together and are over well before MAXTIME.
const APPROACH: f64 = 5e-5;

/// The head-on pair high above the floor and the row of oblique impacts just above it.
pub fn grains() -> Vec<DemParticle> {
    let z_pair = 0.01;
    let x0 = 0.5 * ANGLES as f64 * SPACING;
    let mut out = vec![
        DemParticle::sphere(
            HEAD_ON[0],
            DVec3::new(x0 - DEM_RADIUS - SPEED * APPROACH, 0.0, z_pair),
            DVec3::new(SPEED, 0.0, 0.0),
            DEM_RADIUS,
            DEM_DENS,
        ),
        DemParticle::sphere(
            HEAD_ON[1],
            DVec3::new(x0 + DEM_RADIUS + SPEED * APPROACH, 0.0, z_pair),
            DVec3::new(-SPEED, 0.0, 0.0),
            DEM_RADIUS,
            DEM_DENS,
        ),
    ];
    for k in 0..ANGLES {
        let th = angle(k);
        let v = DVec3::new(SPEED * th.sin(), 0.0, -SPEED * th.cos());
        let r = DVec3::new((k as f64 + 0.5) * SPACING, 0.0, DEM_RADIUS - v.z * APPROACH);
        out.push(DemParticle::sphere(
            oblique_tag(k),
            r,
            v,
            DEM_RADIUS,
            DEM_DENS,
        ));
    }
    out
}

/// The floor.
pub fn walls() -> Vec<Wall> {
    vec![Wall::plane(DVec3::ZERO, DVec3::Z)]
}

/// The box (closed) and output schedule.
pub fn params(case: &Case) -> Params {
    let mut p = Params::periodic_box(3, 10, 1.0);
    p.rmin = [-0.002, -0.002, 0.0];
    p.rmax = [ANGLES as f64 * SPACING + 0.002, 0.002, 0.012];
    p.periodic = [false; 3];
    p.maxtime = case.maxtime;
    p.outstep = case.outstep;
    p.restart_every_n_steps = case.outstep;
    p
}

/// k and γ from (t_c, e) for the wall impacts (m* = m); the head-on pair (m* = m/2) then has
/// t_c/√2 and the same e. No gravity.
pub fn dem_params(case: &Case) -> DemParams<Linear> {
    let (k, gamma) = spring_dashpot(CONTACT_TIME, case.restitution, DEM_MASS);
    DemParams {
        law: Linear {
            k,
            gamma,
            kt: KT_OVER_KN * k,
        },
        friction: Coulomb {
            mu: case.friction,
            gamma_t: 0.0,
        },
        rolling: RollingResistance { mu_r: 0.0 },
        dt: DT_OVER_TC * CONTACT_TIME / 2f64.sqrt(),
        gravity: DVec3::ZERO,
        v_char: SPEED,
    }
}

/// The rigid-body Coulomb rebound of a solid sphere striking a wall at `theta` from the normal
/// with speed v: (v_t', v_n', ω' R), positive v_t' along the incoming tangential direction.
pub fn rigid_body(theta: f64, speed: f64, e: f64, mu: f64) -> (f64, f64, f64) {
    let (vt, vn) = (speed * theta.sin(), speed * theta.cos());
    if theta.tan() > 3.5 * mu * (1.0 + e) {
        let j = mu * (1.0 + e) * vn;
        (vt - j, e * vn, 2.5 * j)
    } else {
        (5.0 / 7.0 * vt, e * vn, 5.0 / 7.0 * vt)
    }
}

/// One oblique impact's outcome against the rigid-body solution.
#[derive(Clone, Debug)]
pub struct Oblique {
    /// Angle of incidence from the normal (degrees).
    pub theta_deg: f64,
    /// Sliding throughout in the rigid-body solution.
    pub sliding: bool,
    /// Rebound tangential velocity, measured and rigid-body.
    pub vt: (f64, f64),
    /// Rebound spin ω R, measured and rigid-body.
    pub spin: (f64, f64),
    /// Rebound angle from the normal (degrees), measured and rigid-body.
    pub rebound_deg: (f64, f64),
}

/// The outcomes of the head-on pair and of every oblique impact, from the grains at the end.
pub fn outcomes(grains: &[DemParticle], case: &Case) -> (f64, f64, Vec<Oblique>) {
    let find = |tag: u64| grains.iter().find(|p| p.tag == tag).expect("every tag");
    let (a, b) = (find(HEAD_ON[0]), find(HEAD_ON[1]));
    let rebound = (b.v.x - a.v.x) / (2.0 * SPEED);
    let energy = (a.v.length_squared() + b.v.length_squared()) / (2.0 * SPEED * SPEED);
    let oblique = (0..ANGLES)
        .map(|k| {
            let p = find(oblique_tag(k));
            let th = angle(k);
            let (vt, vn, spin) = rigid_body(th, SPEED, case.restitution, case.friction);
            let deg = |t: f64, n: f64| t.atan2(n).to_degrees();
            Oblique {
                theta_deg: th.to_degrees(),
                sliding: th.tan() > 3.5 * case.friction * (1.0 + case.restitution),
                vt: (p.v.x, vt),
                spin: (p.omega.y * DEM_RADIUS, spin),
                rebound_deg: (deg(p.v.x, p.v.z), deg(vt, vn)),
            }
        })
        .collect();
    (rebound, energy, oblique)
}

/// The restitution of the head-on pair: the linear law's e for m* = m/2 (k and γ are set for
/// the wall impacts, m* = m, so the pair, with a larger damping ratio, rebounds less unless
/// e = 1).
pub fn pair_restitution(case: &Case) -> f64 {
    let p = dem_params(case);
    restitution(p.law.k, p.law.gamma, reduced(DEM_MASS, DEM_MASS))
}
