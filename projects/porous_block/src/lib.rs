//! # A porous block settling through a closed column
//!
//! The homogeneous porous block of Robinson, Ramaioli & Luding (2014, section 4.2;
//! `coupling-and-dem.md` §2.2): grains (d = 100 µm, ρ_p = 2500 kg/m³) on a cubic lattice that
//! fills the cross-section of the column of projects/sediment, moving as one rigid block
//! (`DEM_BLOCK`), released from rest in fluid that has settled around it. The fluid inside the
//! block starts at its superficial density at rest, ρ̂ = ερ. In the closed column the fluid
//! flows up through the block as it sinks (εu + (1 − ε)v = 0), so the superficial slip is the
//! block's speed, and the force balance (the fluid carries the mixture's weight, the drag on
//! each grain is ε(ρ_p − ρ_f)V g) gives with Di Felice drag
//!
//! C_d(Re) Re² = (4/3) Ar ε^(1+χ(Re)), v = Re ν/d
//!
//! (the ε^(1+χ) convention: this model's drag is f = ½ρ C_d A |U_s|U_s ε^(−χ), and the extra
//! ε comes from the buoyancy of the mixture's pressure gradient; the ε^χ of the earlier
//! scripts drops it).

#[path = "customConstants.rs"]
pub mod custom_constants;

use custom_constants::*;
use glam::DVec3;
use sediment::custom_constants::{DEM_DENS, DEM_RADIUS, L};
use sediment::{Column, FluidName};
use sphdem_core::coupling::drag::DragLaw;
use sphdem_core::coupling::scheme::CouplingScheme;
use sphdem_core::coupling::terminal::di_felice_settling_velocity;
use sphdem_core::dem::contact::Linear;
use sphdem_core::dem::particle::DemParticle;
use sphdem_core::dem::placement::{add_grid_dem_particles_spaced, fitted_lattice};
use sphdem_core::dem::scheme::DemScheme;
use sphdem_core::dem::wall::Wall;
use sphdem_core::params::Params;
use sphdem_core::prelude::Particle;
use sphdem_io::restart::read_restart_all;
use sphdem_mpi::driver::{
    grains_base, run_coupled, write_coupled_initial, DriverError, RunReport, SetupArgs,
};
use std::path::Path;

#[cfg(not(all(feature = "LIQ_DEM", feature = "DEM_BLOCK")))]
compile_error!("the porous block needs LIQ_DEM and DEM_BLOCK");

/// The drag law of this build.
#[cfg(feature = "STOKES")]
pub type Drag = sphdem_core::coupling::drag::Stokes;
/// The drag law of this build.
#[cfg(not(feature = "STOKES"))]
pub type Drag = sphdem_core::coupling::drag::DiFelice;

/// The grains: one rigid block (they never touch: no contacts to sum).
pub struct Block;

impl DemScheme for Block {
    type Law = Linear;
    const DEM_BLOCK: bool = true;
    const NO_DEM_CONTACTS: bool = true;
    const COUPLED: bool = true;
}

/// The coupled scene with drag law `D`, the fluid feeling the grains through their reaction or
/// (`SEPARATE`) its own drag from the solids' velocity (`LIQ_DEM_SEPARATE_DRAGS`).
pub struct BlockSceneWith<D, const SEPARATE: bool>(std::marker::PhantomData<D>);

impl<D: DragLaw + Default, const SEPARATE: bool> CouplingScheme for BlockSceneWith<D, SEPARATE> {
    type Fluid = Column;
    type Dem = Block;
    type Drag = D;
    const SEPARATE_DRAGS: bool = SEPARATE;
}

/// The coupled scene of this build: its drag law, and `LIQ_DEM_SEPARATE_DRAGS`.
pub type BlockScene = BlockSceneWith<Drag, { cfg!(feature = "LIQ_DEM_SEPARATE_DRAGS") }>;

/// The run-time choices of `setup`.
#[derive(clap::Args, Clone, Debug)]
pub struct Case {
    /// The block's nominal porosity
    #[arg(long, default_value_t = POROSITY)]
    pub porosity: f64,
    /// Fluid particles across L
    #[arg(long, default_value_t = NX)]
    pub nx: usize,
    /// The fluid
    #[arg(long, value_enum, default_value_t = FluidName::Water)]
    pub fluid: FluidName,
    /// Lowest lattice plane (m)
    #[arg(long, default_value_t = BOTTOM)]
    pub bottom: f64,
    /// Highest lattice plane, at most (m)
    #[arg(long, default_value_t = TOP)]
    pub top: f64,
    /// The homogeneous block instead: grains and fluid filling a periodic cube L³, the mixture's
    /// weight carried by a pressure drop across the periodic z faces (DENS_DROP); the measure is
    /// the superficial slip, which has no faces to feel
    #[arg(long)]
    pub periodic: bool,
    /// End time (s); by default the release time plus SETTLING_TIME
    #[arg(long)]
    pub maxtime: Option<f64>,
    /// Number of outputs over [0, maxtime]
    #[arg(long, default_value_t = OUTSTEP)]
    pub outstep: u64,
}

