//! The near lists: each particle's Verlet candidates within the near skin of the support, which
//! the pair sums run through unfiltered while no particle has moved more than half the skin
//! since they were built. Sums over reused lists equal those over lists rebuilt every sweep.

use glam::DVec2;
use sphdem_core::kernel::{KernelShape, Wendland};
use sphdem_core::lanes::{Group, PairVector, Real, Wide, GROUP};
use sphdem_core::neighbours::{
    equal_smoothing_lengths, still_near, CellGrid, NearLists, Neighbours, VerletLists, NEAR_SKIN,
};
use sphdem_core::prelude::*;
use sphdem_core::sph::pair_state::EndState;
use sphdem_core::sph::viscosity::Monaghan;
use sphdem_tests::{lattice, uniform};

/// 300 scattered states in the unit square with h in [h0, (1 + `spread`)h0), and their Verlet
/// lists (support 2 plus a skin of 20 %), built as the particle container builds them.
fn scattered(h0: f64, spread: f64) -> (Vec<EndState<DVec2>>, VerletLists) {
    let mut rnd = uniform(99);
    let states: Vec<EndState<DVec2>> = (0..300)
        .map(|_| EndState {
            r: DVec2::new(rnd(), rnd()),
            h: h0 * (1.0 + spread * rnd()),
            mass: 1.0,
            ..Default::default()
        })
        .collect();
    let mut lists = VerletLists::default();
    verlet(&mut lists, &states, 2.4 * (1.0 + spread) * h0);
    (states, lists)
}

/// Build `lists` over `states` with the list radius `radius`.
fn verlet(lists: &mut VerletLists, states: &[EndState<DVec2>], radius: f64) {
    let mut grid = CellGrid::default();
    grid.reshape(DVec2::ZERO, DVec2::ONE, radius);
    grid.fill(states.len(), |i| (states[i].r, states[i].h));
    lists.build(&grid, states.len(), |i| states[i].r, radius);
}

fn neighbours<'a>(
    lists: &'a VerletLists,
    states: &'a [EndState<DVec2>],
    i: usize,
) -> Neighbours<'a, EndState<DVec2>, DVec2> {
    Neighbours::new(lists, i, states, states[i].r, states[i].h, 2.0)
}

#[test]
fn near_lists_are_the_verlet_candidates_within_the_near_skin_in_order() {
    // one h (the build then skips reading h_b) and scattered h; the SPH sums' skin and the
    // thinner one of the DEM contact sums
    for (spread, skin) in [(0.0, NEAR_SKIN), (0.5, NEAR_SKIN), (0.5, 0.01)] {
        let (states, lists) = scattered(0.07, spread);
        assert_eq!(equal_smoothing_lengths(&states), spread == 0.0);
        let mut near = NearLists::with_skin(skin);
        near.build(&lists, &states, states.len(), 2.0);
        let (mut listed, mut longest, mut beyond_support) = (0, 0, 0);
        for (i, a) in states.iter().enumerate() {
            let within = |j: &u32, skin: f64| {
                let b = &states[*j as usize];
                (a.r - b.r).length() < (1.0 + skin) * 2.0 * a.h.max(b.h)
            };
            let expected: Vec<u32> = lists
                .of(i)
                .iter()
                .copied()
                .filter(|j| within(j, skin))
                .collect();
            assert_eq!(
                near.lists().of(i),
                &expected[..],
                "spread {spread}, skin {skin}, particle {i}"
            );
            listed += expected.len();
            beyond_support += expected.iter().filter(|j| !within(j, 0.0)).count();
            longest = longest.max(lists.of(i).len());
        }
        assert!(listed > 15 * states.len(), "{listed} listed");
        assert!(longest > 40, "long lists ({longest})");
        assert!(
            beyond_support > 0,
            "some listed candidates are beyond the support"
        );
    }
}

