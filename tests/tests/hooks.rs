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

/// A Taylor–Green run of `case` on one process.
fn taylor_green_sim(case: &Case) -> Simulation<TaylorGreen> {
    let params = taylor_green::params(case);
    let halo = SerialHalo::new(params.boundaries::<DVec2>());
    let particles = taylor_green::initial_particles(case);
    Simulation::<TaylorGreen>::new(particles, params, Globals::default(), Box::new(halo)).unwrap()
}

/// Hooks that do nothing but do not say so: the step keeps the kick, the second half drift and
/// the blow-up check in passes of their own.
struct Unfused;
impl CustomSim<DVec2> for Unfused {}

#[test]
fn hooks_that_say_they_do_nothing_fuse_passes_and_change_no_bit() {
    const { assert!(!<NoHooks as CustomSim<DVec2>>::BEFORE_END) };
    const { assert!(!<NoHooks as CustomSim<DVec2>>::AFTER_END) };
    let case = Case {
        nx: 16,
        ..Default::default()
    };
    let (mut fused, mut unfused) = (taylor_green_sim(&case), taylor_green_sim(&case));
    for _ in 0..40 {
        fused.step(&mut NoHooks).unwrap();
        unfused.step(&mut Unfused).unwrap();
    }
    assert_eq!(
        fused.globals().time.to_bits(),
        unfused.globals().time.to_bits()
    );
    assert!(fused.globals().time > 0.0);
    let bits = |s: &Simulation<TaylorGreen>| -> Vec<[u64; 5]> {
        let b = |v: DVec2| v.x.to_bits() ^ v.y.to_bits().rotate_left(1);
        let each = |p: &Particle<DVec2>| [b(p.r), b(p.v), b(p.vhat), b(p.f), p.dens.to_bits()];
        s.data.locals().iter().map(each).collect()
    };
    assert_eq!(bits(&fused), bits(&unfused));
    assert_eq!(fused.data.locals(), unfused.data.locals());
}

/// Makes particle tag 42's density NaN after the forces of step 5 (so the positions stay
/// finite and only the end's check can find it); `FUSED` says the hooks before and after the
/// end do nothing.
struct PoisonDensity<const FUSED: bool>;
impl<const FUSED: bool> CustomSim<DVec2> for PoisonDensity<FUSED> {
    const BEFORE_END: bool = !FUSED;
    const AFTER_END: bool = !FUSED;
    fn after_forces(&mut self, data: &mut ParticleData<DVec2>) {
        if data.globals.step == 5 {
            data.traverse(
                |p: &mut Particle<DVec2>, _| p.dens = f64::NAN,
                |p| p.tag == 42,
            );
        }
    }
}

#[test]
fn a_state_made_non_finite_is_found_in_its_step_by_the_end_pass_as_by_the_check_after_it() {
    let case = Case {
        nx: 16,
        ..Default::default()
    };
    let stop =
        |mut sim: Simulation<TaylorGreen>,
         step: &mut dyn FnMut(&mut Simulation<TaylorGreen>) -> Result<(), SimError>| {
            (0..10)
                .find_map(|_| step(&mut sim).err())
                .map(|e| e.to_string())
        };
    let fused = stop(taylor_green_sim(&case), &mut |s| {
        s.step(&mut PoisonDensity::<true>)
    });
    let unfused = stop(taylor_green_sim(&case), &mut |s| {
        s.step(&mut PoisonDensity::<false>)
    });
    let fused = fused.expect("the fused run stops");
    // the sixth step (the globals count five steps done while it runs)
    assert!(fused.contains("blew up at step 6,"), "{fused}");
    assert_eq!(Some(fused), unfused);
}

/// Poiseuille's hooks (a body force before the forces) with the flags left at their defaults.
struct UnfusedChannel(poiseuille::Hooks);
impl CustomSim<DVec2> for UnfusedChannel {
    fn before_middle(&mut self, data: &mut ParticleData<DVec2>) {
        self.0.before_middle(data);
    }
}

#[test]
fn the_fused_step_is_the_unfused_one_between_no_slip_walls_too() {
    let case = poiseuille::Case::default();
    let sim = || {
        let params = poiseuille::params(&case);
        let halo = SerialHalo::new(params.boundaries::<DVec2>());
        let particles = poiseuille::initial_particles(&case);
        Simulation::<poiseuille::Channel>::new(
            particles,
            params,
            Globals::default(),
            Box::new(halo),
        )
        .unwrap()
    };
    let (mut fused, mut unfused) = (sim(), sim());
    let params = poiseuille::params(&case);
    let (mut hooks, mut plain) = (
        poiseuille::Hooks::new(&params),
        UnfusedChannel(poiseuille::Hooks::new(&params)),
    );
    for _ in 0..40 {
        fused.step(&mut hooks).unwrap();
        unfused.step(&mut plain).unwrap();
    }
    assert!(fused.data.locals().iter().any(|p| p.v.x != 0.0));
    assert_eq!(
        fused.globals().time.to_bits(),
        unfused.globals().time.to_bits()
    );
    assert_eq!(fused.data.locals(), unfused.data.locals());
}
