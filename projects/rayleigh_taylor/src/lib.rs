//! # A grain layer above clear fluid: the Rayleigh–Taylor-like instability
//!
//! The case of Robinson, Ramaioli & Luding (2014, section 4.3; `coupling-and-dem.md` §2.3): free
//! grains (d = 100 µm, ρ_p = 2500 kg/m³, the column's soft linear spring) on a cubic lattice of
//! porosity ε filling the upper half of the water in the column of projects/sediment, the whole
//! layer shifted down by dz = R/4 (1 − cos 2πx/L)(1 − cos 2πy/L), whose term
//! R/4 cos 2πx/L cos 2πy/L is the mode of wavenumber k = 2√2 π/L the estimates are for (the
//! shift also holds cos 2πx/L and cos 2πy/L, of wavenumber 2π/L). The column settles around the held layer, the layer is released, and
//! its lower face, a heavy suspension above clear fluid, is unstable. The amplitude of the mode
//! (its displacement of the layer's lower half) should grow at a
//! rate that the repo's scripts estimate from Chandrasekhar's dispersion relation for two viscous
//! fluids, the suspension taken as a fluid of the mixture's density and a Krieger–Dougherty
//! viscosity ([`chandrasekhar`]); its inviscid limit is √(Agk).

#[path = "customConstants.rs"]
pub mod custom_constants;

pub mod chandrasekhar;

use custom_constants::*;
use glam::DVec3;
use sediment::custom_constants::{DEM_DENS, DEM_RADIUS, GRAVITY, L};
use sediment::FluidName;
use sphdem_core::coupling::drag::Fluid;
use sphdem_core::dem::contact::Linear;
use sphdem_core::dem::particle::DemParticle;
use sphdem_core::dem::placement::{add_grid_dem_particles_spaced, fitted_lattice};
use sphdem_core::dem::scheme::DemScheme;
use sphdem_core::prelude::Particle;
use sphdem_io::naming;
use sphdem_io::vtk::Vtu;
use sphdem_mpi::driver::{
    grains_base, run_coupled, write_coupled_initial, DriverError, RunArgs, RunReport, SetupArgs,
};
use std::f64::consts::PI;
use std::path::Path;

#[cfg(not(all(feature = "LIQ_DEM", feature = "LINEAR")))]
compile_error!("the grain layer needs LIQ_DEM and LINEAR");

/// The drag law of this build.
#[cfg(feature = "STOKES")]
pub type Drag = sphdem_core::coupling::drag::Stokes;
/// The drag law of this build.
#[cfg(not(feature = "STOKES"))]
pub type Drag = sphdem_core::coupling::drag::DiFelice;

/// The grains: free, with the column's linear spring.
pub struct Layer;

impl DemScheme for Layer {
    type Law = Linear;
    const COUPLED: bool = true;
}

/// The coupled scene with drag law `D`.
pub type LayerScene<D> = sediment::Scene<Layer, D>;

/// The run-time choices of `setup`.
#[derive(clap::Args, Clone, Debug)]
pub struct Case {
    /// The layer's nominal porosity
    #[arg(long, default_value_t = POROSITY)]
    pub porosity: f64,
    /// Fluid particles across L
    #[arg(long, default_value_t = sediment::custom_constants::NX)]
    pub nx: usize,
    /// The fluid
    #[arg(long, value_enum, default_value_t = FluidName::Water)]
    pub fluid: FluidName,
    /// End time (s); by default the release time plus 4 e-folds of the viscous estimate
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
            maxtime: None,
            outstep: OUTSTEP,
        }
    }
}

/// The growth-rate estimates of a case: the viscous (Chandrasekhar) and the inviscid one (1/s).
#[derive(Copy, Clone, Debug)]
pub struct Estimates {
    /// Chandrasekhar's rate for the suspension over the clear fluid.
    pub viscous: f64,
    /// √(Agk).
    pub inviscid: f64,
}

impl Case {
    /// The column of projects/sediment for this case (the grain's height is not used).
    pub fn column(&self) -> sediment::Case {
        sediment::Case {
            nx: self.nx,
            fluid: self.fluid,
            maxtime: Some(self.maxtime()),
            outstep: self.outstep,
            release: RELEASE_TIME,
            ..Default::default()
        }
    }

