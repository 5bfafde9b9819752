//! DEM contacts at the particle level (Chung & Ooi 2011; coupling-and-dem.md §3.2): restitution
//! and contact time of the linear spring–dashpot against their analytic values at dt = t_c/50,
//! energy in an elastic head-on collision, oblique impacts with Coulomb friction against the
//! rigid-body solution, and the start-up checks that refuse bad input.

use glam::DVec3;
use sphdem_core::dem::contact::{reduced, Coulomb, Linear, RollingResistance};
use sphdem_core::dem::params::DemParams;
use sphdem_core::dem::particle::DemParticle;
use sphdem_core::dem::restitution::spring_dashpot;
use sphdem_core::dem::scheme::DemScheme;
use sphdem_core::dem::simulation::DemSimulation;
use sphdem_core::dem::wall::Wall;
use sphdem_core::prelude::*;

struct Frictional;
impl DemScheme for Frictional {
    type Law = Linear;
    const FRICTION: bool = true;
}

const R: f64 = 0.5e-3;
const RHO: f64 = 2500.0;
const TC: f64 = 1e-4;

fn mass() -> f64 {
    RHO * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3)
}

/// Linear law with collision time `TC` and restitution `e` for the reduced mass `m_eff`.
fn params(e: f64, m_eff: f64, mu: f64) -> DemParams<Linear> {
    let (k, gamma) = spring_dashpot(TC, e, m_eff);
    DemParams {
        law: Linear {
            k,
            gamma,
            kt: 2.0 / 7.0 * k,
        },
        friction: Coulomb { mu, gamma_t: 0.0 },
        rolling: RollingResistance { mu_r: 0.0 },
        dt: TC / 50.0,
        gravity: DVec3::ZERO,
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

fn sim(
    grains: Vec<DemParticle>,
    p: DemParams<Linear>,
    walls: Vec<Wall>,
) -> DemSimulation<Frictional> {
    let bounds = closed_box().boundaries::<DVec3>();
    DemSimulation::new(
        grains,
        closed_box(),
        p,
        walls,
        Globals::default(),
        Box::new(SerialHalo::new(bounds)),
    )
    .unwrap()
}

/// Run until the bodies have touched and separated again; returns the contact duration, as an
/// experiment would measure it: the zero crossings of the overlap `overlap(s)`, interpolated
/// linearly between steps.
fn collide(
    s: &mut DemSimulation<Frictional>,
    overlap: impl Fn(&DemSimulation<Frictional>) -> f64,
) -> f64 {
    let (mut start, mut end) = (None, None);
    let (mut t_prev, mut d_prev) = (s.globals().time, overlap(s));
    for _ in 0..1000 {
        s.step(&mut NoHooks).unwrap();
        let (t, d) = (s.globals().time, overlap(s));
        let crossing = t_prev + (t - t_prev) * d_prev / (d_prev - d);
        if d_prev <= 0.0 && d > 0.0 {
            start = Some(crossing);
        } else if d_prev > 0.0 && d <= 0.0 {
            end = Some(crossing);
            break;
        }
        (t_prev, d_prev) = (t, d);
    }
    end.unwrap() - start.unwrap()
}

/// The overlap of the first grain with the floor z = 0.
fn floor_overlap(s: &DemSimulation<Frictional>) -> f64 {
    R - s.data.locals()[0].r.z
}

/// The overlap of the two grains.
fn pair_overlap(s: &DemSimulation<Frictional>) -> f64 {
    let ps = s.data.locals();
    2.0 * R - (ps[0].r - ps[1].r).length()
}

#[test]
fn restitution_and_contact_time_of_a_wall_impact_match_the_input() {
    for e in [0.1, 0.5, 0.9] {
        let floor = Wall::plane(DVec3::ZERO, DVec3::Z);
        let v_in = -0.5;
        let g = DemParticle::sphere(
            1,
            DVec3::new(0.0, 0.0, R + 2e-5),
            DVec3::new(0.0, 0.0, v_in),
            R,
            RHO,
        );
        // against a wall the reduced mass is the grain's own
        let mut s = sim(vec![g], params(e, mass(), 0.0), vec![floor]);
        let tc = collide(&mut s, floor_overlap);
        let v_out = s.data.locals()[0].v.z;
        let measured = -v_out / v_in;
        assert!((measured - e).abs() < 1e-3, "e = {e}: measured {measured}");
        assert!((tc / TC - 1.0).abs() < 0.01, "e = {e}: t_c {tc}");
    }
}

#[test]
fn elastic_head_on_collision_keeps_the_kinetic_energy() {
    let v = 0.3;
    let a = DemParticle::sphere(
        1,
        DVec3::new(-R - 1e-5, 0.0, 0.0),
        DVec3::new(v, 0.0, 0.0),
        R,
        RHO,
    );
    let b = DemParticle::sphere(
        2,
        DVec3::new(R + 1e-5, 0.0, 0.0),
        DVec3::new(-v, 0.0, 0.0),
        R,
        RHO,
    );
    let mut s = sim(
        vec![a, b],
        params(1.0, reduced(mass(), mass()), 0.0),
        vec![],
    );
    let energy = |s: &DemSimulation<Frictional>| {
        s.data
            .locals()
            .iter()
            .map(|p| 0.5 * p.mass * p.v.length_squared())
            .sum::<f64>()
    };
    let before = energy(&s);
    let tc = collide(&mut s, pair_overlap);
    assert!((tc / TC - 1.0).abs() < 0.01, "t_c {tc}");
    let after = energy(&s);
    assert!((after / before - 1.0).abs() < 1e-3, "{before} -> {after}");
    // momentum is exactly conserved: the gathered forces are exact negations
    let momentum: DVec3 = s.data.locals().iter().map(|p| p.v * p.mass).sum();
    assert_eq!(momentum.x, 0.0, "{momentum}");
    // and the two rebound at v e = v
    let va = s.data.locals().iter().find(|p| p.tag == 1).unwrap().v.x;
    assert!((va + v).abs() < 1e-3 * v, "{va}");
}

/// Oblique impact of a sphere on a wall with Coulomb friction μ, at incidence angle θ from the
/// normal, without normal damping (e = 1). Rigid-body solution (Chung & Ooi 2011, test 4; Wu,
/// Thornton & Li 2003): with the normal impulse J_n = 2 m v_n, sliding throughout when
/// tan θ > (7/2) μ (1 + e): v_t' = v_t − μ J_n/m, ω' = (5/2) μ J_n/(m R).
#[test]
fn oblique_sliding_impact_matches_the_rigid_body_solution() {
    let mu = 0.3;
    let speed = 0.4;
    for theta_deg in [70.0f64, 80.0] {
        let theta = theta_deg.to_radians();
        assert!(theta.tan() > 3.5 * mu * 2.0, "sliding regime");
        let (vt, vn) = (speed * theta.sin(), speed * theta.cos());
        let g = DemParticle::sphere(
            1,
            DVec3::new(0.0, 0.0, R + 1e-5),
            DVec3::new(vt, 0.0, -vn),
            R,
            RHO,
        );
        let floor = Wall::plane(DVec3::ZERO, DVec3::Z);
        let mut s = sim(vec![g], params(1.0, mass(), mu), vec![floor]);
        collide(&mut s, floor_overlap);
        let p = s.data.locals()[0];
        let jn = 2.0 * vn; // per unit mass
        let vt_exact = vt - mu * jn;
        let omega_exact = 2.5 * mu * jn / R;
        assert!(
            (p.v.x / vt_exact - 1.0).abs() < 0.01,
            "θ = {theta_deg}: v_t {} vs {vt_exact}",
            p.v.x
        );
        // the spin is about +y for a grain sliding along +x on a floor below it
        assert!(
            (p.omega.y / omega_exact - 1.0).abs() < 0.01,
            "θ = {theta_deg}: ω {} vs {omega_exact}",
            p.omega.y
        );
        let angle = (p.v.x / p.v.z).atan();
        let angle_exact = (vt_exact / vn).atan();
        assert!(
            (angle / angle_exact - 1.0).abs() < 0.01,
            "rebound angle {angle} vs {angle_exact}"
        );
    }
}

fn refused(grains: Vec<DemParticle>, p: DemParams<Linear>, walls: Vec<Wall>) -> String {
    let bounds = closed_box().boundaries::<DVec3>();
    match DemSimulation::<Frictional>::new(
        grains,
        closed_box(),
        p,
        walls,
        Globals::default(),
        Box::new(SerialHalo::new(bounds)),
    ) {
        Ok(_) => panic!("accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_input_is_refused_with_one_line_naming_it() {
    let at = |tag, x| DemParticle::sphere(tag, DVec3::new(x, 0.0, 0.0), DVec3::ZERO, R, RHO);
    let ok = params(0.5, reduced(mass(), mass()), 0.3);
    let msg = refused(vec![at(4, 0.0), at(9, 1.5 * R)], ok, vec![]);
    assert!(
        msg.contains("tag 4") && msg.contains("tag 9") && msg.contains("overlap"),
        "{msg}"
    );
    let msg = refused(
        vec![at(4, 0.0)],
        ok,
        vec![Wall::plane(DVec3::new(0.0, 0.0, 0.2 * R), DVec3::Z)],
    );
    assert!(
        msg.contains("cuts through grain tag 4") && msg.contains("plane"),
        "{msg}"
    );
    let coarse = DemParams { dt: TC / 5.0, ..ok };
    let msg = refused(vec![at(4, 0.0)], coarse, vec![]);
    assert!(
        msg.contains("t_c/10") && msg.contains("collision time t_c = 1.0000e-4"),
        "{msg}"
    );
    assert!(!msg.contains('\n'));
}

/// A grain placed exactly touching the floor, at rest, under gravity: the contact starts with
/// δ = 0 and v_n = 0 (0/0 in the contact fraction) and must settle at the static overlap mg/k.
#[test]
fn a_grain_resting_exactly_on_the_floor_settles_at_the_static_overlap() {
    let g = DemParticle::sphere(1, DVec3::new(0.0, 0.0, R), DVec3::ZERO, R, RHO);
    let p = DemParams {
        gravity: DVec3::new(0.0, 0.0, -9.81),
        ..params(0.5, mass(), 0.3)
    };
    let k = p.law.k;
    let mut s = sim(vec![g], p, vec![Wall::plane(DVec3::ZERO, DVec3::Z)]);
    for _ in 0..2000 {
        s.step(&mut NoHooks).unwrap();
    }
    let overlap = R - s.data.locals()[0].r.z;
    let static_overlap = mass() * 9.81 / k;
    assert!(
        (overlap / static_overlap - 1.0).abs() < 1e-3,
        "{overlap} vs {static_overlap}"
    );
}