#[test]
fn candidate_groups_yield_every_candidate_in_order_and_pad_the_last_group() {
    let (states, lists) = scattered(0.04, 0.5);
    let mut tails = [0; GROUP];
    for (i, a) in states.iter().enumerate() {
        let pad = a.weightless();
        let mut seen = Vec::new();
        neighbours(&lists, &states, i).candidate_groups(&pad, |b, dr, r2| {
            let (x, y, r2) = (dr.component(0).lanes(), dr.component(1).lanes(), r2.lanes());
            seen.extend((0..GROUP).map(|k| (b[k], DVec2::new(x[k], y[k]), r2[k])));
        });
        let candidates = lists.of(i);
        assert_eq!(seen.len(), candidates.len().next_multiple_of(GROUP));
        for (&(b, dr, r2), &j) in seen.iter().zip(candidates) {
            let expected = &states[j as usize];
            assert!(std::ptr::eq(b, expected), "particle {i}: candidate order");
            assert_eq!(
                (dr, r2),
                (a.r - expected.r, (a.r - expected.r).length_squared())
            );
        }
        // the last group: pads beyond the support (2·support·h, support 2)
        let n = candidates.len();
        tails[n % GROUP] += 1;
        for (k, &(b, dr, r2)) in seen.iter().enumerate().skip(n) {
            assert!(std::ptr::eq(b, &pad), "particle {i}: lane {k} is the pad");
            let x = 4.0 * a.h;
            assert_eq!(
                (dr, r2),
                (DVec2::new(x, 0.0), x * x),
                "particle {i}, lane {k}"
            );
        }
    }
    assert!(
        tails.iter().all(|&t| t > 0),
        "every length of last group: {tails:?}"
    );
}

#[test]
fn sums_over_groups_keep_candidate_k_on_lane_k_mod_group_and_add_the_lanes_at_the_end() {
    // masses that make every sum's rounding depend on its order, and terms of both signs (the
    // x component of r_ab, as in a kernel gradient)
    let (mut states, lists) = scattered(0.04, 0.5);
    let mut rnd = uniform(7);
    for s in &mut states {
        s.mass = 0.1 + rnd();
    }
    let term = |b: &EndState<DVec2>, dr: DVec2, h: f64| {
        dr.x * b.mass * Wendland::k(dr.length_squared().sqrt() * (1.0 / h))
    };
    for (i, a) in states.iter().enumerate() {
        let pad = a.weightless();
        let (mut sum, mut diff) = (Group::splat(0.0), Group::splat(0.0));
        neighbours(&lists, &states, i).candidate_groups(&pad, |b, dr, r2| {
            let mass = Group::from_fn(|k| b[k].mass);
            let t = dr.component(0) * mass * Wendland::k(r2.sqrt() * (1.0 / a.h));
            sum += t;
            diff -= t;
        });
        // one candidate at a time: candidate j on lane j mod GROUP, in list order
        let (mut lanes, mut lanes_diff) = ([0.0f64; GROUP], [0.0f64; GROUP]);
        for (k, &j) in lists.of(i).iter().enumerate() {
            let b = &states[j as usize];
            lanes[k % GROUP] += term(b, a.r - b.r, a.h);
            lanes_diff[k % GROUP] -= term(b, a.r - b.r, a.h);
        }
        let (want, want_diff) = (
            Group::from_fn(|k| lanes[k]),
            Group::from_fn(|k| lanes_diff[k]),
        );
        assert_eq!(sum.sum().to_bits(), want.sum().to_bits(), "particle {i}");
        assert_eq!(
            diff.sum().to_bits(),
            want_diff.sum().to_bits(),
            "particle {i}"
        );
    }
}

#[test]
fn near_lists_hold_until_a_point_moves_half_the_skin() {
    let (then, _) = scattered(0.04, 0.5);
    let support = 2.0;
    let moved_in = |k: usize, by: f64, skin: f64| {
        let mut now = then.clone();
        now[k].r.y += by * skin * support * now[k].h;
        now
    };
    let moved = |k: usize, by: f64| moved_in(k, by, NEAR_SKIN);
    // a thinner skin holds for a shorter move
    assert!(still_near(&then, &moved_in(17, 0.49, 0.01), support, 0.01));
    assert!(!still_near(&then, &moved_in(17, 0.51, 0.01), support, 0.01));
    assert!(still_near(
        &then,
        &moved_in(17, 0.51, 0.01),
        support,
        NEAR_SKIN
    ));
    assert!(still_near(&then, &then, support, NEAR_SKIN));
    assert!(still_near(&then, &moved(17, 0.49), support, NEAR_SKIN));
    assert!(!still_near(&then, &moved(17, 0.51), support, NEAR_SKIN));
    assert!(
        !still_near(&then, &then[1..], support, NEAR_SKIN),
        "a point fewer"
    );
    // an h may grow while displacement + support·growth stays below half the skin, 0.05h here
    let mut wider = then.clone();
    wider[3].h *= 1.02;
    assert!(
        still_near(&then, &wider, support, NEAR_SKIN),
        "h grown by 0.02h"
    );
    wider[3].h = then[3].h * 1.03;
    assert!(
        !still_near(&then, &wider, support, NEAR_SKIN),
        "h grown by 0.03h"
    );
    let mut both = moved(17, 0.49);
    both[17].h *= 1.01;
    assert!(
        !still_near(&then, &both, support, NEAR_SKIN),
        "a move and a growth"
    );
    let mut narrower = then.clone();
    narrower[3].h *= 0.9;
    assert!(
        still_near(&then, &narrower, support, NEAR_SKIN),
        "a smaller h"
    );
    // points outside the sums (at infinity) in both count as unmoved, in one only not
    let mut outside = then.clone();
    outside[5].r = DVec2::INFINITY;
    assert!(still_near(&outside, &outside, support, NEAR_SKIN));
    assert!(!still_near(&then, &outside, support, NEAR_SKIN));
    let mut lost = then.clone();
    lost[5].r.x = f64::NAN;
    assert!(
        !still_near(&then, &lost, support, NEAR_SKIN),
        "a NaN position"
    );
}

