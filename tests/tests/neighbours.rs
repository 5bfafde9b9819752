//! The cell-grid neighbour search finds exactly the pairs a brute-force periodic search finds,
//! and the block sweeps of the SPH sums see exactly the neighbours the iterator yields, one or two
//! at a time.

use glam::DVec2;
use sphdem_core::lanes::PairVector;
use sphdem_core::neighbours::{equal_smoothing_lengths, BLOCK};
use sphdem_core::prelude::*;
use sphdem_core::sph::pair_state::EndState;

/// 400 scattered particles with h between h0 and (1 + `spread`)h0 in a periodic 1 × 0.7 box;
/// every `dem_every`-th one (if any) is a DEM particle, with h = 2h0.
fn scattered(h0: f64, spread: f64, dem_every: u64) -> ParticleData<DVec2> {
    let bounds = Boundaries {
        lower: DVec2::ZERO,
        upper: DVec2::new(1.0, 0.7),
        periodic: [true, true, false],
        ghost: [0; 6],
        dens_drop: [0.0; 3],
    };
    // scattered points with a reproducible pseudo-random sequence and varying h
    let mut s = 12345u64;
    let mut rnd = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let ps: Vec<_> = (0..400)
        .map(|i| {
            let r = DVec2::new(rnd(), 0.7 * rnd());
            let mut p = Particle::sph(i, r, DVec2::ZERO, 1.0, 1.0, h0 * (1.0 + spread * rnd()));
            if dem_every > 0 && i % dem_every == 0 {
                p.iam = Kind::Dem;
                p.h = 2.0 * h0;
            }
            p
        })
        .collect();
    let mut data = ParticleData::new(
        ps,
        2.0,
        Box::new(SerialHalo::new(bounds)),
        Globals::default(),
    );
    data.rebuild().unwrap();
    data
}

#[test]
fn cell_grid_matches_brute_force_with_periodic_images() {
    let data = scattered(0.03, 2.0 / 3.0, 0);
    let len = DVec2::new(1.0, 0.7);
    for (i, a) in data.locals().iter().enumerate() {
        let mut found: Vec<u64> = data.neighbours(i).map(|n| n.p.tag).collect();
        found.sort_unstable();
        let mut expected: Vec<u64> = data
            .locals()
            .iter()
            .filter(|b| {
                let mut d = a.r - b.r;
                d -= (d / len).round() * len;
                b.tag != a.tag && d.length() < 2.0 * a.h.max(b.h)
            })
            .map(|b| b.tag)
            .collect();
        expected.sort_unstable();
        assert_eq!(found, expected, "neighbours of tag {}", a.tag);
    }
}

/// For each local particle, the (r_b, r_ab, |r_ab|²) of the neighbours its blocks hold.
type Found = Vec<Vec<(DVec2, DVec2, f64)>>;

/// The neighbours the block sweep over the packed `EndState`s of `data` finds, and the number of
/// blocks with an odd number of neighbours. Checks on the way that the blocks read two at a time
/// (as the sums read them) hold the same neighbours in the same order, an odd count completed by
/// the pad at r_ab = (h_a, 0).
fn block_neighbours<const EQUAL_H: bool>(data: &ParticleData<DVec2>) -> (Found, usize) {
    let mut packed = Vec::new();
    data.pack(&mut packed, EndState::of);
    let mut blocks = Vec::new();
    data.gather(&packed, &mut blocks, |_, a, neighbours| {
        let pad = a.weightless();
        let (mut found, mut odd) = (Vec::new(), 0);
        neighbours.blocks::<EQUAL_H>(&pad, |block| {
            let single: Vec<_> = block.iter().collect();
            let paired: Vec<_> = block
                .pairs()
                .flat_map(|(b, dr, r2)| {
                    let (x, y, r2) = (dr.component(0).lanes(), dr.component(1).lanes(), r2.lanes());
                    [0, 1].map(|k| (b[k], DVec2::new(x[k], y[k]), r2[k]))
                })
                .collect();
            assert_eq!(paired.len(), single.len().next_multiple_of(2));
            for (p, s) in paired.iter().zip(&single) {
                assert!(std::ptr::eq(p.0, s.0) && (p.1, p.2) == (s.1, s.2));
            }
            if let Some(&(b, dr, r2)) = paired.get(single.len()) {
                odd += 1;
                assert!(std::ptr::eq(b, &pad), "the last of an odd block is the pad");
                assert_eq!((dr, r2), (DVec2::new(a.h, 0.0), a.h * a.h));
            }
            found.extend(single.iter().map(|(b, dr, r2)| (b.r, *dr, *r2)));
        });
        (found, odd)
    });
    let odd = blocks.iter().map(|b| b.1).sum();
    (blocks.into_iter().map(|b| b.0).collect(), odd)
}