    /// The lattice: n × n columns of spacing L/n, and its porosity.
    pub fn lattice(&self) -> (usize, f64, f64) {
        fitted_lattice(&sediment::grain_kind(), L, self.porosity)
    }

    /// The mode's wavenumber k = 2√2 π/L.
    pub fn wavenumber(&self) -> f64 {
        2.0 * std::f64::consts::SQRT_2 * PI / L
    }

    /// The estimates for the layer at its lattice's porosity over the clear fluid.
    pub fn estimates(&self) -> Estimates {
        let fluid: Fluid = self.fluid.fluid();
        let layer = chandrasekhar::suspension(&fluid, self.lattice().2, DEM_DENS);
        let (g, k) = (GRAVITY.length(), self.wavenumber());
        Estimates {
            viscous: chandrasekhar::viscous_growth_rate(&fluid, &layer, g, k),
            inviscid: chandrasekhar::inviscid_growth_rate(&fluid, &layer, g, k),
        }
    }

    /// The end time.
    pub fn maxtime(&self) -> f64 {
        self.maxtime
            .unwrap_or_else(|| RELEASE_TIME + GROWTH_E_FOLDS / self.estimates().viscous)
    }

    /// Check the values, one line each.
    pub fn check(&self) -> Result<(), DriverError> {
        if !(self.porosity > 0.48 && self.porosity < 1.0) {
            return Err(DriverError::Usage(format!(
                "--porosity {} must lie in (0.48, 1): a cubic lattice of touching spheres has ε = 0.476",
                self.porosity
            )));
        }
        self.column().check()
    }
}

/// The layer: lattice planes from LAYER_BOTTOM up to at most LAYER_TOP, every grain shifted
/// down by SHIFT·R (1 − cos 2πx/L)(1 − cos 2πy/L), at rest. Tags run x fastest from the bottom
/// plane, so the bottom plane holds tags 1 to n².
pub fn grains(case: &Case) -> Vec<DemParticle> {
    let (_, s, _) = case.lattice();
    let (min, max) = (
        DVec3::new(0.0, 0.0, LAYER_BOTTOM - 0.5 * s),
        DVec3::new(L, L, LAYER_TOP + 0.5 * s),
    );
    let mut layer = add_grid_dem_particles_spaced(&sediment::grain_kind(), min, max, s);
    for g in &mut layer {
        g.r.z -= SHIFT * DEM_RADIUS * mode(g.r);
    }
    layer
}

/// The mode's shape (1 − cos 2πx/L)(1 − cos 2πy/L): 0 at the crest (x = y = 0), 4 at the trough
/// (x = y = L/2).
fn mode(r: DVec3) -> f64 {
    (1.0 - (2.0 * PI * r.x / L).cos()) * (1.0 - (2.0 * PI * r.y / L).cos())
}

/// Write the initial files of `case` under the name of `args`: the column's water at rest, at
/// its superficial density among the grains.
pub fn setup(args: &SetupArgs, case: &Case) -> Result<(), DriverError> {
    case.check()?;
    let column = case.column();
    let params = sediment::params(&column);
    let layer = grains(case);
    let mut fluid: Vec<Particle<DVec3>> = sediment::initial_fluid(&column);
    sediment::at_superficial_density(&mut fluid, &layer, &params)?;
    write_coupled_initial::<Layer>(
        args,
        fluid,
        params,
        layer,
        sediment::grain_box(&column),
        sediment::dem_params(case.fluid),
        sediment::walls(),
    )
}

/// Run the layer from the files of `args`.
pub fn run(args: &RunArgs) -> Result<RunReport, DriverError> {
    run_coupled(
        args,
        |_| sediment::walls(),
        sediment::coupling::<LayerScene<Drag>>,
    )
}

/// A layer run, measured.
pub struct Growth {
    /// Time after the release and the k = 2√2π/L mode's amplitude (m, [`amplitude_at`]: R at
    /// the start),
    /// at each output after it.
    pub samples: Vec<(f64, f64)>,
    /// The growth rate fitted to the samples while the amplitude is below LINEAR_AMPLITUDE/k.
    pub rate: f64,
    /// The estimates.
    pub estimates: Estimates,
    /// The report of the run.
    pub report: RunReport,
}

