//! A cross-species pair sum: the solid fraction 1 − ε at fluid particles from the DEM grains'
//! volumes, Σ_j V_j W(r_aj, h_c) (the porosity sum of the coupling) with a coupling radius 2h_c larger than the grains' own cutoff,
//! in a periodic box, against the direct double sum over every periodic image, and bit-identical
//! on one and two threads.

use glam::DVec3;
use sphdem_core::coupling::porosity::{porosity, solids};
use sphdem_core::cross::CrossLists;
use sphdem_core::dem::particle::DemParticle;
use sphdem_core::dem::placement::{add_random_dem_particles, Grains};
use sphdem_core::kernel::{Normalised, Wendland};
use sphdem_core::lanes::PairVector;
use sphdem_core::neighbours::Located;
use sphdem_core::prelude::*;
use sphdem_tests::lattice;

fn w(r: f64, h: f64) -> f64 {
    <Wendland as Normalised<DVec3>>::w(r, h)
}

/// (fluid, grains) in the periodic unit box; the grains' ghosts reach the coupling radius.
fn species(hc: f64) -> (ParticleData<DVec3>, ParticleData<DVec3, DemParticle>) {
    let params = Params::periodic_box(3, 10, 1.5);
    let bounds = params.boundaries::<DVec3>();
    let fluid = lattice::<DVec3>(10, 1.5, |_| DVec3::ZERO, |_| DVec3::ZERO);
    let g = Grains {
        radius: 0.02,
        density: 2500.0,
        first_tag: 100_000,
    };
    let grains = add_random_dem_particles(&g, DVec3::ZERO, DVec3::ONE, 0.9).unwrap();
    let mut a = ParticleData::new(
        fluid,
        2.0,
        Box::new(SerialHalo::new(bounds.clone())),
        Globals::default(),
    );
    let mut b: ParticleData<DVec3, DemParticle> = ParticleData::new(
        grains,
        2.1,
        Box::new(SerialHalo::new(bounds)),
        Globals::default(),
    );
    b.set_ghost_margin(2.0 * hc);
    a.rebuild().unwrap();
    b.rebuild().unwrap();
    (a, b)
}

fn solid_fraction(hc: f64) -> Vec<(u64, f64)> {
    let (a, b) = species(hc);
    let mut lists = CrossLists::default();
    lists.build(&a, &b, 2.0 * hc);
    let (mut eps, mut packed) = (Vec::new(), Vec::new());
    solids(&b, &mut packed);
    porosity::<Wendland>(&a, &packed, &lists, hc, 0.0, &mut eps);
    let out = eps.iter().map(|e| 1.0 - e);
    let mut by_tag: Vec<(u64, f64)> = a.locals().iter().map(|p| p.tag).zip(out).collect();
    by_tag.sort_by_key(|(t, _)| *t);
    by_tag
}

#[test]
fn solid_fraction_matches_the_direct_sum_over_periodic_images() {
    let hc = 0.08;
    let (a, b) = species(hc);
    let sums = solid_fraction(hc);
    let grains = b.locals();
    assert!(grains.len() > 200, "{} grains", grains.len());
    let mut mean = 0.0;
    for p in a.locals() {
        let mut direct = 0.0;
        for g in grains {
            for (i, j, k) in
                (-1..=1).flat_map(|i| (-1..=1).flat_map(move |j| (-1..=1).map(move |k| (i, j, k))))
            {
                let image = g.r + DVec3::new(i as f64, j as f64, k as f64);
                direct += 4.0 / 3.0
                    * std::f64::consts::PI
                    * g.radius.powi(3)
                    * w((p.r - image).length(), hc);
            }
        }
        let got = sums.iter().find(|(t, _)| *t == p.tag).unwrap().1;
        assert!(
            (got - direct).abs() < 1e-12 * direct.max(1e-3),
            "tag {}: {got} vs {direct}",
            p.tag
        );
        mean += got;
    }
    // the kernel average of the solid fraction is the grains' volume fraction, 0.1, to a few %
    let mean = mean / a.locals().len() as f64;
    assert!((mean - 0.1).abs() < 0.01, "mean solid fraction {mean}");
}

#[test]
fn cross_sums_are_bit_identical_on_one_and_two_threads() {
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| solid_fraction(0.08))
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn cross_candidates_come_four_at_a_time_in_list_order_the_last_group_padded() {
    let hc = 0.08;
    let (a, b) = species(hc);
    let mut lists = CrossLists::default();
    lists.build(&a, &b, 2.0 * hc);
    let mut packed = Vec::new();
    solids(&b, &mut packed);
    let pad = Default::default();
    let mut tails = [0; 4];
    for (i, p) in a.locals().iter().enumerate() {
        let mut seen = Vec::new();
        lists
            .candidates(i, p.r, &packed)
            .for_quads(&pad, |q, w, dr, r2| {
                let c = [0, 1, 2].map(|d| dr.component(d).lanes());
                let (w, r2) = (w.lanes(), r2.lanes());
                seen.extend(
                    (0..4).map(|k| (q[k], w[k], DVec3::new(c[0][k], c[1][k], c[2][k]), r2[k])),
                );
            });
        let list = lists.of(i);
        assert_eq!(seen.len(), list.len().next_multiple_of(4));
        for (&(q, w, dr, r2), &j) in seen.iter().zip(list) {
            let expected = &packed[j as usize];
            assert!(std::ptr::eq(q, expected), "particle {i}: candidate order");
            // the first row's weight (the grain's volume) and r_ab as the scalar arithmetic
            // gives them, bit for bit
            let want = p.r - expected.position();
            assert_eq!(w, expected.at[3], "particle {i}");
            assert_eq!((dr, r2), (want, want.dot(want)), "particle {i}");
        }
        tails[list.len() % 4] += 1;
        for &(q, w, dr, _) in &seen[list.len()..] {
            assert!(
                std::ptr::eq(q, &pad),
                "particle {i}: the last group is padded"
            );
            assert_eq!((w, dr), (0.0, p.r), "the pad is weightless, at the origin");
        }
    }
    assert!(
        tails.iter().all(|&t| t > 0),
        "every length of last group: {tails:?}"
    );
}