/// Whether the packed `EndState`s of `data` have one smoothing length.
fn one_h(data: &ParticleData<DVec2>) -> bool {
    let mut packed = Vec::new();
    data.pack(&mut packed, EndState::of);
    equal_smoothing_lengths(&packed)
}

#[test]
fn blocks_hold_the_iterators_neighbours_in_order_and_skip_particles_outside_the_sums() {
    let data = scattered(0.06, 2.0 / 3.0, 7);
    let (blocks, odd) = block_neighbours::<false>(&data);
    assert!(odd > 0, "some blocks have an odd number of neighbours");
    let (mut longest, mut dem_skipped) = (0, 0);
    for (i, got) in blocks.iter().enumerate() {
        // the iterator over the particles themselves, without the DEM ones; a DEM particle
        // itself is at infinity in the packed array, so it has no neighbours there
        let in_sums = if_sph_or_sph_boundary(&data.locals()[i]);
        let expected: Vec<_> = data
            .neighbours(i)
            .filter(|n| in_sums && if_sph_or_sph_boundary(n.p))
            .collect();
        if in_sums {
            dem_skipped += data.neighbours(i).count() - expected.len();
        }
        longest = longest.max(expected.len());
        assert_eq!(got.len(), expected.len(), "particle {i}");
        for (g, e) in got.iter().zip(&expected) {
            assert_eq!((g.0, g.1), (e.p.r, e.dr), "particle {i}: order or r_ab");
            assert!(
                (g.2.sqrt() - e.r).abs() <= 1e-15 * e.r,
                "particle {i}: |r_ab|"
            );
        }
    }
    assert!(
        longest > BLOCK,
        "neighbours span several blocks ({longest})"
    );
    assert!(dem_skipped > 0, "DEM particles were among the candidates");
}

#[test]
fn with_one_smoothing_length_the_equal_h_test_finds_the_same_neighbours() {
    // the DEM particles' h = 2h0 does not count: they are packed at infinity
    let uniform = scattered(0.06, 0.0, 7);
    assert!(one_h(&uniform), "one h among the particles in the sums");
    assert!(!one_h(&scattered(0.06, 2.0 / 3.0, 7)), "scattered h");
    let (general, equal) = (
        block_neighbours::<false>(&uniform).0,
        block_neighbours::<true>(&uniform).0,
    );
    assert!(general.iter().map(Vec::len).sum::<usize>() > 10 * general.len());
    assert_eq!(general, equal);
}

#[test]
#[should_panic(expected = "the neighbour lists index 3 points, but only 2 are given")]
fn neighbours_refuse_an_array_shorter_than_the_lists_index() {
    use sphdem_core::neighbours::{CellGrid, Neighbours, VerletLists};
    let points = [
        DVec2::new(0.1, 0.1),
        DVec2::new(0.2, 0.1),
        DVec2::new(0.1, 0.2),
    ];
    let mut grid = CellGrid::default();
    grid.reshape(DVec2::ZERO, DVec2::ONE, 0.5);
    grid.fill(points.len(), |i| (points[i], 0.1));
    let mut lists = VerletLists::default();
    lists.build(&grid, points.len(), |i| points[i], 0.5);
    let states: Vec<EndState<DVec2>> = (0..2)
        .map(|i| EndState {
            r: points[i],
            h: 0.1,
            ..Default::default()
        })
        .collect();
    // the lists of point 0 hold point 2, which the two states lack
    let _ = Neighbours::new(&lists, 0, &states, points[0], 0.1, 2.0);
}
