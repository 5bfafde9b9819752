//! Grains against walls made of particles (seed section 6.1; `dem::particle_walls`): a floor of
//! three layers of wall particles at spacing S = 2R (`boundary::plane_walls`, the surface half a
//! spacing above the outer layer) must act as the plane z = 0 of `dem::wall` — the same
//! restitution and contact time on an impact, no ripple in the normal force of a grain rolling
//! over the particles, the static overlap mg/k at rest; a grain thrown into the corner of a box
//! of wall particles stays inside; `LIQ_DEM_CUSTOM_WALL_CONTACTS` (WALL_PARTICLE_CONTACTS off)
//! lets the grain through; and the tangential spring of the wall contact travels in a restart.

use glam::DVec3;
use sphdem_core::boundary::{box_walls, plane_walls};
use sphdem_core::dem::contact::{Coulomb, Linear, RollingResistance};
use sphdem_core::dem::params::DemParams;
use sphdem_core::dem::particle::{DemParticle, PARTICLE_WALL_TAG};
use sphdem_core::dem::particle_walls::WallParticle;
use sphdem_core::dem::restitution::spring_dashpot;
use sphdem_core::dem::scheme::DemScheme;
use sphdem_core::dem::simulation::DemSimulation;
use sphdem_core::dem::wall::Wall;
use sphdem_core::prelude::*;

/// The default scheme: grains collide with wall particles.
struct Walled;
impl DemScheme for Walled {
    type Law = Linear;
    const FRICTION: bool = true;
}

/// `LIQ_DEM_CUSTOM_WALL_CONTACTS`: they do not.
struct Custom;
impl DemScheme for Custom {
    type Law = Linear;
    const FRICTION: bool = true;
    const WALL_PARTICLE_CONTACTS: bool = false;
}

const R: f64 = 0.5e-3;
const RHO: f64 = 2500.0;
const TC: f64 = 1e-4;
/// The wall spacing: one grain diameter, where a lattice of spheres is bumpiest.
const S: f64 = 1e-3;
const G: f64 = 9.81;

fn mass() -> f64 {
    RHO * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3)
}

/// Linear law with collision time `TC` and restitution `e` against a wall (m* = m), friction μ.
fn params(e: f64, mu: f64, gravity: f64) -> DemParams<Linear> {
    let (k, gamma) = spring_dashpot(TC, e, mass());
    DemParams {
        law: Linear {
            k,
            gamma,
            kt: 2.0 / 7.0 * k,
        },
        friction: Coulomb { mu, gamma_t: 0.0 },
        rolling: RollingResistance { mu_r: 0.0 },
        dt: TC / 50.0,
        gravity: DVec3::new(0.0, 0.0, -gravity),
        v_char: 1.0,
    }
}

fn closed_box() -> Params {
    let mut p = Params::periodic_box(3, 10, 1.3);
    p.rmin = [-0.01; 3];
    p.rmax = [0.01; 3];
    p.periodic = [false; 3];
    p
}

/// The floor: three layers of wall particles under [−6S, 6S]², surface z = 0.
fn floor() -> Vec<WallParticle> {
    let points = plane_walls(
        DVec3::new(-6.0 * S, -6.0 * S, 0.0),
        DVec3::X * 12.0 * S,
        DVec3::Y * 12.0 * S,
        DVec3::Z,
        S,
        3,
    )
    .unwrap();
    WallParticle::at_rest(&points, 1_000_000)
}

/// The walls of a grain: wall particles, or the plane z = 0.
enum Floor {
    Particles(Vec<WallParticle>),
    Plane,
}

fn sim<T: DemScheme<Law = Linear>>(
    grain: DemParticle,
    p: DemParams<Linear>,
    floor: &Floor,
    globals: Globals,
) -> DemSimulation<T> {
    let bounds = closed_box().boundaries::<DVec3>();
    let planes = match floor {
        Floor::Plane => vec![Wall::plane(DVec3::ZERO, DVec3::Z)],
        Floor::Particles(_) => vec![],
    };
    let mut s = DemSimulation::new(
        vec![grain],
        closed_box(),
        p,
        planes,
        globals,
        Box::new(SerialHalo::new(bounds)),
    )
    .unwrap();
    if let Floor::Particles(walls) = floor {
        s.set_wall_particles(walls, S).unwrap();
    }
    s
}

fn grain(r: DVec3, v: DVec3) -> DemParticle {
    DemParticle::sphere(1, r, v, R, RHO)
}

