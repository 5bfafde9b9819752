//! The settling grain against its analytic solutions at NX = 10 (dx = 4 d), as an experiment
//! measures it: the grain's own velocity, released in a column that has settled. And a grain
//! dropped from above the free surface: free fall while it is out of the fluid (not coupled),
//! then in the fluid it settles, and nothing is lost. (Runs in this process: an `mpi` build,
//! which initialises MPI once per process, runs the binaries instead, `tests/mpi.rs`.)
#![cfg(not(feature = "mpi"))]

use sediment::{settle, Case, FluidName, SedimentWith};
use sphdem_core::coupling::drag::{DiFelice, Stokes};
use std::path::PathBuf;

fn fresh_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sphdem-sediment-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn case(fluid: FluidName) -> Case {
    Case {
        fluid,
        ..Default::default()
    }
}

/// The grain in `fluid`, two-way with Di Felice drag: terminal and transient within 1 %.
fn two_way_di_felice_within_one_percent(fluid: FluidName, name: &str) {
    let dir = fresh_dir(name);
    let s = settle::<SedimentWith<DiFelice, false>>(&case(fluid), &dir).unwrap();
    assert!(
        s.terminal_error.abs() < 0.01,
        "terminal {:+.3e}",
        s.terminal_error
    );
    assert!(
        s.transient_error < 0.01,
        "transient {:.3e}",
        s.transient_error
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn two_way_di_felice_in_water_within_one_percent() {
    two_way_di_felice_within_one_percent(FluidName::Water, "water");
}

#[test]
fn two_way_di_felice_in_water_glycerol_within_one_percent() {
    two_way_di_felice_within_one_percent(FluidName::Glycerol, "glycerol");
}

#[test]
fn one_way_stokes_within_half_a_percent() {
    let dir = fresh_dir("stokes");
    let s = settle::<SedimentWith<Stokes, true>>(&case(FluidName::Water), &dir).unwrap();
    assert!(
        s.terminal_error.abs() < 0.005,
        "terminal {:+.3e}",
        s.terminal_error
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_grain_above_the_surface_falls_freely_then_settles_in_the_fluid() {
    use sediment::custom_constants::{DEM_RADIUS, DEPTH, GRAVITY};
    // released 1.5 mm above the surface (z = 6 mm) after the column has settled for 2 ms: it
    // falls for 17 ms, enters the water at 0.17 m/s and slows to v_t within a few τ_p
    let (release, maxtime) = (0.002, 0.032);
    let case = Case {
        height: DEPTH + 1.5e-3 + DEM_RADIUS,
        release,
        maxtime: Some(maxtime),
        outstep: 32,
        ..Default::default()
    };
    let dir = fresh_dir("surface");
    let (out, _) = sediment::setup_and_run::<SedimentWith<DiFelice, false>>(&case, &dir).unwrap();
    let times = sediment::output_times(&out).unwrap();
    let g = GRAVITY.length();
    let mut above = 0;
    for (k, &t) in times.iter().enumerate().filter(|(_, t)| **t > release) {
        let (r, v) = sediment::grain_at(&out, k as u64).unwrap();
        // no fluid particle within reach (2h = 1.2 mm of the top layer, 0.2 mm below the
        // surface) while the grain is more than 1 mm above the surface
        if r.z > DEPTH + 1e-3 {
            above += 1;
            // (outputs hold single precision)
            let free = g * (t - release);
            assert!(
                (-v.z / free - 1.0).abs() < 1e-6,
                "above the fluid at t = {t}: v = {v}, free fall {free}"
            );
        }
    }
    assert!(above >= 5, "{above} outputs above the fluid");
    // in the fluid it ends at the terminal velocity (the flow it stirred up on entry still
    // decaying: 5 %)
    let (r, v) = sediment::grain_at(&out, times.len() as u64 - 1).unwrap();
    let vt = sediment::analytic_speed(&DiFelice, &case.fluid.fluid(), 1.0);
    assert!(r.z < DEPTH - 1e-4, "the grain is in the water: z = {}", r.z);
    assert!(
        (-v.z / vt - 1.0).abs() < 0.05,
        "v = {} against v_t = {vt}",
        -v.z
    );
    let _ = std::fs::remove_dir_all(&dir);
}