#[test]
fn widened_near_lists_hold_every_neighbour_while_they_say_they_hold_and_longer() {
    // scattered points moved by random steps up to `by` skins' budgets: whenever the widened
    // lists say they hold, every neighbour at the new positions is listed, and they hold for
    // moves the skin's budget alone refuses
    let (skin, support) = (0.01, 2.0);
    for spread in [0.0, 0.5] {
        let (then, lists) = scattered(0.07, spread);
        let mut near = NearLists::with_skin(skin).widened();
        near.build(&lists, &then, then.len(), support);
        let plain = 0.5 * skin * support;
        let mut rnd = uniform(7);
        let (mut held_beyond_skin, mut refused) = (0, 0);
        for trial in 0..400 {
            let by = 0.05 * (trial % 80) as f64;
            let now: Vec<EndState<DVec2>> = then
                .iter()
                .map(|p| {
                    let step = DVec2::new(rnd() - 0.5, rnd() - 0.5) * 2.0 * by * plain * p.h;
                    EndState {
                        r: p.r + step,
                        ..*p
                    }
                })
                .collect();
            if !near.hold(&lists, &now, support) {
                refused += 1;
                continue;
            }
            for (i, a) in now.iter().enumerate() {
                for &j in lists.of(i) {
                    let b = &now[j as usize];
                    if (a.r - b.r).length() < support * a.h.max(b.h) {
                        assert!(
                            near.lists().of(i).contains(&j),
                            "spread {spread}, trial {trial}: {j} is a neighbour of {i}, unlisted"
                        );
                    }
                }
            }
            held_beyond_skin += usize::from(!still_near(&then, &now, support, skin));
        }
        assert!(held_beyond_skin > 10, "spread {spread}: {held_beyond_skin}");
        assert!(refused > 20, "spread {spread}: {refused} refused");
    }
    // a lattice of spacing 1.1 support·h moved as one by twice the gap's skin budget: the
    // widened lists hold (each point's budget is half of its gap, 0.05 support·h), the skin's
    // alone does not
    let h = 0.02;
    let then: Vec<EndState<DVec2>> = (0..400)
        .map(|k| EndState {
            r: DVec2::new((k % 20) as f64, (k / 20) as f64) * 1.1 * support * h,
            h,
            mass: 1.0,
            ..Default::default()
        })
        .collect();
    let mut lists = VerletLists::default();
    verlet(&mut lists, &then, 2.4 * h * 1.1);
    let mut near = NearLists::with_skin(skin).widened();
    near.build(&lists, &then, then.len(), support);
    let shifted = |by: f64| -> Vec<EndState<DVec2>> {
        let step = DVec2::new(0.6, 0.8) * by * support * h;
        then.iter()
            .map(|p| EndState {
                r: p.r + step,
                ..*p
            })
            .collect()
    };
    assert!(near.hold(&lists, &shifted(0.049), support));
    assert!(!still_near(&then, &shifted(0.049), support, skin));
    assert!(!near.hold(&lists, &shifted(0.051), support));
}