/// Lateral positions over the floor: above a particle, between two, over the hole between four.
const SPOTS: [(f64, f64); 3] = [(0.5 * S, 0.5 * S), (0.0, 0.5 * S), (0.0, 0.0)];

/// Run an impact until the grain has touched the floor z = 0 and left it: (e, t_c), with the
/// contact's start and end interpolated between steps from the overlap R − z.
fn bounce<T: DemScheme<Law = Linear>>(s: &mut DemSimulation<T>, v_in: f64) -> (f64, f64) {
    let overlap = |s: &DemSimulation<T>| R - s.data.locals()[0].r.z;
    let (mut start, mut t_prev, mut d_prev) = (None, s.globals().time, overlap(s));
    for _ in 0..1000 {
        s.step(&mut NoHooks).unwrap();
        let (t, d) = (s.globals().time, overlap(s));
        let crossing = t_prev + (t - t_prev) * d_prev / (d_prev - d);
        if d_prev <= 0.0 && d > 0.0 {
            start = Some(crossing);
        } else if d_prev > 0.0 && d <= 0.0 {
            let e = -s.data.locals()[0].v.z / v_in;
            return (e, crossing - start.unwrap());
        }
        (t_prev, d_prev) = (t, d);
    }
    panic!("the grain did not leave the floor");
}

/// (a) An impact at 0.5 m/s with e = 0.5: restitution within 2 % and contact time within 5 % of
/// the set ones, and the plane's to 1e-9, over a particle, between two and over a hole (measured:
/// e = 0.49927 and t_c/TC − 1 = 5.9e-5 on both; the particle floor and the plane differ by less
/// than 3e-13).
#[test]
fn an_impact_on_a_particle_floor_is_an_impact_on_its_plane() {
    let e = 0.5;
    let v_in = -0.5;
    let start = |x, y| grain(DVec3::new(x, y, R + 2e-5), DVec3::new(0.0, 0.0, v_in));
    let (e_plane, tc_plane) = bounce(
        &mut sim::<Walled>(
            start(0.0, 0.0),
            params(e, 0.3, 0.0),
            &Floor::Plane,
            Globals::default(),
        ),
        v_in,
    );
    let walls = Floor::Particles(floor());
    for (x, y) in SPOTS {
        let mut s = sim::<Walled>(start(x, y), params(e, 0.3, 0.0), &walls, Globals::default());
        let (measured, tc) = bounce(&mut s, v_in);
        println!(
            "at ({x:.1e}, {y:.1e}): e = {measured:.6} (plane {e_plane:.6}), t_c/TC − 1 = {:.2e} \
             (plane {:.2e}), differences {:.1e} and {:.1e}",
            tc / TC - 1.0,
            tc_plane / TC - 1.0,
            (measured - e_plane).abs(),
            (tc / tc_plane - 1.0).abs()
        );
        assert!((measured / e - 1.0).abs() < 0.02, "e {measured}");
        assert!((tc / TC - 1.0).abs() < 0.05, "t_c {tc}");
        assert!((measured - e_plane).abs() < 1e-9, "{measured} vs {e_plane}");
        assert!((tc / tc_plane - 1.0).abs() < 1e-9, "{tc} vs {tc_plane}");
        // the grain comes straight back up: no sideways push from the particles
        let v = s.data.locals()[0].v;
        assert!(v.x.abs() + v.y.abs() < 1e-12 * v.z.abs(), "{v}");
    }
}

/// A grain placed touching the floor at x = −3S, settled at rest under gravity (3 000 steps), then
/// launched along +x at 0.1 m/s: the simulation and the rest overlap mg/k.
fn launched<T: DemScheme<Law = Linear>>(floor: &Floor) -> (DemSimulation<T>, f64) {
    let p = params(0.5, 0.3, G);
    let start = grain(DVec3::new(-3.0 * S, 0.27 * S, R), DVec3::ZERO);
    let mut s = sim::<T>(start, p, floor, Globals::default());
    for _ in 0..3000 {
        s.step(&mut NoHooks).unwrap();
    }
    s.data.locals_mut()[0].v.x = 0.1;
    (s, mass() * G / p.law.k)
}

