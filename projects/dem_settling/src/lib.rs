//! # A settling bed of frictional grains
//!
//! 28 224 glass spheres (d = 1 mm, ρ = 2500 kg/m³) on a simple lattice (28 × 28 columns of
//! spacing L/28 in a periodic box of width L = 0.03 m, 36 layers 1.1 mm apart from z = 1 mm)
//! fall onto a floor plane under gravity and settle into a bed: the linear spring–dashpot with
//! k = 458 N/m and e = 0.5 (t_c ≈ 1.2e-4 s), Coulomb friction μ = 0.5 on a Cundall–Strack
//! spring, Δt = 5e-6 s. The speed case of the DEM, run beside LIGGGHTS (`liggghts/in.settle`):
//! no grain may be lost, duplicated or fall through the floor, and a settled bed has a packing
//! fraction between random loose and random close packing (0.55–0.64). With `PARTICLE_FLOOR` the
//! floor is made of wall particles.

#[path = "customConstants.rs"]
pub mod custom_constants;

use custom_constants::*;
use glam::DVec3;
use sphdem_core::boundary::plane_walls;
use sphdem_core::dem::contact::{Coulomb, RollingResistance};
use sphdem_core::dem::params::DemParams;
use sphdem_core::dem::particle::DemParticle;
use sphdem_core::dem::particle_walls::WallParticle;
use sphdem_core::dem::restitution::gamma_for_restitution;
use sphdem_core::dem::scheme::DemScheme;
use sphdem_core::dem::wall::Wall;
use sphdem_core::params::Params;
use sphdem_mpi::driver::DemWalls;

#[cfg(all(feature = "LINEAR", feature = "HERTZ"))]
compile_error!("choose one contact law: LINEAR or HERTZ, not both");

/// The contact law of this build.
#[cfg(not(feature = "HERTZ"))]
pub type Law = sphdem_core::dem::contact::Linear;
/// The contact law of this build.
#[cfg(feature = "HERTZ")]
pub type Law = sphdem_core::dem::contact::Hertz;

/// The compile-time scheme: the law and the seed's switches, with friction.
pub struct Settling;

impl DemScheme for Settling {
    type Law = Law;
    const FRICTION: bool = true;
    const FIXED_DEM: bool = cfg!(feature = "FIXED_DEM");
    const NO_DEM_CONTACTS: bool = cfg!(feature = "NO_DEM_CONTACTS");
    const DEM_BLOCK: bool = cfg!(feature = "DEM_BLOCK");
    const WALL_PARTICLE_CONTACTS: bool = !cfg!(feature = "LIQ_DEM_CUSTOM_WALL_CONTACTS");
}

/// The run-time choices of `setup`.
#[derive(clap::Args, Clone, Debug)]
pub struct Case {
    /// End time (s)
    #[arg(long, default_value_t = MAXTIME)]
    pub maxtime: f64,
    /// Number of outputs over [0, maxtime]
    #[arg(long, default_value_t = OUTSTEP)]
    pub outstep: u64,
    /// Lattice layers (36 gives 28 224 grains; fewer for a quick run)
    #[arg(long, default_value_t = LAYERS)]
    pub layers: usize,
    /// Lattice columns per horizontal axis
    #[arg(long, default_value_t = COLUMNS)]
    pub columns: usize,
}

impl Default for Case {
    fn default() -> Self {
        Case {
            maxtime: MAXTIME,
            outstep: OUTSTEP,
            layers: LAYERS,
            columns: COLUMNS,
        }
    }
}

