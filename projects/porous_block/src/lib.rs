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
use sediment::custom_constants::{DEM_DENS, DEM_RADIUS, L, POROSITY_FLOOR};
use sediment::{Column, FluidName};
use sphdem_core::coupling::drag::DragLaw;
use sphdem_core::coupling::porosity::porosity_of;
use sphdem_core::coupling::scheme::CouplingScheme;
use sphdem_core::coupling::terminal::di_felice_settling_velocity;
use sphdem_core::dem::contact::Linear;
use sphdem_core::dem::particle::DemParticle;
use sphdem_core::dem::placement::{add_grid_dem_particles_spaced, Grains};
use sphdem_core::dem::scheme::DemScheme;
use sphdem_core::kernel::Wendland;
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

/// The coupled scene with drag law `D`.
pub struct BlockScene<D>(std::marker::PhantomData<D>);

impl<D: DragLaw + Default> CouplingScheme for BlockScene<D> {
    type Fluid = Column;
    type Dem = Block;
    type Drag = D;
}

/// The run-time choices of `setup`.
#[derive(clap::Args, Clone, Debug)]
pub struct Case {
    /// The block's nominal porosity
    #[arg(long, default_value_t = POROSITY)]
    pub porosity: f64,
    /// Fluid particles across L
    #[arg(long, default_value_t = sediment::custom_constants::NX)]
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
            nx: sediment::custom_constants::NX,
            fluid: FluidName::Water,
            bottom: BOTTOM,
            top: TOP,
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
            maxtime: Some(self.maxtime.unwrap_or(RELEASE_TIME + SETTLING_TIME)),
            outstep: self.outstep,
            release: RELEASE_TIME,
            ..Default::default()
        }
    }

    /// The lattice: n × n columns of spacing L/n across the box, n the whole number nearest
    /// to L over the spacing d (π/(6(1 − ε)))^(1/3) of the nominal porosity; and the block's
    /// actual porosity 1 − (π/6) d³/s³.
    pub fn lattice(&self) -> (usize, f64, f64) {
        let d = 2.0 * DEM_RADIUS;
        let s = d * (std::f64::consts::PI / (6.0 * (1.0 - self.porosity))).cbrt();
        let n = (L / s).round().max(1.0) as usize;
        let s = L / n as f64;
        (n, s, 1.0 - std::f64::consts::PI / 6.0 * (d / s).powi(3))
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
        if !(self.bottom > DEM_RADIUS && self.top > self.bottom && self.top < depth - DEM_RADIUS) {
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
    let kind = Grains {
        radius: DEM_RADIUS,
        density: DEM_DENS,
        first_tag: 1,
    };
    let (min, max) = (
        DVec3::new(0.0, 0.0, case.bottom - 0.5 * s),
        DVec3::new(L, L, case.top + 0.5 * s),
    );
    add_grid_dem_particles_spaced(&kind, min, max, s)
}

/// The fluid at rest around the block: the column's water, each particle at its superficial
/// density ρ̂ = ερ and mass ρ̂ PSEP³, with ε from the grains.
pub fn initial_fluid(case: &Case) -> Result<Vec<Particle<DVec3>>, DriverError> {
    let column = case.column();
    let params = sediment::params(&column);
    let mut fluid = sediment::initial_fluid(&column);
    let radius = sediment::custom_constants::COUPLING_RADIUS_OVER_H * params.hfac * params.psep;
    let eps = porosity_of::<Wendland>(
        &fluid,
        &grains(case),
        params.boundaries(),
        radius,
        POROSITY_FLOOR,
    )?;
    for (p, e) in fluid.iter_mut().zip(eps) {
        p.porosity = e;
        p.dens *= e;
        p.mass *= e;
    }
    Ok(fluid)
}

/// Write the initial files of `case` under the name of `args`.
pub fn setup(args: &SetupArgs, case: &Case) -> Result<(), DriverError> {
    case.check()?;
    let column = case.column();
    write_coupled_initial::<Block>(
        args,
        initial_fluid(case)?,
        sediment::params(&column),
        grains(case),
        sediment::grain_box(&column),
        sediment::dem_params(case.fluid),
        sediment::walls(),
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
    /// Time after the release and the block's speed (downwards), at each output after it.
    pub samples: Vec<(f64, f64)>,
    /// The block's terminal speed (mean over the last quarter of the samples).
    pub terminal: f64,
    /// The mean porosity the fluid sees inside the block (between its lowest and highest
    /// lattice planes), at the last output.
    pub seen: f64,
    /// The report of the run.
    pub report: RunReport,
}

/// Set up and run `case` in `dir` (files `block*`, `out*`) and measure the block's speed.
pub fn sink(case: &Case, dir: &Path) -> Result<Sinking, DriverError> {
    let (args, out) = sediment::set_up_in(dir, "block", |a| setup(a, case))?;
    let report = run_coupled(
        &args,
        sediment::walls(),
        sediment::coupling::<BlockScene<Drag>>,
    )?;
    let times = sediment::output_times(&out)?;
    let mut samples = Vec::new();
    let mut last = (0.0, 0.0);
    for (k, &t) in times.iter().enumerate().filter(|(_, t)| **t > RELEASE_TIME) {
        let (vz, lowest, highest) = block_at(&grains_base(&out), k as u64)?;
        samples.push((t - RELEASE_TIME, -vz));
        last = (lowest, highest);
    }
    if samples.len() < 4 {
        return Err(DriverError::Usage(format!(
            "{} outputs after the release; raise --outstep",
            samples.len()
        )));
    }
    let tail = &samples[samples.len() * 3 / 4..];
    let terminal = tail.iter().map(|s| s.1).sum::<f64>() / tail.len() as f64;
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