/// (b) A grain resting on the floor, launched along it at 0.1 m/s with μ = 0.3: it slides, then
/// rolls, over 3.7 spacings. Its normal force must stay its weight to 1e-6 of it as it passes
/// over the particles (measured 5.9e-11, the round-off of δ = R − d), its height the rest height
/// to 1e-9 R (measured 7e-15 R), and its path the one it takes on the plane to 1e-9 R (measured
/// 4e-12 R).
#[test]
fn a_grain_rolling_over_the_particles_feels_no_ripple() {
    let (mut on_particles, rest) = launched::<Walled>(&Floor::Particles(floor()));
    let (mut on_plane, _) = launched::<Walled>(&Floor::Plane);
    let (mut ripple, mut height, mut apart): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for _ in 0..25_000 {
        on_particles.step(&mut NoHooks).unwrap();
        on_plane.step(&mut NoHooks).unwrap();
        let (a, b) = (on_particles.data.locals()[0], on_plane.data.locals()[0]);
        // the normal force per unit mass is the acceleration less gravity
        ripple = ripple.max(((a.f.z + G) / G - 1.0).abs());
        height = height.max((a.r.z - (R - rest)).abs() / R);
        apart = apart.max((a.r - b.r).length() / R);
    }
    let g = on_particles.data.locals()[0];
    let travel = (g.r.x + 3.0 * S) / S;
    println!(
        "rolled {travel:.2} spacings at {:.4} m/s, ω R = {:.4}: normal-force ripple {ripple:.1e} \
         of the weight, height {height:.1e} R, {apart:.1e} R from the plane's path",
        g.v.x,
        g.omega.y * R
    );
    assert!(travel > 3.0, "{travel}");
    // rolling without slipping at the end: v = ω R (ω about +y for motion along +x)
    assert!((g.v.x / (g.omega.y * R) - 1.0).abs() < 1e-3, "{g:?}");
    assert!(ripple < 1e-6, "{ripple}");
    assert!(height < 1e-9, "{height}");
    assert!(apart < 1e-9, "{apart}");
}

/// (c) A grain dropped from 10 µm above the floor at each of the spots, e = 0.5: at rest after
/// 0.01 s at the overlap mg/k to 1e-6 (measured at most 4.8e-10), and with no sideways drift.
#[test]
fn a_grain_at_rest_on_the_particle_floor_has_the_static_overlap() {
    let walls = Floor::Particles(floor());
    for (x, y) in SPOTS {
        let p = params(0.5, 0.3, G);
        let rest = mass() * G / p.law.k;
        let start = grain(DVec3::new(x, y, R + 1e-5), DVec3::ZERO);
        let mut s = sim::<Walled>(start, p, &walls, Globals::default());
        for _ in 0..5000 {
            s.step(&mut NoHooks).unwrap();
        }
        let g = s.data.locals()[0];
        let overlap = R - g.r.z;
        println!(
            "at ({x:.1e}, {y:.1e}): overlap/(mg/k) − 1 = {:.1e}, drift {:.1e} R",
            overlap / rest - 1.0,
            (g.r.x - x).hypot(g.r.y - y) / R
        );
        assert!((overlap / rest - 1.0).abs() < 1e-6, "{overlap} vs {rest}");
        assert!(g.v.length() < 1e-9, "{}", g.v);
        assert!((g.r.x - x).hypot(g.r.y - y) < 1e-12 * R);
    }
}

/// (d) A grain thrown at 2 m/s into a corner and into an edge of a box of wall particles
/// (8S × 8S × 8S inside, three layers): it bounces about for 0.05 s and never leaves the box
/// (its centre stays more than R/2 inside every face; measured: at least 0.78 R).
#[test]
fn a_grain_thrown_into_a_corner_stays_in_the_box() {
    let (lower, upper) = (
        DVec3::new(-4.0 * S, -4.0 * S, 0.0),
        DVec3::new(4.0 * S, 4.0 * S, 8.0 * S),
    );
    let points = box_walls(lower, upper, S, 3, &[]).unwrap();
    let walls = Floor::Particles(WallParticle::at_rest(&points, 1_000_000));
    let centre = DVec3::new(0.0, 0.0, 4.0 * S);
    for aim in [DVec3::new(-1.0, -1.0, -1.0), DVec3::new(1.0, 0.0, -1.0)] {
        let v = aim.normalize() * 2.0;
        let mut s = sim::<Walled>(
            grain(centre, v),
            params(0.5, 0.3, G),
            &walls,
            Globals::default(),
        );
        let mut closest = f64::INFINITY;
        for _ in 0..25_000 {
            s.step(&mut NoHooks).unwrap();
            let r = s.data.locals()[0].r;
            let gap = (r - lower).min_element().min((upper - r).min_element());
            closest = closest.min(gap);
        }
        let g = s.data.locals()[0];
        println!(
            "thrown along {aim}: closest approach of the centre to a face {:.3} R, at the end \
             z = {:.3} R, |v| = {:.1e}",
            closest / R,
            g.r.z / R,
            g.v.length()
        );
        assert!(closest > 0.5 * R, "{closest}");
    }
}