impl Default for Case {
    fn default() -> Self {
        Case {
            porosity: POROSITY,
            nx: NX,
            fluid: FluidName::Water,
            bottom: BOTTOM,
            top: TOP,
            periodic: false,
            maxtime: None,
            outstep: OUTSTEP,
        }
    }
}

impl Case {
    /// The column of projects/sediment for this case (the grain's height is not used).
    pub fn column(&self) -> sediment::Case {
        sediment::Case {
            nx: self.nx,
            fluid: self.fluid,
            maxtime: Some(self.maxtime.unwrap_or(self.release() + SETTLING_TIME)),
            outstep: self.outstep,
            release: self.release(),
            ..Default::default()
        }
    }

    /// The release time: RELEASE_TIME in the column; 0 in the periodic cube, which starts in
    /// the pressure gradient of the mixture's weight.
    pub fn release(&self) -> f64 {
        if self.periodic {
            0.0
        } else {
            RELEASE_TIME
        }
    }

    /// The fluid's parameters: the column's; or the periodic cube L³ with the DENS_DROP of the
    /// mixture's weight ρ_m g L, ρ_m = ερ_f + (1 − ε)ρ_p.
    pub fn params(&self) -> Params {
        let column = sediment::params(&self.column());
        if !self.periodic {
            return column;
        }
        let cube = Params {
            rmax: [L; 3],
            periodic: [true; 3],
            ghost: [0; 6],
            ..column
        };
        let eps = self.lattice().2;
        let jump = sediment::density_jump(&cube, eps, self.mixture_weight() * L);
        Params {
            dens_drop: [0.0, 0.0, jump],
            ..cube
        }
    }

    /// The mixture's weight per volume ρ_m g.
    fn mixture_weight(&self) -> f64 {
        let eps = self.lattice().2;
        (eps * self.fluid.fluid().density + (1.0 - eps) * DEM_DENS)
            * sediment::custom_constants::GRAVITY.length()
    }

    /// The lattice: n × n columns of spacing L/n across the box, n the whole number nearest
    /// to L over the spacing d (π/(6(1 − ε)))^(1/3) of the nominal porosity; and the block's
    /// actual porosity 1 − (π/6) d³/s³.
    pub fn lattice(&self) -> (usize, f64, f64) {
        fitted_lattice(&sediment::grain_kind(), L, self.porosity)
    }

    /// Check the values, one line each.
    pub fn check(&self) -> Result<(), DriverError> {
        let bad = |m: String| Err(DriverError::Usage(m));
        if !(self.porosity > 0.48 && self.porosity < 1.0) {
            return bad(format!(
                "--porosity {} must lie in (0.48, 1): a cubic lattice of touching spheres has ε = 0.476",
                self.porosity
            ));
        }
        let depth = sediment::custom_constants::DEPTH;
        let planes_fit =
            self.bottom > DEM_RADIUS && self.top > self.bottom && self.top < depth - DEM_RADIUS;
        if !self.periodic && !planes_fit {
            return bad(format!(
                "--bottom {} and --top {} must satisfy R < bottom < top < {} (the fluid's depth \
                 less R)",
                self.bottom,
                self.top,
                depth - DEM_RADIUS
            ));
        }
        Ok(())
    }
}

/// The block: grains on the lattice of `case` from `bottom` up to at most `top`, at rest
/// (the seed's `addGridDEMparticles` with the lattice's spacing).
pub fn grains(case: &Case) -> Vec<DemParticle> {
    let (_, s, _) = case.lattice();
    let (min, max) = if case.periodic {
        (DVec3::ZERO, DVec3::splat(L))
    } else {
        (
            DVec3::new(0.0, 0.0, case.bottom - 0.5 * s),
            DVec3::new(L, L, case.top + 0.5 * s),
        )
    };
    add_grid_dem_particles_spaced(&sediment::grain_kind(), min, max, s)
}