#[test]
fn near_lists_are_not_reused_across_a_verlet_rebuild() {
    let (states, mut lists) = scattered(0.04, 0.5);
    let mut near = NearLists::default();
    assert!(!near.hold(&lists, &states, 2.0), "never built");
    near.build(&lists, &states, states.len(), 2.0);
    assert!(near.hold(&lists, &states, 2.0));
    // the Verlet lists rebuilt at the same positions: the near lists are rebuilt too, so that
    // they depend only on the positions since the last rebuild (exact restarts)
    verlet(&mut lists, &states, 2.4 * 1.5 * 0.04);
    assert!(!near.hold(&lists, &states, 2.0));
    near.build(&lists, &states, states.len(), 2.0);
    assert!(near.hold(&lists, &states, 2.0));
}

#[test]
fn the_near_test_split_point_by_point_and_over_the_rest_agrees_with_the_whole() {
    let (then, lists) = scattered(0.04, 0.5);
    let (support, from) = (2.0, 120);
    let mut near = NearLists::default();
    near.build(&lists, &then, then.len(), support);
    // the test of a caller that checks the points before `from` in a pass of its own
    let split = |now: &[EndState<DVec2>]| {
        (0..from).all(|i| near.holds_point(i, &now[i], support))
            && near.hold_from(&lists, now, from, support)
    };
    let moved = |k: usize, by: f64| {
        let mut now = then.clone();
        now[k].r.x += by * NEAR_SKIN * support * now[k].h;
        now
    };
    for k in [3, 119, 120, 299] {
        for by in [0.49, 0.51] {
            let now = moved(k, by);
            assert_eq!(split(&now), near.hold(&lists, &now, support), "{k} by {by}");
            assert_eq!(split(&now), by < 0.5, "{k} by {by}");
        }
    }
    // a point beyond the lists' points is not held, nor a set of another size
    assert!(!near.holds_point(then.len(), &then[0], support));
    assert!(!near.hold_from(&lists, &then[1..], from, support));
}

struct Shifted;
impl Scheme for Shifted {
    type V = DVec2;
    type Kernel = Wendland;
    type Viscosity = Monaghan;
    const ANTICLUMPING: bool = false;
    const PARTICLE_SHIFTING: bool = true;
}

/// Translates every particle by `by` before each end: a symmetry of the periodic box, but a
/// move further than half the near skin, so the near lists are rebuilt for every end sum.
struct Translate {
    by: DVec2,
}
impl CustomSim<DVec2> for Translate {
    fn before_end(&mut self, data: &mut ParticleData<DVec2>) {
        for p in data.locals_mut() {
            p.r += self.by;
        }
    }
}

#[test]
fn sums_over_reused_near_lists_equal_those_over_rebuilt_ones() {
    let n = 20;
    let mut jitter = uniform(5);
    let mut speed = uniform(6);
    let mut ps = lattice(
        n,
        2.0,
        |_| DVec2::new(jitter() - 0.5, jitter() - 0.5) * 0.2,
        |_| DVec2::new(speed() - 0.5, speed() - 0.5),
    );
    ps.sort_by_key(|p| p.tag);
    let params = Params::periodic_box(2, n, 2.0);
    let h = params.hfac * params.psep;
    let simulation = |ps| {
        let halo = SerialHalo::new(params.boundaries::<DVec2>());
        Simulation::<Shifted>::new(ps, params.clone(), Globals::default(), Box::new(halo)).unwrap()
    };
    let (mut near, mut verlet) = (simulation(ps.clone()), simulation(ps));
    // twice the largest move the near lists allow, diagonally
    let by = DVec2::ONE.normalize() * NEAR_SKIN * <Wendland as KernelShape>::SUPPORT * h;
    let mut translate = Translate { by };
    for _ in 0..20 {
        near.step(&mut NoHooks).unwrap();
        verlet.step(&mut translate).unwrap();
    }
    let by_tag = |sim: &Simulation<Shifted>| {
        let mut ps = sim.data.locals().to_vec();
        ps.sort_by_key(|p| p.tag);
        ps
    };
    let (a, b) = (by_tag(&near), by_tag(&verlet));
    let (mut dens, mut vel) = (0.0f64, 0.0f64);
    for (p, q) in a.iter().zip(&b) {
        dens = dens.max((p.dens - q.dens).abs() / p.dens);
        vel = vel.max((p.v - q.v).length());
    }
    eprintln!("largest differences: density {dens:e}, velocity {vel:e}");
    assert!(
        dens < 1e-12 && vel < 1e-12,
        "density {dens:e}, velocity {vel:e}"
    );
}
