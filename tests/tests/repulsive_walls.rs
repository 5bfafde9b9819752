//! Repulsive boundary particles (`REPULSIVE_WALLS`, Monaghan & Kajtar 2009): a block of water
//! 0.1 m deep in a 2D box whose floor and sides are lines of boundary particles half a fluid
//! spacing apart (β = 2) settles under gravity without any fluid particle reaching a wall's
//! line, comes to rest, and is carried by the walls' force alone; so does a block on the seed's
//! walls with normals (`boundary::normal_repulsion`), one fluid spacing apart. The forces'
//! smoothness along a wall and round a corner is the two modules' unit tests.

use glam::DVec2;
use sphdem_core::boundary::{
    boundary_box, boundary_particles, wall_particles, BoundaryForce, NormalRepulsion, Repulsion,
};
use sphdem_core::hooks::Gravity;
use sphdem_core::kernel::{Normalised, Wendland};
use sphdem_core::prelude::*;
use sphdem_core::sph::eos::prb_for_sound_speed;
use sphdem_core::sph::viscosity::Monaghan;

const DX: f64 = 0.01;
const H: f64 = 1.3 * DX;
const DEPTH: f64 = 0.1;
const WIDTH: f64 = 0.2;
const G: f64 = 9.81;

/// The floor's push, at K = 1, on a fluid particle one spacing above a line of boundary
/// particles DX/2 apart, each of a quarter of its mass.
fn unit_push() -> f64 {
    let rep = Repulsion { k: 1.0, beta: 2.0 };
    (-100..=100)
        .map(|i| {
            let d = DVec2::new(i as f64 * DX / 2.0, DX);
            let w = <Wendland as Normalised<DVec2>>::w(d.length(), H);
            rep.accel(d, d.length(), w, 1.0, 0.25).y
        })
        .sum()
}

struct Tank;
impl Scheme for Tank {
    type V = DVec2;
    type Kernel = Wendland;
    type Viscosity = Monaghan;
    const ANTICLUMPING: bool = false;
    // K = 1.5e-3 m²/s²: the floor holds the column's weight one spacing away (checked below)
    const REPULSIVE_WALLS: Option<BoundaryForce> = Some(BoundaryForce::MonaghanKajtar(Repulsion {
        k: 1.5e-3,
        beta: 2.0,
    }));
}

/// The same tank with the seed's force along the walls' normals, its boundary particles a fluid
/// spacing apart.
struct SeedTank;
impl Scheme for SeedTank {
    type V = DVec2;
    type Kernel = Wendland;
    type Viscosity = Monaghan;
    const ANTICLUMPING: bool = false;
    const REPULSIVE_WALLS: Option<BoundaryForce> =
        Some(BoundaryForce::Normal(NormalRepulsion { bfac: 1.0 }));
}

/// How the water settled: its closest approach to a wall's line over the run, its largest speed
/// at the end over √(gD), and the walls' push over its weight.
struct Settled {
    closest: f64,
    speed: f64,
    lift: f64,
}

/// A block of water one spacing from the floor and the sides of a box of boundary particles
/// `walls`, under gravity with the start-up damped until t = 0.45 s, run to 0.5 s.
fn settle<S: Scheme<V = DVec2>>(walls: Vec<Particle<DVec2>>) -> Settled {
    let c = 10.0 * (G * DEPTH).sqrt();
    let mut params = Params::periodic_box(2, 20, 1.3);
    params.rmin = [-0.05, -0.05, 0.0];
    params.rmax = [WIDTH + 0.05, 0.2, 0.0];
    params.periodic = [false; 3];
    params.walls = [true, true, true, false, false, false];
    params.psep = DX;
    params.spsound = c;
    params.prb = prb_for_sound_speed(c, 1000.0, 1000.0, 7.0);
    params.viscosity = 1e-3;
    params.shifting = 0.0;
    params.damptime = 0.45;
    params.maxtime = 0.5;
    params.outstep = 50;
    let (nx, ny) = ((WIDTH / DX) as usize - 1, (DEPTH / DX) as usize);
    let mass = 1000.0 * DX * DX;
    let mut particles: Vec<_> = (0..nx * ny)
        .map(|n| {
            let r = DVec2::new((n % nx) as f64 + 1.0, (n / nx) as f64 + 1.0) * DX;
            Particle::sph(n as u64 + 1, r, DVec2::ZERO, 1000.0, mass, H)
        })
        .collect();
    let first = particles.len() as u64 + 1;
    particles.extend(walls.into_iter().enumerate().map(|(k, p)| Particle {
        tag: first + k as u64,
        ..p
    }));
    let halo = SerialHalo::new(params.boundaries::<DVec2>());
    let mut sim =
        Simulation::<S>::new(particles, params, Globals::default(), Box::new(halo)).unwrap();
    let mut hooks = Gravity {
        g: DVec2::new(0.0, -G),
    };
    let mut closest = f64::MAX;
    while sim.globals().time < 0.5 {
        sim.step(&mut hooks).unwrap();
        for p in sim.data.locals().iter().filter(|p| p.iam == Kind::Sph) {
            closest = closest.min(p.r.y).min(p.r.x).min(WIDTH - p.r.x);
        }
    }
    let fluid = || sim.data.locals().iter().filter(|p| p.iam == Kind::Sph);
    let vmax = fluid().map(|p| p.v.length()).fold(0.0, f64::max);
    let lift = fluid().map(|p| p.mass * p.fb.y).sum::<f64>();
    let weight = fluid().map(|p| p.mass * G).sum::<f64>();
    let settled = Settled {
        closest: closest / DX,
        speed: vmax / (G * DEPTH).sqrt(),
        lift: lift / weight,
    };
    eprintln!(
        "closest {:.4} DX, speed {:.3e} √(gD), lift {:.4}",
        settled.closest, settled.speed, settled.lift
    );
    settled
}

