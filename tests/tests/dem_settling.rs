//! The settling bed at CI size (6 × 6 columns, 8 layers): no grain lost, duplicated or below the
//! floor; bit-identical on 1 and 2 threads; a restart written and read back continues bit for
//! bit.

use dem_settling::{dem_params, grains, params, walls, Case, Settling};
use glam::DVec3;
use sphdem_core::dem::particle::DemParticle;
use sphdem_core::dem::simulation::DemSimulation;
use sphdem_core::prelude::*;
use sphdem_io::restart::{read_restart, write_restart, Restart};
use sphdem_mpi::driver::dem_simulation;
use std::collections::HashSet;

fn case() -> Case {
    Case {
        columns: 6,
        layers: 8,
        ..Default::default()
    }
}

/// The bed, each grain given a small random horizontal velocity (up to 2 cm/s), so that
/// contacts slide and the tangential springs are loaded.
fn new_sim() -> DemSimulation<Settling> {
    let p = params(&case());
    let halo = SerialHalo::new(p.boundaries::<DVec3>());
    let mut u = sphdem_tests::uniform(7);
    let mut gs = grains(&case());
    for g in &mut gs {
        g.v = DVec3::new(u() - 0.5, u() - 0.5, 0.0) * 0.04;
    }
    walls()
        .simulation(gs, p, dem_params(), Globals::default(), Box::new(halo))
        .unwrap()
}

/// Take `n` steps; returns the most grains in contact at once.
fn steps(sim: &mut DemSimulation<Settling>, n: usize) -> usize {
    let mut most = 0;
    for _ in 0..n {
        sim.step(&mut NoHooks).unwrap();
        most = most.max(
            sim.data
                .locals()
                .iter()
                .filter(|p| p.contacts > 0.0)
                .count(),
        );
    }
    most
}

fn sorted(sim: &DemSimulation<Settling>) -> Vec<DemParticle> {
    let mut ps = sim.data.locals().to_vec();
    ps.sort_by_key(|p| p.tag);
    ps
}

#[test]
fn grains_are_kept_and_stay_above_the_floor() {
    let mut sim = new_sim();
    let n = sim.data.locals().len();
    // 0.03 s: the lowest layers have landed, bounced and met the layers above
    let touching = steps(&mut sim, 6000);
    let ps = sim.data.locals();
    assert_eq!(ps.len(), n);
    let tags: HashSet<u64> = ps.iter().map(|p| p.tag).collect();
    assert_eq!(tags.len(), n, "a grain was duplicated");
    assert!(
        ps.iter().all(|p| p.r.z > 0.0),
        "a grain fell through the floor"
    );
    assert!(
        touching > n / 4,
        "only {touching} grains in contact at once"
    );
    // the box is periodic in x and y: after a rebuild (which wraps the grains that drifted
    // across a face since the last one) every grain is inside it
    sim.data.rebuild().unwrap();
    let ps = sim.data.locals();
    let w = sim.params.rmax[0];
    assert!(ps
        .iter()
        .all(|p| (0.0..w).contains(&p.r.x) && (0.0..w).contains(&p.r.y)));
}

#[test]
fn one_and_two_threads_are_bit_identical() {
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut sim = new_sim();
            steps(&mut sim, 3000);
            sorted(&sim)
        })
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn a_restart_continues_bit_for_bit() {
    // a run that writes a restart rebuilds its neighbour structure there (as a run started from
    // the file does), so its sums keep the order of the restarted run
    let mut straight = new_sim();
    steps(&mut straight, 3000);
    straight.data.rebuild().unwrap();
    steps(&mut straight, 3000);
    let mut first = new_sim();
    steps(&mut first, 3000);
    first.data.rebuild().unwrap();
    let dir = std::env::temp_dir().join(format!("sphdem-dem-restart-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("r.vtu");
    let mut r = Restart::new(
        first.data.locals().to_vec(),
        first.params.clone(),
        first.globals().clone(),
        1,
    );
    r.extra = first.dem.to_fields();
    write_restart(&path, &r).unwrap();
    let back = read_restart::<DVec3, DemParticle>(&path).unwrap();
    let mut continued: DemSimulation<Settling> = dem_simulation(back, walls()).unwrap();
    steps(&mut continued, 3000);
    // compared without printing 300 grains on failure
    assert!(
        sorted(&continued) == sorted(&straight),
        "the restarted run differs"
    );
    assert_eq!(continued.globals().time, straight.globals().time);
    // the springs are part of it: grains held tangential history at the restart
    assert!(sorted(&first)
        .iter()
        .any(|p| p.springs.iter().any(|s| *s != DVec3::ZERO)));
    std::fs::remove_dir_all(&dir).ok();
}
