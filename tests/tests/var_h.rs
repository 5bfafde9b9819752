//! `VAR_H`: the smoothing length follows the density, h = HFAC (m/ρ)^{1/d}, with the grad-h
//! factor Ω in the pressure force and continuity equation (Price 2012; `sph::grad_h`). After a
//! run from a non-uniform density every particle keeps h ρ^{1/d} = HFAC m^{1/d}; linear momentum
//! is conserved to round-off; Ω on a lattice is the hand-summed one; a restart continues bit for
//! bit; and the neighbour lists are rebuilt when h grows beyond what their skin covers.

mod common;

use common::*;
use glam::DVec2;
use sphdem_core::kernel::{CubicSpline, Normalised, Wendland};
use sphdem_core::neighbours::Located;
use sphdem_core::prelude::*;
use sphdem_core::sph::viscosity::{Monaghan, Morris};
use sphdem_io::naming;
use sphdem_io::vtk::Vtu;
use sphdem_mpi::driver::{run, write_initial, SetupArgs};
use sphdem_tests::{lattice, uniform};
use std::f64::consts::PI;

/// Wendland C2, Monaghan's viscosity and anti-clumping (its grad-h form), variable h.
struct VarH;
impl Scheme for VarH {
    type V = DVec2;
    type Kernel = Wendland;
    type Viscosity = Monaghan;
    const ANTICLUMPING: bool = true;
    const VAR_H: bool = true;
}

/// The cubic spline with Morris' viscosity, variable h (for the lattice's Ω).
struct CubicVarH;
impl Scheme for CubicVarH {
    type V = DVec2;
    type Kernel = CubicSpline;
    type Viscosity = Morris;
    const ANTICLUMPING: bool = false;
    const VAR_H: bool = true;
}

const N: usize = 24;
const HFAC: f64 = 1.5;
const RHO0: f64 = 1000.0;

/// A periodic box of N² particles jittered by up to 0.1 PSEP with random velocities up to 0.25
/// (c = 10) and a density perturbation without symmetry,
/// ρ = ρ0 [1 + 0.05 cos(2πx + 0.3) + 0.03 sin(4πy + 1.1)] (so h varies by ±4 %).
fn case() -> (Vec<Particle<DVec2>>, Params) {
    let mut rnd = uniform(23);
    let mut vector = move || DVec2::new(rnd() - 0.5, rnd() - 0.5);
    let mut ps = lattice(N, HFAC, |_| vector() * 0.2, |_| DVec2::ZERO);
    let mut rnd = uniform(29);
    for p in ps.iter_mut() {
        let (x, y) = (p.r.x, p.r.y);
        p.dens =
            RHO0 * (1.0 + 0.05 * (2.0 * PI * x + 0.3).cos() + 0.03 * (4.0 * PI * y + 1.1).sin());
        p.v = DVec2::new(rnd() - 0.5, rnd() - 0.5) * 0.5;
        p.vhat = p.v;
        p.v0 = p.v;
    }
    let mut params = Params::periodic_box(2, N, HFAC);
    params.shifting = 0.0;
    (ps, params)
}

fn momentum(ps: &[Particle<DVec2>]) -> DVec2 {
    ps.iter().fold(DVec2::ZERO, |m, p| m + p.v * p.mass)
}

fn simulation<S: Scheme<V = DVec2>>(ps: Vec<Particle<DVec2>>, params: Params) -> Simulation<S> {
    let halo = SerialHalo::new(params.boundaries::<DVec2>());
    Simulation::<S>::new(ps, params, Globals::default(), Box::new(halo)).unwrap()
}

