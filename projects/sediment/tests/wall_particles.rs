//! A grain settling in water onto a plate of the fluid's own wall particles (seed section 6.1:
//! "normally the dem particles collide with any boundary particle boundaries"): the coupling
//! gives the grains the surface of the fluid's sphBoundary particles, owned and ghosts, so the
//! grain lands and rests on the plate's surface, half a spacing above its top layer, as on the
//! plane there; with `LIQ_DEM_CUSTOM_WALL_CONTACTS` (WALL_PARTICLE_CONTACTS off) it sinks into
//! the plate. And a fluid with wall particles but no `wall_spacing` is refused in one line.

use glam::DVec3;
use sediment::custom_constants::{DEM_DENS, DEM_RADIUS, GRAVITY};
use sediment::{coupling, dem_params, Column, FluidName, Grain, Scene};
use sphdem_core::coupling::drag::DiFelice;
use sphdem_core::coupling::stage::Coupling;
use sphdem_core::dem::contact::Linear;
use sphdem_core::dem::particle::DemParticle;
use sphdem_core::dem::scheme::DemScheme;
use sphdem_core::dem::simulation::DemSimulation;
use sphdem_core::dem::wall::Wall;
use sphdem_core::error::SimError;
use sphdem_core::globals::Globals;
use sphdem_core::halo::SerialHalo;
use sphdem_core::params::Params;
use sphdem_core::particle::Kind;
use sphdem_core::prelude::{Particle, Simulation};

/// `LIQ_DEM_CUSTOM_WALL_CONTACTS`: the grain does not collide with wall particles.
struct Custom;
impl DemScheme for Custom {
    type Law = Linear;
    const COUPLED: bool = true;
    const WALL_PARTICLE_CONTACTS: bool = false;
}

const L: f64 = 4e-3;
const N: usize = 8;
const DX: f64 = L / N as f64;
/// The plate: the lattice's three lowest layers, its top surface at z = 3 DX.
const TOP: f64 = 3.0 * DX;

/// The coupling of the scene with the grains' scheme `G`.
type Coupled<G> = Coupling<Scene<G, DiFelice>>;

