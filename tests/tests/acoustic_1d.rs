//! A 1D standing sound wave: a small density perturbation ε cos(kx) in a periodic box, released
//! from rest, oscillates as ε cos(ckt) with the Tait sound speed c = √(γB/ρ0). Checks the EOS,
//! continuity and pressure force together (and the 1D code path) against linear acoustics.

use sphdem_core::kernel::CubicSpline;
use sphdem_core::prelude::*;
use sphdem_core::sph::viscosity::Morris;
use sphdem_tests::lattice;
use std::f64::consts::PI;

struct Acoustic;
impl Scheme for Acoustic {
    type V = Vec1;
    type Kernel = CubicSpline;
    type Viscosity = Morris;
    const ANTICLUMPING: bool = false;
}

const EPS: f64 = 1e-3;
const K: f64 = 2.0 * PI;

/// The amplitude of the cos(kx) mode of ρ/ρ0 − 1.
fn amplitude(ps: &[Particle<Vec1>]) -> f64 {
    let (num, den) = ps.iter().fold((0.0, 0.0), |(n, d), p| {
        let c = (K * p.r.0).cos();
        (n + (p.dens / 1000.0 - 1.0) * c, d + c * c)
    });
    num / den
}

#[test]
fn standing_wave_oscillates_at_the_sound_speed() {
    // 200 particles per wavelength, h = 2 PSEP; with h = 1.5 PSEP the cubic spline's lattice sums
    // are 1.5 % off and the wave runs 1.5 % slow (a deviation of 6 % after one period)
    let (n, hfac) = (200, 2.0);
    let mut params = Params::periodic_box(1, n, hfac);
    params.viscosity = 1e-5;
    params.shifting = 0.0;
    let c = params.spsound;
    let psep = params.psep;
    let mut ps = lattice::<Vec1>(n, hfac, |_| Vec1(0.0), |_| Vec1(0.0));
    for p in ps.iter_mut() {
        p.dens = 1000.0 * (1.0 + EPS * (K * p.r.0).cos());
        p.mass = p.dens * psep;
    }
    let halo = SerialHalo::new(params.boundaries::<Vec1>());
    let mut sim =
        Simulation::<Acoustic>::new(ps, params, Globals::default(), Box::new(halo)).unwrap();
    let period = 1.0 / c;
    let mut worst: f64 = 0.0;
    while sim.globals().time < period {
        sim.step(&mut NoHooks).unwrap();
        let t = sim.globals().time;
        let expected = (c * K * t).cos();
        worst = worst.max((amplitude(sim.data.locals()) / EPS - expected).abs());
    }
    // over one period the mode follows cos(ckt) to 1 % of its amplitude (measured 0.31 %; 1.24 %
    // with 100 particles per wavelength: second order in the resolution)
    assert!(
        worst < 0.01,
        "largest deviation {worst:.4} of the amplitude"
    );
}