/// 100 steps of the perturbed box (t = 0.17, three sound crossings of the y mode's wavelength).
///
/// (a) every particle ends with h ρ^{1/2} = HFAC m^{1/2} to 1e-15 relative (measured: 2.2e-16,
/// one ulp: h is set from ρ after every half update of ρ), while h itself spans 4.7 % (bound:
/// more than 3 %) and differs from the start's by up to 5.8 % (bound: more than 1 %), so h did
/// follow an evolving density.
///
/// (b) the total momentum moves by 1.9e-17 of Σ m|v| (bound 1e-12). That needs each particle's
/// own Ω with its own kernel: the original's b term P_b/(Ω_a ρ_b²) leaves each pair's force
/// unbalanced by m_a m_b (1/Ω_a − 1/Ω_b)[P_a/ρ_a² ∇W(h_a) + P_b/ρ_b² ∇W(h_b)]. By hand: Ω spans
/// 0.85–1.08 over this box, so a pair with Ω_a = 0.95 and Ω_b = 1.05 has 1/Ω_a − 1/Ω_b = 0.10,
/// a tenth of its pressure force unbalanced, with nothing to cancel it in a box without
/// symmetry; the unit test `pair_forces_balance` of `sph::grad_h` shows both forms on one pair.
#[test]
fn h_follows_the_density_and_momentum_is_conserved() {
    let (ps, params) = case();
    let scale: f64 = ps.iter().map(|p| p.mass * p.v.length()).sum();
    let m0 = momentum(&ps);
    let mut sim = simulation::<VarH>(ps, params);
    let h0: Vec<f64> = sim.data.locals().iter().map(|p| p.h).collect();
    let tags0: Vec<u64> = sim.data.locals().iter().map(|p| p.tag).collect();
    for _ in 0..100 {
        sim.step(&mut NoHooks).unwrap();
    }
    let ps = sim.data.locals();
    let mut worst: f64 = 0.0;
    for p in ps {
        let want = HFAC * p.mass.sqrt();
        worst = worst.max((p.h * p.dens.sqrt() / want - 1.0).abs());
    }
    let (hmin, hmax) = ps
        .iter()
        .fold((f64::MAX, 0.0_f64), |(a, b), p| (a.min(p.h), b.max(p.h)));
    let changed = ps
        .iter()
        .map(|p| {
            let k = tags0.iter().position(|&t| t == p.tag).unwrap();
            (p.h / h0[k] - 1.0).abs()
        })
        .fold(0.0, f64::max);
    let drift = (momentum(ps) - m0).length() / scale;
    let (omin, omax) = ps.iter().fold((f64::MAX, 0.0_f64), |(a, b), p| {
        (a.min(p.omega), b.max(p.omega))
    });
    eprintln!(
        "h rho^(1/2) off by {worst:.2e}; h spans {:.3} %, changed by up to {:.3} %; Ω in \
         [{omin:.4}, {omax:.4}]; momentum drift {drift:.2e} at t = {:.4}",
        100.0 * (hmax / hmin - 1.0),
        100.0 * changed,
        sim.globals().time
    );
    assert!(worst < 1e-15, "h ρ^(1/2) off HFAC m^(1/2) by {worst:e}");
    assert!(hmax / hmin - 1.0 > 0.03, "h spans only {hmin}..{hmax}");
    assert!(changed > 0.01, "h changed by only {changed:e}");
    assert!(drift < 1e-12, "relative momentum drift {drift:e}");
}

/// Ω of one particle of a periodic square lattice at rest (spacing 1/20, h = 1.2 PSEP, cubic
/// spline, m = ρ0 PSEP²), after one step, against Ω = 1 + h/(2ρ) Σ_b m ∂W(r_b, h)/∂h summed here
/// over the lattice points within 2h (the particle itself included) with ∂W/∂h a central
/// difference of W in h (step 1e-5 h), independent of the kernel module's ∂W/∂h: Ω − 1 =
/// −8.96e-3 here, and the two agree to 3.8e-9 of it (bound 1e-7; with a step of 1e-4 h the
/// difference's truncation makes it 3.7e-7).
#[test]
fn omega_on_a_lattice_by_hand() {
    let n = 20;
    let hfac = 1.2;
    let ps = lattice::<DVec2>(n, hfac, |_| DVec2::ZERO, |_| DVec2::ZERO);
    let mut params = Params::periodic_box(2, n, hfac);
    params.shifting = 0.0;
    let mut sim = simulation::<CubicVarH>(ps, params);
    sim.step(&mut NoHooks).unwrap();
    let p = sim.data.locals()[0];
    let psep = 1.0 / n as f64;
    let w = |r: f64, h: f64| <CubicSpline as Normalised<DVec2>>::w(r, h);
    let (h, eps) = (p.h, 1e-5 * p.h);
    let mut sum = 0.0;
    for i in -6_i32..=6 {
        for j in -6_i32..=6 {
            let r = psep * ((i * i + j * j) as f64).sqrt();
            sum += p.mass * (w(r, h + eps) - w(r, h - eps)) / (2.0 * eps);
        }
    }
    let hand = 1.0 + h / (2.0 * p.dens) * sum;
    eprintln!(
        "Ω = {} (hand {hand}), Ω − 1 = {:.4e}",
        p.omega,
        p.omega - 1.0
    );
    assert!(
        (p.omega - hand).abs() < 1e-7 * (hand - 1.0).abs(),
        "Ω = {} against {hand}",
        p.omega
    );
    // the lattice is uniform: every particle has that Ω
    for q in sim.data.locals() {
        assert!(
            (q.omega - p.omega).abs() < 1e-12,
            "{} against {}",
            q.omega,
            p.omega
        );
    }
}

