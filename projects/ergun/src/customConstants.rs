//! customConstants for the fixed bed (the original's `ergun` case, `coupling-and-dem.md` §2.4):
//! water driven through a fully periodic cube of fixed grains (FIXED_DEM) by a pressure drop
//! imposed as a density jump across the periodic x faces (DENS_DROP). `./setup NAME --re R
//! --porosity E --nx N --maxtime T --outstep K` overrides the run-time ones.

#![allow(dead_code)]

pub const L: f64 = 6.6e-3; // the box is a periodic cube of side L
pub const DEM_RADIUS: f64 = 100e-6; // grain radius (d = 200 µm)
pub const DEM_DENS: f64 = 2500.0; // grain density (only τ_p, the coupling step, depends on it)
pub const POROSITY: f64 = 0.8; // the bed's nominal porosity (lattice spacing d (π/(6(1−ε)))^(1/3))
pub const RE: f64 = 0.1; // target Reynolds number ρ U d/μ of the superficial velocity U
pub const NX: usize = 10; // fluid particles across L (PSEP = L/NX: 3.3 d at 10)
pub const HFAC: f64 = 1.5; // h = HFAC·PSEP
pub const GAMMA: f64 = 7.0; // Tait exponent
pub const CSFAC: f64 = 10.0; // sound speed over the larger of the fluid's speed and √(ΔP/ρ)
pub const CFL: f64 = 0.6; // CFL factor
pub const DENSITY: f64 = 1000.0; // water
pub const VISCOSITY: f64 = 8.9e-4; // water's μ (Pa s)
pub const DEM_K: f64 = 1e-3; // the column's soft spring (no contacts: it only sets t_c)
pub const RELAXATION_TIMES: f64 = 25.0; // the run lasts 25 drag relaxation times ρ̂/β of the fluid
pub const OUTSTEP: u64 = 50; // outputs over [0, MAXTIME]
pub const RESTART_EVERY_N_STEPS: u64 = 10; // a restart every 10 outputs
