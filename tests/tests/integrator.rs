//! Integrator rules of original-behaviour.md section 2.6: SPH-boundary particles drift with their
//! prescribed v̂ and are never kicked; TIME_OVERIDE and NSTEP_OVERIDE replace the restart's time
//! and step; DAMPTIME damps velocities.

mod common;

use common::*;
use glam::DVec2;
use sphdem_core::prelude::*;
use sphdem_io::naming;
use sphdem_io::restart::read_restart;
use sphdem_mpi::driver::run;
use taylor_green::{Case, Hooks, TaylorGreen};

#[test]
fn sph_boundary_particles_drift_with_their_prescribed_velocity() {
    let case = Case {
        nx: 12,
        ..Default::default()
    };
    let mut ps = taylor_green::initial_particles(&case);
    let wall = DVec2::new(0.3, -0.1);
    for p in ps.iter_mut().filter(|p| p.tag % 7 == 0) {
        p.iam = Kind::SphBoundary;
        p.v = wall;
        p.vhat = wall;
    }
    let start: Vec<DVec2> = ps.iter().map(|p| p.r).collect();
    let params = taylor_green::params(&case);
    let halo = SerialHalo::new(params.boundaries::<DVec2>());
    let mut sim =
        Simulation::<TaylorGreen>::new(ps, params, Globals::default(), Box::new(halo)).unwrap();
    for _ in 0..30 {
        sim.step(&mut NoHooks).unwrap();
    }
    let t = sim.globals().time;
    let mut checked = 0;
    for p in sim
        .data
        .locals()
        .iter()
        .filter(|p| p.iam == Kind::SphBoundary)
    {
        assert_eq!(p.v, wall, "a boundary particle was kicked");
        let mut moved = p.r - start[p.tag as usize - 1];
        moved -= moved.round(); // periodic box of side 1
        assert!(
            (moved - wall * t).length() < 1e-12,
            "{moved} vs {}",
            wall * t
        );
        assert!(p.dens != 1000.0, "its density evolves by continuity");
        checked += 1;
    }
    assert_eq!(checked, 144 / 7);
}

/// The Taylor–Green scheme with TIME_OVERIDE = 5 and NSTEP_OVERIDE = 1000.
struct Overridden;
impl Scheme for Overridden {
    type V = DVec2;
    type Kernel = <TaylorGreen as Scheme>::Kernel;
    type Viscosity = <TaylorGreen as Scheme>::Viscosity;
    const ANTICLUMPING: bool = false;
    const TIME_OVERIDE: Option<f64> = Some(5.0);
    const NSTEP_OVERIDE: Option<u64> = Some(1000);
}

#[test]
fn time_and_step_overrides_replace_the_restart_values() {
    let dir = fresh_dir("overide");
    let case = Case {
        nx: 8,
        maxtime: 5.02,
        outstep: 251,
        ..Default::default()
    };
    let init = base(&dir, "tg");
    setup(&init, &case).unwrap();
    let out = base(&dir, "out");
    let report = run::<Overridden, _>(&run_args(&init, 0, &out), Hooks::new).unwrap();
    assert!(
        report.time >= 5.02 - 1e-9 && report.time < 5.05,
        "{}",
        report.time
    );
    let first =
        read_restart::<DVec2, Particle<DVec2>>(&naming::restart_vtu(&out, report.last_output, 0))
            .unwrap();
    assert!(first.globals.step > 1000);
}

#[test]
fn damping_removes_kinetic_energy_before_damptime() {
    let case = Case {
        nx: 12,
        ..Default::default()
    };
    let ke = |damptime: f64| {
        let mut params = taylor_green::params(&case);
        params.damptime = damptime;
        let halo = SerialHalo::new(params.boundaries::<DVec2>());
        let mut sim = Simulation::<TaylorGreen>::new(
            taylor_green::initial_particles(&case),
            params,
            Globals::default(),
            Box::new(halo),
        )
        .unwrap();
        for _ in 0..20 {
            sim.step(&mut NoHooks).unwrap();
        }
        sphdem_core::diagnostics::summarise(&sim.data).kinetic_energy
    };
    let (free, damped) = (ke(0.0), ke(10.0));
    // 20 kicks with v ×= 0.98: (0.98²)^20 ≈ 0.45 of the undamped energy
    assert!(
        damped < 0.5 * free && damped > 0.35 * free,
        "{damped} vs {free}"
    );
}
