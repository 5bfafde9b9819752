use glam::DVec2;
use sphdem_core::prelude::*;
use sphdem_core::diagnostics::summarise;
use taylor_green::*;
use taylor_green::custom_constants::PI;

fn run(shear: bool, re: f64, cfl: f64) {
    let case = Case { nx: 50, re, cfl, ..Default::default() };
    let mut ps = initial_particles(&case);
    if shear {
    for p in ps.iter_mut() { p.v = DVec2::new((2.0*PI*p.r.y).sin(), 0.0); p.vhat = p.v; p.v0 = p.v; }
    }
    let params = params(&case);
    let halo = SerialHalo::new(params.boundaries::<DVec2>());
    let mut sim = Simulation::<TaylorGreen>::new(ps, params, Globals::default(), Box::new(halo)).unwrap();
    let ke0 = summarise(&sim.data).kinetic_energy;
    let rate = if shear {4.0} else {8.0};
    for i in 0..400 { sim.step(&mut NoHooks).unwrap();
      if i % 40 == 0 { let s = summarise(&sim.data); let t = sim.globals().time;
        println!("t {t:.4} ke ratio {:.5} dens {:.3} {:.3}", s.kinetic_energy/ke0/(-2.0*rate*PI*PI*(1.0/re)*t).exp(), s.dens_min, s.dens_max); }
    }
}
#[test]
fn shear() { run(true, 100.0, 0.6); }
#[test]
fn tg() { run(false, 100.0, 0.6); }
#[test]
fn tg_inviscid() { run(false, 1e8, 0.6); }
#[test]
fn tg_smalldt() { run(false, 100.0, 0.1); }