/// The amplitude at output `k` of the grains' run `base` of the mode of wavenumber 2√2π/L (the
/// one the estimates are for): −4 times the least-squares coefficient c of
/// z = z̄ + c cos(2πx/L) cos(2πy/L) over the grains of tags up to `last` (the lower half of the
/// layer: the unstable face). The shift (1 − cos 2πx/L)(1 − cos 2πy/L) also holds the modes
/// cos 2πx/L and cos 2πy/L of wavenumber 2π/L, which this projection leaves out (they are
/// orthogonal to it on the lattice); it is R at the start. Collective, so grains that leave the
/// face one by one (the face's lowest grains settle faster than the layer) barely count.
fn amplitude_at(base: &str, k: u64, last: u64) -> Result<f64, DriverError> {
    let path = naming::output_vtu(base, k, 0);
    let vtu = Vtu::read(&path)?;
    let bad = || DriverError::Usage(format!("{}: no grains", path.display()));
    let tags = vtu.point_array("tag").ok_or_else(bad)?.values.to_f64();
    let r = vtu.points.as_ref().ok_or_else(bad)?.values.to_f64();
    let (mut zm, mut mm) = (0.0, 0.0);
    for (i, _) in tags.iter().enumerate().filter(|(_, t)| **t as u64 <= last) {
        let m = (2.0 * PI * r[3 * i] / L).cos() * (2.0 * PI * r[3 * i + 1] / L).cos();
        zm += r[3 * i + 2] * m;
        mm += m * m;
    }
    Ok(-4.0 * zm / mm)
}

/// The growth rate b of `samples` (time, amplitude): the least-squares fit of
/// a₊e^(bt) + a₋e^(−bt) (the growing and the decaying mode of a start from rest), b scanned from
/// `b_max`/100 to `b_max`.
pub fn growth_rate(samples: &[(f64, f64)], b_max: f64) -> f64 {
    let mut best = (f64::INFINITY, 0.0);
    for k in 0..=2000 {
        let b = b_max * (0.01f64).powf(1.0 - k as f64 / 2000.0);
        // the normal equations of the two-term fit
        let (mut pp, mut pm, mut mm, mut py, mut my) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for &(t, y) in samples {
            let (ep, em) = ((b * t).exp(), (-b * t).exp());
            (pp, pm, mm, py, my) = (
                pp + ep * ep,
                pm + ep * em,
                mm + em * em,
                py + ep * y,
                my + em * y,
            );
        }
        let det = pp * mm - pm * pm;
        if det.abs() < 1e-300 {
            continue;
        }
        let (ap, am) = ((py * mm - my * pm) / det, (my * pp - py * pm) / det);
        let residual: f64 = samples
            .iter()
            .map(|&(t, y)| (y - ap * (b * t).exp() - am * (-b * t).exp()).powi(2))
            .sum();
        if residual < best.0 {
            best = (residual, b);
        }
    }
    best.1
}

/// Set up and run `case` in `dir` (files `layer*`, `out*`) and measure the growth.
pub fn grow(case: &Case, dir: &Path) -> Result<Growth, DriverError> {
    let (args, out) = sediment::set_up_in(dir, "layer", |a| setup(a, case))?;
    let report = run(&args)?;
    let n = case.lattice().0;
    let planes = grains(case).len() / (n * n);
    let lower_half = (n * n * planes.div_ceil(2)) as u64;
    let base = grains_base(&out);
    let times = sediment::output_times(&out)?;
    let mut samples = Vec::new();
    for (k, &t) in times
        .iter()
        .enumerate()
        .filter(|(_, t)| **t >= RELEASE_TIME)
    {
        samples.push((t - RELEASE_TIME, amplitude_at(&base, k as u64, lower_half)?));
    }
    let linear: Vec<(f64, f64)> = samples
        .iter()
        .copied()
        .take_while(|s| s.1.abs() < LINEAR_AMPLITUDE / case.wavenumber())
        .collect();
    if linear.len() < 5 {
        return Err(DriverError::Usage(format!(
            "{} outputs in the linear growth; raise --outstep",
            linear.len()
        )));
    }
    let estimates = case.estimates();
    Ok(Growth {
        rate: growth_rate(&linear, 2.0 * estimates.inviscid),
        samples,
        estimates,
        report,
    })
}
