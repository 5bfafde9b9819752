//! Momentum of fluid and grains together in a fully periodic box: the coupling forces and their
//! reaction cancel, so the total changes only by the gravity impulse (to 1e-10 of the grains'
//! own momentum, the quantity the coupling exchanges); and the porosity stays in [floor, 1].

use glam::DVec3;
use sediment::custom_constants::{DEM_DENS, DEM_RADIUS, GRAVITY};
use sediment::{coupling, dem_params, Column, FluidName, Grain, SedimentWith};
use sphdem_core::coupling::constants::CouplingConstants;
use sphdem_core::coupling::drag::DiFelice;
use sphdem_core::coupling::stage::Coupling;
use sphdem_core::dem::particle::DemParticle;
use sphdem_core::dem::simulation::DemSimulation;
use sphdem_core::error::SimError;
use sphdem_core::globals::Globals;
use sphdem_core::halo::SerialHalo;
use sphdem_core::params::Params;
use sphdem_core::prelude::{Particle, Simulation};
use sphdem_core::random::unit_deviate;

type Scene = SedimentWith<DiFelice, false>;

/// A periodic cube of side 4 mm with water on an 8³ lattice at rest and 20 grains at random
/// (none overlapping) moving at up to 2 cm/s.
fn scene() -> (Simulation<Column>, Coupling<Scene>) {
    let (sim, c) = scene_with(|_| {});
    (sim, c.unwrap())
}

/// The scene with its coupling constants changed by `change`, and the coupling's verdict.
fn scene_with(
    change: impl FnOnce(&mut CouplingConstants),
) -> (Simulation<Column>, Result<Coupling<Scene>, SimError>) {
    let (l, n) = (4e-3, 8usize);
    let dx = l / n as f64;
    let mut params = Params::periodic_box(3, n, 1.5);
    params.rmax = [l; 3];
    params.psep = dx;
    params.spsound = sediment::sound_speed();
    params.prb = sphdem_core::sph::eos::prb_for_sound_speed(params.spsound, 1000.0, 1000.0, 7.0);
    params.viscosity = 8.9e-7;
    params.maxtime = 1.0;
    let fluid: Vec<_> = (0..n * n * n)
        .map(|k| {
            let r = DVec3::new((k % n) as f64, ((k / n) % n) as f64, (k / (n * n)) as f64);
            let m = 1000.0 * dx * dx * dx;
            Particle::sph(
                k as u64 + 1,
                (r + 0.5) * dx,
                DVec3::ZERO,
                1000.0,
                m,
                1.5 * dx,
            )
        })
        .collect();
    let grains: Vec<_> = (0..20u64)
        .map(|j| {
            let k = 100 + 6 * j;
            let u = |i: u64| unit_deviate(k + i);
            let r = DVec3::new(u(0), u(1), u(2)) * 0.45 * l + DVec3::splat(0.5 * l);
            let v = DVec3::new(u(3), u(4), u(5)) * 0.02;
            DemParticle::sphere(j + 1, r, v, DEM_RADIUS, DEM_DENS)
        })
        .collect();
    let halo = Box::new(SerialHalo::new(params.boundaries()));
    let mut sim =
        Simulation::<Column>::new(fluid, params.clone(), Globals::default(), halo).unwrap();
    let halo = Box::new(SerialHalo::new(params.boundaries()));
    let dem = DemSimulation::<Grain>::new(
        grains,
        params.clone(),
        dem_params(FluidName::Water),
        Vec::new(),
        Globals::default(),
        halo,
    )
    .unwrap();
    let mut setup = coupling::<Scene>(&params);
    change(&mut setup.constants);
    let c = Coupling::new(
        &mut sim.data,
        dem,
        setup.constants,
        setup.drag,
        0.0,
        setup.hooks,
    );
    (sim, c)
}

fn grain_momentum(c: &Coupling<Scene>) -> DVec3 {
    c.dem.data.locals().iter().map(|g| g.v * g.mass).sum()
}

fn momentum(sim: &Simulation<Column>, c: &Coupling<Scene>) -> (DVec3, f64) {
    let fluid: DVec3 = sim.data.locals().iter().map(|p| p.v * p.mass).sum();
    let grains = grain_momentum(c);
    let mass = sim.data.locals().iter().map(|p| p.mass).sum::<f64>()
        + c.dem.data.locals().iter().map(|g| g.mass).sum::<f64>();
    (fluid + grains, mass)
}

#[test]
fn fluid_and_grains_conserve_momentum_but_for_gravity() {
    let (mut sim, mut c) = scene();
    let (p0, mass) = momentum(&sim, &c);
    let grains0: f64 = c
        .dem
        .data
        .locals()
        .iter()
        .map(|g| g.mass * g.v.length())
        .sum();
    let grain_mass: f64 = c.dem.data.locals().iter().map(|g| g.mass).sum();
    let mut exchanged = 0.0;
    for _ in 0..100 {
        let (t0, before) = (sim.globals().time, grain_momentum(&c));
        c.step(&mut sim).unwrap();
        let span = sim.globals().time - t0;
        // what the fluid gave the grains in this step
        exchanged += (grain_momentum(&c) - before - GRAVITY * (grain_mass * span)).length();
        let eps: Vec<f64> = sim.data.locals().iter().map(|p| p.porosity).collect();
        assert!(eps.iter().all(|&e| (0.37..=1.0).contains(&e)), "{eps:?}");
        assert!(
            eps.iter().any(|&e| e < 1.0),
            "the grains show in the porosity"
        );
    }
    let t = sim.globals().time;
    let (p, _) = momentum(&sim, &c);
    let expected = p0 + GRAVITY * (mass * t);
    let error = (p - expected).length();
    assert!(
        exchanged > 0.1 * grains0,
        "the grains gave momentum to the fluid: {exchanged:e}"
    );
    assert!(
        error < 1e-10 * grains0,
        "momentum off by {error:e} after {t} s (grains' momentum {grains0:e})"
    );
    assert_eq!(c.dem.data.locals().len(), 20);
}

#[test]
fn bad_coupling_constants_are_one_line_each() {
    let refused = |change: fn(&mut CouplingConstants)| {
        let message = scene_with(change).1.err().expect("refused").to_string();
        assert!(!message.contains('\n'), "{message}");
        message
    };
    let radius = refused(|c| c.radius = 5e-5);
    assert!(
        radius.contains("LIQ_DEM_COUPLING_RADIUS = 5.0000e-5"),
        "{radius}"
    );
    let floor = refused(|c| c.floor = 1.5);
    assert!(floor.contains("porosity floor 1.5"), "{floor}");
    // glycerol's τ_p/5 = 31 µs is below the water scene's DEM step of 51 µs
    let dt = refused(|c| c.fluid.viscosity = 8.9e-3);
    assert!(
        dt.contains("above the coupling limit τ_p/5 = 3.1211e-5 s"),
        "{dt}"
    );
}