/// The asserted bounds: no fluid particle within `gap` spacings of a wall's line, the water at
/// rest (below 5 % of √(gD)) and carried by the walls (to 5 %).
fn assert_settled(s: &Settled, gap: f64) {
    assert!(
        s.closest > gap,
        "a fluid particle came {:.4} spacings from a wall's line",
        s.closest
    );
    assert!(
        s.speed < 0.05,
        "the water still moves at {:.3e} √(gD)",
        s.speed
    );
    assert!(
        (s.lift - 1.0).abs() < 0.05,
        "the walls carry {:.4} of the weight",
        s.lift
    );
}

#[test]
fn water_settles_on_a_repulsive_floor_without_crossing_it() {
    // the strength: K = (g D/DX)/push(K = 1), the column's weight on its bottom row held by the
    // floor one spacing below it
    let k = G * DEPTH / DX / unit_push();
    assert!((k / 1.5e-3 - 1.0).abs() < 0.02, "K should be {k:.4e}");
    let half = 0.5 * DX;
    let floor = (0..=(WIDTH / half) as usize).map(|i| DVec2::new(i as f64 * half, 0.0));
    let sides = (1..=(0.2 / half) as usize).flat_map(|i| {
        [
            DVec2::new(0.0, i as f64 * half),
            DVec2::new(WIDTH, i as f64 * half),
        ]
    });
    let sites: Vec<_> = floor.chain(sides).collect();
    let walls = wall_particles(&sites, DVec2::ZERO, 1000.0, half, H, 0)
        .into_iter()
        .map(|p| Particle {
            iam: Kind::Boundary,
            ..p
        })
        .collect();
    // measured: closest 0.94 DX, 0.036 √(gD), lift 0.9998
    assert_settled(&settle::<Tank>(walls), 0.25);
}

#[test]
fn water_settles_on_the_seeds_normal_force_walls() {
    // with c = 10√(gD) the floor's push 0.01c²·(2/3)/(q·DX) on the bottom row equals the weight
    // it carries, g·D/DX, at q = 2/3: the water rests 2/3 of a spacing above the floor's line
    // (measured: closest 0.678 DX, 0.044 √(gD) 50 ms after the damping, lift 1.0013)
    let sites = boundary_box(
        DVec2::ZERO,
        DVec2::new(WIDTH, 0.2),
        DX,
        &[false, false, false, true],
    )
    .unwrap();
    let walls = boundary_particles(&sites, 1000.0, DX, H, 0);
    assert_settled(&settle::<SeedTank>(walls), 0.5);
}

/// The error of building a [`SeedTank`] with one fluid particle at (0.1, 0.1) of smoothing
/// length `hfac`·DX inside a box of the seed's walls, after `edit` changed the walls.
fn seed_tank_error(hfac: f64, edit: impl FnOnce(&mut [Particle<DVec2>])) -> String {
    let sites = boundary_box(DVec2::ZERO, DVec2::new(WIDTH, 0.2), DX, &[false; 4]).unwrap();
    let h = hfac * DX;
    let mut particles = vec![Particle::sph(
        1,
        DVec2::splat(0.1),
        DVec2::ZERO,
        1000.0,
        0.1,
        h,
    )];
    let mut walls = boundary_particles(&sites, 1000.0, DX, h, 2);
    edit(&mut walls);
    particles.extend(walls);
    let mut params = Params::periodic_box(2, 20, hfac);
    params.rmin = [-0.05, -0.05, 0.0];
    params.rmax = [WIDTH + 0.05, 0.25, 0.0];
    params.periodic = [false; 3];
    params.walls = [true; 6];
    params.psep = DX;
    let halo = SerialHalo::new(params.boundaries::<DVec2>());
    Simulation::<SeedTank>::new(particles, params, Globals::default(), Box::new(halo))
        .err()
        .expect("a scene the seed's force cannot run")
        .to_string()
}

#[test]
fn the_seeds_force_needs_a_kernel_that_reaches_it() {
    // h = PSEP cannot reach 2.24 PSEP
    let err = seed_tank_error(1.0, |_| {});
    assert!(
        err.contains("raise HFAC to at least 1.118") && err.contains("particle 1"),
        "{err}"
    );
}

#[test]
fn the_seeds_force_refuses_walls_without_normals() {
    // as a restart from before normals were stored reads them
    let mut tag = 0;
    let err = seed_tank_error(2.0, |walls| {
        walls[3].normal = DVec2::ZERO;
        tag = walls[3].tag;
    });
    assert!(
        err.contains(&format!("boundary particle {tag} has no unit wall normal"))
            && !err.contains('\n'),
        "{err}"
    );
}