/// The fluid at rest around the block: the column's water (or, periodic, the cube's fluid in
/// the pressure gradient of the mixture's weight, P = ρ_m g (L/2 − z)), at its superficial
/// density among the grains.
pub fn initial_fluid(case: &Case) -> Result<Vec<Particle<DVec3>>, DriverError> {
    let params = case.params();
    let mut fluid = if case.periodic {
        let weight = case.mixture_weight();
        sediment::fluid_lattice([case.nx; 3], &params, |r| weight * (0.5 * L - r.z))
    } else {
        sediment::initial_fluid(&case.column())
    };
    sediment::at_superficial_density(&mut fluid, &grains(case), &params)?;
    Ok(fluid)
}

/// The grains' walls for the fluid's parameters `params`: the floor, unless the box is periodic
/// in z.
pub fn walls(params: &Params) -> Vec<Wall> {
    if params.periodic[2] {
        Vec::new()
    } else {
        sediment::walls()
    }
}

/// Write the initial files of `case` under the name of `args`.
pub fn setup(args: &SetupArgs, case: &Case) -> Result<(), DriverError> {
    case.check()?;
    let params = case.params();
    let dem_box = Params {
        ghost: [0; 6],
        ..params.clone()
    };
    write_coupled_initial::<Block>(
        args,
        initial_fluid(case)?,
        params.clone(),
        grains(case),
        dem_box,
        sediment::dem_params(case.fluid),
        walls(&params),
    )
}

/// The block's reference velocity: the Di Felice force balance at porosity `eps` in `case`'s
/// fluid (downwards).
pub fn reference_velocity(case: &Case, eps: f64) -> f64 {
    di_felice_settling_velocity(
        &case.fluid.fluid(),
        2.0 * DEM_RADIUS,
        DEM_DENS,
        sediment::custom_constants::GRAVITY.length(),
        eps,
    )
}

/// A block run, measured.
pub struct Sinking {
    /// Time after the release and the block's speed (downwards; periodic: the superficial slip
    /// ε(ū − v) of the block through the fluid), at each output after it.
    pub samples: Vec<(f64, f64)>,
    /// The block's terminal speed: the [`steady_value`] of the second half of the samples.
    pub terminal: f64,
    /// The mean porosity the fluid sees inside the block (between its lowest and highest
    /// lattice planes), at the last output.
    pub seen: f64,
    /// The report of the run.
    pub report: RunReport,
}

/// Set up and run `case` in `dir` (files `block*`, `out*`) with this build's scene and measure
/// the block's speed.
pub fn sink(case: &Case, dir: &Path) -> Result<Sinking, DriverError> {
    sink_with::<BlockScene>(case, dir)
}

/// [`sink`] with the coupled scene `C`.
pub fn sink_with<C: CouplingScheme<Dem = Block>>(
    case: &Case,
    dir: &Path,
) -> Result<Sinking, DriverError>
where
    C::Drag: Default,
{
    let (args, out) = sediment::set_up_in(dir, "block", |a| setup(a, case))?;
    let report = run_coupled(&args, walls, sediment::coupling::<C>)?;
    let times = sediment::output_times(&out)?;
    let (mut samples, mut last) = (Vec::new(), (0.0, 0.0));
    let (release, eps) = (case.release(), case.lattice().2);
    for (k, &t) in times.iter().enumerate().filter(|(_, t)| **t > release) {
        let (vz, lowest, highest) = block_at(&grains_base(&out), k as u64)?;
        let speed = if case.periodic {
            eps * (fluid_velocity_at(&out, k as u64)? - vz)
        } else {
            -vz
        };
        samples.push((t - release, speed));
        last = (lowest, highest);
    }
    if samples.len() < 4 {
        return Err(DriverError::Usage(format!(
            "{} outputs after the release; raise --outstep",
            samples.len()
        )));
    }
    let terminal = steady_value(&samples[samples.len() / 2..]);
    let fluid = read_restart_all::<DVec3, Particle<DVec3>>(&out, times.len() as u64 - 1)?;
    let inside: Vec<f64> = fluid
        .particles
        .iter()
        .filter(|p| p.r.z > last.0 && p.r.z < last.1)
        .map(|p| p.porosity)
        .collect();
    let seen = inside.iter().sum::<f64>() / inside.len().max(1) as f64;
    Ok(Sinking {
        samples,
        terminal,
        seen,
        report,
    })
}