/// (e) With `LIQ_DEM_CUSTOM_WALL_CONTACTS` the grain falls through the particle floor untouched.
#[test]
fn custom_wall_contacts_let_the_grain_through() {
    let v_in = -0.5;
    let start = grain(DVec3::new(0.0, 0.0, R + 2e-5), DVec3::new(0.0, 0.0, v_in));
    let walls = Floor::Particles(floor());
    let mut s = sim::<Custom>(start, params(0.5, 0.3, 0.0), &walls, Globals::default());
    for _ in 0..8000 {
        s.step(&mut NoHooks).unwrap();
        assert_eq!(s.data.locals()[0].f, DVec3::ZERO);
    }
    // 8 mm down: below the floor's three layers
    let g = s.data.locals()[0];
    assert_eq!(g.v, DVec3::new(0.0, 0.0, v_in));
    assert!(g.r.z < -3.0 * S - R, "{}", g.r.z);
    // and the default scheme stops it
    let mut s = sim::<Walled>(start, params(0.5, 0.3, 0.0), &walls, Globals::default());
    for _ in 0..2000 {
        s.step(&mut NoHooks).unwrap();
    }
    assert!(s.data.locals()[0].r.z > R / 2.0);
}

/// The rolling grain's tangential spring towards the particle wall is in its state, so a run
/// continued from its state after 2 000 steps is bit-identical to one that did not stop.
#[test]
fn a_run_continued_from_its_state_is_bit_identical() {
    let walls = Floor::Particles(floor());
    let (mut whole, _) = launched::<Walled>(&walls);
    for _ in 0..4000 {
        whole.step(&mut NoHooks).unwrap();
    }
    let (mut first, _) = launched::<Walled>(&walls);
    for _ in 0..2000 {
        first.step(&mut NoHooks).unwrap();
    }
    let state = first.data.locals()[0];
    assert!(state
        .spring(PARTICLE_WALL_TAG)
        .is_some_and(|s| s != DVec3::ZERO));
    let p = params(0.5, 0.3, G);
    let mut rest_of = sim::<Walled>(state, p, &walls, first.globals().clone());
    for _ in 0..2000 {
        rest_of.step(&mut NoHooks).unwrap();
    }
    assert_eq!(rest_of.data.locals()[0], whole.data.locals()[0]);
}

/// Refused in one line each: a grain placed through the particle floor (naming it), a bad
/// spacing, and a wall of one layer.
#[test]
fn a_grain_cut_by_the_particle_floor_is_refused() {
    let bounds = closed_box().boundaries::<DVec3>();
    let mut s = DemSimulation::<Walled>::new(
        vec![grain(DVec3::new(0.0, 0.0, 0.9 * R), DVec3::ZERO)],
        closed_box(),
        params(0.5, 0.3, 0.0),
        vec![],
        Globals::default(),
        Box::new(SerialHalo::new(bounds)),
    )
    .unwrap();
    let msg = s.set_wall_particles(&floor(), S).unwrap_err().to_string();
    assert!(
        msg.contains("grain tag 1") && msg.contains("wall particles"),
        "{msg}"
    );
    let msg = s.set_wall_particles(&floor(), -S).unwrap_err().to_string();
    assert!(msg.contains("spacing -0.001"), "{msg}");
    // one layer across the whole periodic box: no particle with a free side
    let mut p = closed_box();
    p.periodic = [true, true, false];
    let bounds = p.boundaries::<DVec3>();
    let mut s = DemSimulation::<Walled>::new(
        vec![grain(DVec3::new(0.0, 0.0, 2.0 * R), DVec3::ZERO)],
        p,
        params(0.5, 0.3, 0.0),
        vec![],
        Globals::default(),
        Box::new(SerialHalo::new(bounds)),
    )
    .unwrap();
    let layer = plane_walls(
        DVec3::new(-0.01, -0.01, 0.0),
        DVec3::X * 0.02,
        DVec3::Y * 0.02,
        DVec3::Z,
        S,
        1,
    )
    .unwrap();
    let msg = s
        .set_wall_particles(&WallParticle::at_rest(&layer, 0), S)
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("400 wall particles") && msg.contains("two layers"),
        "{msg}"
    );
    assert!(!msg.contains('\n'), "{msg}");
}