/// A periodic cube of water on an 8³ lattice whose `layers` lowest layers are wall particles,
/// and a grain 0.3 mm above the plate, released at once; `spacing` is the coupling's
/// `wall_spacing`, `walls` the grains' declared walls.
fn scene<G: DemScheme<Law = Linear>>(
    spacing: Option<f64>,
    walls: Vec<Wall>,
    layers: usize,
) -> (Simulation<Column>, Result<Coupled<G>, SimError>) {
    let mut params = Params::periodic_box(3, N, 1.5);
    params.rmax = [L; 3];
    params.psep = DX;
    params.spsound = sediment::sound_speed();
    params.prb = sphdem_core::sph::eos::prb_for_sound_speed(params.spsound, 1000.0, 1000.0, 7.0);
    params.viscosity = 8.9e-7;
    params.maxtime = 1.0;
    let fluid: Vec<_> = (0..N * N * N)
        .map(|k| {
            let r = DVec3::new((k % N) as f64, ((k / N) % N) as f64, (k / (N * N)) as f64);
            let m = 1000.0 * DX * DX * DX;
            let p = Particle::sph(
                k as u64 + 1,
                (r + 0.5) * DX,
                DVec3::ZERO,
                1000.0,
                m,
                1.5 * DX,
            );
            let iam = if r.z < layers as f64 {
                Kind::SphBoundary
            } else {
                Kind::Sph
            };
            Particle { iam, ..p }
        })
        .collect();
    let grain = DemParticle::sphere(
        1,
        DVec3::new(0.37 * L, 0.52 * L, TOP + 0.3e-3),
        DVec3::ZERO,
        DEM_RADIUS,
        DEM_DENS,
    );
    let halo = Box::new(SerialHalo::new(params.boundaries()));
    let mut sim =
        Simulation::<Column>::new(fluid, params.clone(), Globals::default(), halo).unwrap();
    let halo = Box::new(SerialHalo::new(params.boundaries()));
    let dem = DemSimulation::<G>::new(
        vec![grain],
        params.clone(),
        dem_params(FluidName::Water),
        walls,
        Globals::default(),
        halo,
    )
    .unwrap();
    let mut setup = coupling::<Scene<G, DiFelice>>(&params);
    setup.constants.wall_spacing = spacing;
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

/// Step the scene for 0.1 s: the grain's height at each step.
fn settle<G: DemScheme<Law = Linear>>(walls: Vec<Wall>) -> Vec<f64> {
    let (mut sim, c) = scene::<G>(Some(DX), walls, 3);
    let mut c = c.unwrap();
    let mut heights = Vec::new();
    while sim.data.globals.time < 0.1 {
        c.step(&mut sim).unwrap();
        heights.push(c.dem.data.locals()[0].r.z);
    }
    heights
}

/// On the wall particles the grain lands and rests as on the plane z = TOP, through a fluid
/// still sloshing from its start (which holds the grain 0.05 R off its rest height at 0.1 s):
/// its height at every step the plane's to 1e-9 R (measured 4.8e-14 R over 3 523 steps).
#[test]
fn a_grain_settles_onto_the_fluids_wall_particles_as_onto_their_plane() {
    let on_particles = settle::<Grain>(vec![]);
    let on_plane = settle::<Custom>(vec![Wall::plane(DVec3::new(0.0, 0.0, TOP), DVec3::Z)]);
    // at rest on the surface: the overlap of its buoyant weight, (ρ_p − ρ_f)/ρ_p m g/k
    let p = dem_params(FluidName::Water);
    let m = DEM_DENS * 4.0 / 3.0 * std::f64::consts::PI * DEM_RADIUS.powi(3);
    let rest = (DEM_DENS - 1000.0) / DEM_DENS * m * GRAVITY.length() / p.law.k;
    let last = *on_particles.last().unwrap();
    let apart = on_particles
        .iter()
        .zip(&on_plane)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!(
        "{} steps; at the end {:.4} R from its rest height on the plate (rest overlap {:.3} R); \
         {:.1e} R from the run on the plane",
        on_particles.len(),
        (last - (TOP + DEM_RADIUS - rest)) / DEM_RADIUS,
        rest / DEM_RADIUS,
        apart / DEM_RADIUS
    );
    assert_eq!(on_particles.len(), on_plane.len());
    assert!(apart < 1e-9 * DEM_RADIUS, "{apart}");
    assert!(
        (last - (TOP + DEM_RADIUS - rest)).abs() < 0.1 * DEM_RADIUS,
        "{last}"
    );
}

#[test]
fn with_custom_wall_contacts_the_grain_sinks_into_the_plate() {
    let last = *settle::<Custom>(vec![]).last().unwrap();
    assert!(last < TOP - 2.0 * DEM_RADIUS, "{last}");
}

/// The error of a coupling that must be refused.
fn refusal<G: DemScheme<Law = Linear>>(c: Result<Coupled<G>, SimError>) -> String {
    match c {
        Err(e) => e.to_string(),
        Ok(_) => panic!("accepted"),
    }
}

#[test]
fn wall_particles_without_their_spacing_are_refused() {
    let msg = refusal(scene::<Grain>(None, vec![], 3).1);
    assert!(
        msg.contains("192 wall particles") && msg.contains("wall_spacing"),
        "{msg}"
    );
    assert!(!msg.contains('\n'));
    // the custom contacts need none
    assert!(scene::<Custom>(None, vec![], 3).1.is_ok());
}

#[test]
fn a_single_layer_of_wall_particles_is_refused() {
    // one layer across the periodic box: no particle has a free side, the grain would fall
    // through
    let msg = refusal(scene::<Grain>(Some(DX), vec![], 1).1);
    assert!(
        msg.contains("none of the 64 wall particles") && msg.contains("two layers"),
        "{msg}"
    );
    assert!(!msg.contains('\n'));
}
