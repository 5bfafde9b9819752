//! The user hooks inside a real run: output filters change the files only, and a blow-up stops
//! the run with its step, time and particle tag while the last good restart stays on disk.

mod common;

use common::*;
use glam::DVec2;
use sphdem_core::prelude::*;
use sphdem_io::naming;
use sphdem_io::restart::read_restart;
use sphdem_io::vtk::Vtu;
use sphdem_mpi::driver::run;
use taylor_green::{Case, Hooks, TaylorGreen};

/// Outputs show positions shifted by (10, 0) and velocities doubled; the state is untouched.
struct Filters(Hooks);
impl CustomSim<DVec2> for Filters {
    fn r_filter(&self, r: DVec2) -> DVec2 {
        r + DVec2::new(10.0, 0.0)
    }
    fn v_filter(&self, v: DVec2, _r: DVec2) -> DVec2 {
        v * 2.0
    }
}
impl CustomOutput<DVec2> for Filters {
    fn calc_output(&mut self, data: &mut ParticleData<DVec2>) {
        self.0.calc_output(data);
    }
}

#[test]
fn filters_apply_to_outputs_only() {
    let dir = fresh_dir("filters");
    let case = Case {
        nx: 10,
        maxtime: 0.02,
        outstep: 2,
        ..Default::default()
    };
    let init = base(&dir, "tg");
    setup(&init, &case).unwrap();
    let (plain, filtered) = (base(&dir, "plain"), base(&dir, "filtered"));
    run::<TaylorGreen, _>(&run_args(&init, 0, &plain), Hooks::new).unwrap();
    run::<TaylorGreen, _>(&run_args(&init, 0, &filtered), |p| Filters(Hooks::new(p))).unwrap();
    let a = Vtu::read(&naming::output_vtu(&plain, 2, 0)).unwrap();
    let b = Vtu::read(&naming::output_vtu(&filtered, 2, 0)).unwrap();
    let pa = a.points.as_ref().unwrap().values.to_f64();
    let pb = b.points.as_ref().unwrap().values.to_f64();
    for (x, y) in pa.chunks(3).zip(pb.chunks(3)) {
        assert!((y[0] - x[0] - 10.0).abs() < 1e-4 && y[1] == x[1]);
    }
    let (va, vb) = (a.point_array("v").unwrap(), b.point_array("v").unwrap());
    for (x, y) in va.values.to_f64().iter().zip(vb.values.to_f64()) {
        assert_eq!(y, 2.0 * x);
    }
    // the simulation itself did not see the filters
    let ra = read_restart::<DVec2, Particle<DVec2>>(&naming::restart_vtu(&plain, 2, 0)).unwrap();
    let rb = read_restart::<DVec2, Particle<DVec2>>(&naming::restart_vtu(&filtered, 2, 0)).unwrap();
    assert_eq!(ra.particles, rb.particles);
}

/// Poisons particle tag 42 once t > 0.015.
struct Poison;
impl CustomSim<DVec2> for Poison {
    fn after_end(&mut self, data: &mut ParticleData<DVec2>) {
        if data.globals.time > 0.015 {
            data.traverse(
                |p: &mut Particle<DVec2>, _| p.v.x = f64::NAN,
                |p| p.tag == 42,
            );
        }
    }
}
impl CustomOutput<DVec2> for Poison {}

#[test]
fn blow_up_names_step_time_and_tag_and_keeps_the_last_restart() {
    let dir = fresh_dir("blowup");
    let case = Case {
        nx: 10,
        maxtime: 0.03,
        outstep: 3,
        ..Default::default()
    };
    let mut params = taylor_green::params(&case);
    params.restart_every_n_steps = 1;
    let init = base(&dir, "tg");
    sphdem_mpi::driver::write_initial(
        &sphdem_mpi::driver::SetupArgs {
            name: init.clone(),
            force: false,
        },
        taylor_green::initial_particles(&case),
        params,
    )
    .unwrap();
    let out = base(&dir, "out");
    let msg = run::<TaylorGreen, _>(&run_args(&init, 0, &out), |_| Poison)
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("blew up at step") && msg.contains("particle tag 42"),
        "{msg}"
    );
    let time: f64 = msg
        .split("time ")
        .nth(1)
        .unwrap()
        .split(':')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(time > 0.015 && time < 0.02, "{msg}");
    // the restart of output 1, written before the blow-up, is intact and readable
    let r = read_restart::<DVec2, Particle<DVec2>>(&naming::restart_vtu(&out, 1, 0)).unwrap();
    assert!(r.particles.iter().all(|p| p.v.x.is_finite()));
    assert!(r.globals.time >= 0.01 && r.globals.time < time);
    assert!(!naming::restart_vtu(&out, 2, 0).exists());
}