/// A run with VAR_H split in two by a restart (through the driver and a restart file, as
/// `restart.rs` for Taylor–Green) ends bit-identical to the uninterrupted run: h, Ω and every
/// other array.
#[test]
fn restarted_run_is_bit_identical() {
    let dir = fresh_dir("var_h_restart");
    let (ps, mut params) = case();
    params.maxtime = 0.1;
    params.outstep = 10;
    params.restart_every_n_steps = 5;
    let init = base(&dir, "init");
    let setup = SetupArgs {
        name: init.clone(),
        force: false,
    };
    write_initial(&setup, ps, params).unwrap();
    let whole = base(&dir, "whole");
    run::<VarH, _>(&run_args(&init, 0, &whole), |_| NoHooks).unwrap();
    let second = base(&dir, "second");
    run::<VarH, _>(&run_args(&whole, 5, &second), |_| NoHooks).unwrap();

    let a = Vtu::read(&naming::restart_vtu(&whole, 10, 0)).unwrap();
    let b = Vtu::read(&naming::restart_vtu(&second, 10, 0)).unwrap();
    assert_eq!(a.points, b.points, "positions differ");
    assert_eq!(a.point_data.len(), b.point_data.len());
    for (x, y) in a.point_data.iter().zip(&b.point_data) {
        assert_eq!(x, y, "array {} differs", x.name);
    }
    for name in ["h", "omega"] {
        assert!(
            a.point_data.iter().any(|x| x.name == name),
            "no array {name}"
        );
    }
    let c = Vtu::read(&naming::restart_vtu(&whole, 5, 0)).unwrap();
    assert_ne!(a.points, c.points);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// VAR_H with LIQ_DEM.
struct VarHLiqDem;
impl Scheme for VarHLiqDem {
    type V = DVec2;
    type Kernel = Wendland;
    type Viscosity = Morris;
    const ANTICLUMPING: bool = false;
    const VAR_H: bool = true;
    const LIQ_DEM: bool = true;
}

/// A scheme with both VAR_H and LIQ_DEM is refused with one line that names both.
#[test]
fn var_h_with_liq_dem_is_refused() {
    let (ps, params) = case();
    let halo = SerialHalo::new(params.boundaries::<DVec2>());
    let err = Simulation::<VarHLiqDem>::new(ps, params, Globals::default(), Box::new(halo))
        .err()
        .expect("VAR_H with LIQ_DEM must be refused")
        .to_string();
    assert!(
        err.contains("VAR_H") && err.contains("LIQ_DEM") && !err.contains('\n'),
        "{err}"
    );
}

/// The neighbours of every particle of a lattice whose h then grows by 30 % without a particle
/// moving (more than the Verlet skin, 0.2·support·h, covers): with variable h the refresh
/// rebuilds and finds every particle within support·max(h_a, h_b), counted by brute force; with
/// constant h it keeps the lists and misses some (the reason for the criterion).
#[test]
fn lists_are_rebuilt_when_h_grows() {
    for variable in [true, false] {
        let n = 12;
        let ps = lattice::<DVec2>(n, 1.3, |_| DVec2::ZERO, |_| DVec2::ZERO);
        let params = Params::periodic_box(2, n, 1.3);
        let halo = SerialHalo::new(params.boundaries::<DVec2>());
        let support = <Wendland as sphdem_core::kernel::KernelShape>::SUPPORT;
        let mut data = ParticleData::new(ps, support, Box::new(halo), Globals::default());
        data.set_variable_h(variable);
        data.rebuild().unwrap();
        let before = data.rebuilds();
        for p in data.locals_mut() {
            p.h *= 1.3;
        }
        data.refresh().unwrap();
        let found: usize = (0..data.locals().len())
            .map(|i| data.neighbours(i).count())
            .sum();
        // brute force over the periodic images: every other particle within support·1.3·h
        let locals = data.locals();
        let reach = support * locals[0].h;
        let mut expected = 0;
        for a in locals {
            for b in locals {
                for sx in [-1.0, 0.0, 1.0] {
                    for sy in [-1.0, 0.0, 1.0] {
                        let d = a.position() - b.position() - DVec2::new(sx, sy);
                        expected += usize::from(a.tag != b.tag || (sx, sy) != (0.0, 0.0))
                            * usize::from(d.length() < reach);
                    }
                }
            }
        }
        if variable {
            assert_eq!(data.rebuilds(), before + 1, "no rebuild after h grew");
            assert_eq!(found, expected, "neighbours after h grew");
        } else {
            assert_eq!(data.rebuilds(), before);
            assert!(found < expected, "{found} of {expected}");
        }
    }
}
