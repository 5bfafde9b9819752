//! The cell-grid neighbour search finds exactly the pairs a brute-force periodic search finds.

use glam::DVec2;
use sphdem_core::prelude::*;

#[test]
fn cell_grid_matches_brute_force_with_periodic_images() {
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
            Particle::sph(i, r, DVec2::ZERO, 1.0, 1.0, 0.03 + 0.02 * rnd())
        })
        .collect();
    let mut data = ParticleData::new(
        ps.clone(),
        2.0,
        Box::new(SerialHalo::new(bounds)),
        Globals::default(),
    );
    data.rebuild().unwrap();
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
