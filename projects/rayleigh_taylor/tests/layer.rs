//! The grain layer's estimates and measurement (`cargo test -p rayleigh_taylor`).

use rayleigh_taylor::chandrasekhar::{inviscid_growth_rate, suspension, viscous_growth_rate};
use rayleigh_taylor::{grains, growth_rate, Case};
use sediment::custom_constants::{DEM_DENS, DEM_RADIUS, GRAVITY, L};
use sediment::FluidName;

/// Chandrasekhar's viscous rate for the suspension over clear fluid reproduces the values the
/// reference derives (`coupling-and-dem.md` §2.3, k = 2√2π/L): water–glycerol 9.1 1/s at
/// ε = 0.93 (inviscid 29.3) and 18.5 at 0.8, water 25.8 at 0.93 and 43.5 at 0.8, each within 1 %.
#[test]
fn the_viscous_estimate_matches_the_reference() {
    let k = 2.0 * std::f64::consts::SQRT_2 * std::f64::consts::PI / L;
    let g = GRAVITY.length();
    for (fluid, eps, expected) in [
        (FluidName::Glycerol, 0.93, 9.1),
        (FluidName::Glycerol, 0.8, 18.5),
        (FluidName::Water, 0.93, 25.8),
        (FluidName::Water, 0.8, 43.5),
    ] {
        let clear = fluid.fluid();
        let layer = suspension(&clear, eps, DEM_DENS);
        let n = viscous_growth_rate(&clear, &layer, g, k);
        assert!(
            (n / expected - 1.0).abs() < 0.01,
            "{fluid:?} ε = {eps}: {n}"
        );
        let inviscid = inviscid_growth_rate(&clear, &layer, g, k);
        if fluid == FluidName::Glycerol && eps == 0.93 {
            assert!((inviscid / 29.3 - 1.0).abs() < 0.01, "{inviscid}");
        }
    }
}

/// The viscous rate tends to the inviscid one as the viscosities vanish.
#[test]
fn the_viscous_estimate_has_the_inviscid_limit() {
    let k = 2221.0;
    let clear = FluidName::Water.fluid();
    let mut thin = suspension(&clear, 0.8, DEM_DENS);
    let mut light = clear;
    thin.viscosity *= 1e-6;
    light.viscosity *= 1e-6;
    let (n, inviscid) = (
        viscous_growth_rate(&light, &thin, 9.81, k),
        inviscid_growth_rate(&light, &thin, 9.81, k),
    );
    assert!((n / inviscid - 1.0).abs() < 1e-3, "{n} against {inviscid}");
}

/// The fit recovers the rate of a growing and a decaying mode.
#[test]
fn the_growth_fit_recovers_the_rate() {
    let samples: Vec<(f64, f64)> = (0..30)
        .map(|i| {
            let t = 2e-3 * i as f64;
            (t, 3e-5 * (40.0 * t).exp() + 2e-5 * (-40.0 * t).exp())
        })
        .collect();
    let b = growth_rate(&samples, 100.0);
    assert!((b / 40.0 - 1.0).abs() < 5e-3, "{b}");
}

/// The layer's lower face carries the shift: the bottom plane's grains nearest the trough sit
/// nearly R below those at the crest, and the layer holds n² grains per plane.
#[test]
fn the_layer_starts_with_the_shift() {
    let case = Case::default();
    let (n, _, _) = case.lattice();
    let layer = grains(&case);
    assert_eq!(layer.len() % (n * n), 0);
    let bottom = &layer[..n * n];
    let (lo, hi) = bottom.iter().fold((f64::MAX, f64::MIN), |(lo, hi), g| {
        (lo.min(g.r.z), hi.max(g.r.z))
    });
    // the lattice points nearest the trough are off it by half a spacing: the shift there is
    // a little under R
    assert!(
        hi - lo > 0.9 * DEM_RADIUS && hi - lo <= DEM_RADIUS,
        "{}",
        hi - lo
    );
}