/// The lattice of grains, x fastest, tags from 1.
pub fn grains(case: &Case) -> Vec<DemParticle> {
    let width = L * case.columns as f64 / COLUMNS as f64;
    let dxy = width / case.columns as f64;
    let mut out = Vec::with_capacity(case.columns * case.columns * case.layers);
    for k in 0..case.layers {
        for j in 0..case.columns {
            for i in 0..case.columns {
                let r = DVec3::new(
                    (i as f64 + 0.5) * dxy,
                    (j as f64 + 0.5) * dxy,
                    Z0 + (k as f64 + 0.5) * LAYER_SPACING,
                );
                let tag = out.len() as u64 + 1;
                out.push(DemParticle::sphere(
                    tag,
                    r,
                    DVec3::ZERO,
                    DEM_RADIUS,
                    DEM_DENS,
                ));
            }
        }
    }
    out
}

/// The floor z = 0: the plane, or with `PARTICLE_FLOOR` three layers of wall particles at the
/// lattice's spacing L/COLUMNS below it (the grains collide with the surface reconstructed from
/// them, `sphdem_core::dem::particle_walls`; a narrower box keeps the part within it).
pub fn walls() -> DemWalls {
    if !cfg!(feature = "PARTICLE_FLOOR") {
        return vec![Wall::plane(DVec3::ZERO, DVec3::Z)].into();
    }
    let spacing = L / COLUMNS as f64;
    let floor = plane_walls(
        DVec3::ZERO,
        DVec3::X * L,
        DVec3::Y * L,
        DVec3::Z,
        spacing,
        3,
    )
    .expect("L is COLUMNS spacings");
    DemWalls {
        walls: vec![],
        particles: WallParticle::at_rest(&floor, 1 << 40),
        spacing,
    }
}

/// The box (narrower with fewer columns, so the lattice stays periodic) and output schedule.
pub fn params(case: &Case) -> Params {
    let mut p = Params::periodic_box(3, 10, 1.0);
    p.rmin = RMIN;
    p.rmax = RMAX;
    p.rmax[0] = L * case.columns as f64 / COLUMNS as f64;
    p.rmax[1] = p.rmax[0];
    p.periodic = PERIODIC;
    p.maxtime = case.maxtime;
    p.outstep = case.outstep;
    p.restart_every_n_steps = RESTART_EVERY_N_STEPS;
    p
}

/// The law's constants: k = 458 N/m with γ from e for m* = m/2 (LINEAR, as LIGGGHTS hooke:
/// k_t = k_n, γ_t = γ_n), or Hertz–Mindlin from E, ν, e (HERTZ).
pub fn law() -> (Law, f64) {
    #[cfg(not(feature = "HERTZ"))]
    {
        let gamma = gamma_for_restitution(DEM_K, RESTITUTION, DEM_MIN_REDUCED_MASS);
        let law = sphdem_core::dem::contact::Linear {
            k: DEM_K,
            gamma,
            kt: DEM_K,
        };
        (law, gamma)
    }
    #[cfg(feature = "HERTZ")]
    {
        let _ = gamma_for_restitution;
        (
            sphdem_core::dem::contact::Hertz::from_material(YOUNG, POISSON, RESTITUTION),
            0.0,
        )
    }
}

/// Every DEM constant.
pub fn dem_params() -> DemParams<Law> {
    let (law, gamma_t) = law();
    DemParams {
        law,
        friction: Coulomb {
            mu: FRICTION,
            gamma_t,
        },
        rolling: RollingResistance { mu_r: 0.0 },
        dt: DEM_DT,
        gravity: GRAVITY,
        v_char: V_CHAR,
    }
}

/// The packing fraction of the bed: the grains' volume over the volume of the box up to the
/// bed's surface, measured in the slab between 3 d above the floor and 3 d below the highest
/// grain (away from the wall and the free surface).
pub fn packing_fraction(grains: &[DemParticle], width: f64) -> f64 {
    let top = grains.iter().map(|p| p.r.z).fold(f64::MIN, f64::max);
    let (lo, hi) = (6.0 * DEM_RADIUS, top - 6.0 * DEM_RADIUS);
    let n = grains.iter().filter(|p| p.r.z >= lo && p.r.z < hi).count();
    n as f64 * DEM_VOL / (width * width * (hi - lo))
}