/// The block's vertical velocity and its lowest and highest grain at output `k` of the grains'
/// run `base` (every grain moves alike).
fn block_at(base: &str, k: u64) -> Result<(f64, f64, f64), DriverError> {
    let path = sphdem_io::naming::output_vtu(base, k, 0);
    let vtu = sphdem_io::vtk::Vtu::read(&path)?;
    let bad = || DriverError::Usage(format!("{}: no grains", path.display()));
    let v = vtu.point_array("v").ok_or_else(bad)?.values.to_f64();
    let r = vtu.points.as_ref().ok_or_else(bad)?.values.to_f64();
    let n = v.len() / 3;
    let vz = (0..n).map(|i| v[3 * i + 2]).sum::<f64>() / n as f64;
    let (lo, hi) = (0..n).fold((f64::MAX, f64::MIN), |(lo, hi), i| {
        (lo.min(r[3 * i + 2]), hi.max(r[3 * i + 2]))
    });
    Ok((vz, lo, hi))
}

/// The steady value under the column's acoustic oscillation (the block's speed swings by about
/// ±8 % with the period 4H/c₀ ≈ 3 ms of the weakly compressible column, barely damped): the
/// least-squares fit of v = a + b cos ωt + c sin ωt to `samples` (time, value), with ω the best
/// of a scan from one period over the samples' span to four sample spacings; returns a. A plain
/// mean over a span that is not a whole number of periods is off by up to the amplitude times
/// period/(π span).
pub fn steady_value(samples: &[(f64, f64)]) -> f64 {
    let n = samples.len();
    let mean = samples.iter().map(|s| s.1).sum::<f64>() / n as f64;
    if n < 8 {
        return mean;
    }
    let (t0, t1) = (samples[0].0, samples[n - 1].0);
    let (longest, shortest) = (t1 - t0, 4.0 * (t1 - t0) / (n - 1) as f64);
    let mut best = (f64::INFINITY, mean);
    for k in 0..=400 {
        let period = longest * (shortest / longest).powf(k as f64 / 400.0);
        let omega = 2.0 * std::f64::consts::PI / period;
        let basis = |t: f64| [1.0, (omega * (t - t0)).cos(), (omega * (t - t0)).sin()];
        // normal equations of the three-term fit
        let (mut m, mut rhs) = ([[0.0; 3]; 3], [0.0; 3]);
        for &(t, v) in samples {
            let b = basis(t);
            for i in 0..3 {
                rhs[i] += b[i] * v;
                for j in 0..3 {
                    m[i][j] += b[i] * b[j];
                }
            }
        }
        let Some(x) = solve3(m, rhs) else { continue };
        let residual: f64 = samples
            .iter()
            .map(|&(t, v)| {
                let b = basis(t);
                (v - x[0] * b[0] - x[1] * b[1] - x[2] * b[2]).powi(2)
            })
            .sum();
        if residual < best.0 {
            best = (residual, x[0]);
        }
    }
    best.1
}

/// The solution of the 3 × 3 system m x = rhs by Cramer's rule (None when m is singular).
fn solve3(m: [[f64; 3]; 3], rhs: [f64; 3]) -> Option<[f64; 3]> {
    let det = |a: [[f64; 3]; 3]| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let d = det(m);
    if d.abs() < 1e-12 * m[0][0].powi(3) {
        return None;
    }
    let mut x = [0.0; 3];
    for (k, xk) in x.iter_mut().enumerate() {
        let mut a = m;
        for i in 0..3 {
            a[i][k] = rhs[i];
        }
        *xk = det(a) / d;
    }
    Some(x)
}

/// The fluid's mean vertical velocity ū = Σ V_a u_a/Σ V_a (V_a = m_a/ρ̂_a, the volume each
/// particle stands for) at output `k` of the fluid's run `out` (rank 0's file: one rank).
fn fluid_velocity_at(out: &str, k: u64) -> Result<f64, DriverError> {
    let path = sphdem_io::naming::output_vtu(out, k, 0);
    let vtu = sphdem_io::vtk::Vtu::read(&path)?;
    let field = |name: &str| {
        vtu.point_array(name)
            .map(|a| a.values.to_f64())
            .ok_or_else(|| DriverError::Usage(format!("{}: no field {name}", path.display())))
    };
    let (v, mass, dens) = (field("v")?, field("mass")?, field("dens")?);
    let (mut flux, mut volume) = (0.0, 0.0);
    for (a, (m, rho)) in mass.iter().zip(&dens).enumerate() {
        flux += m / rho * v[3 * a + 2];
        volume += m / rho;
    }
    Ok(flux / volume)
}
