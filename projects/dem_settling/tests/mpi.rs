//! The settling bed under `mpirun` (build with `--features mpi`; with `PARTICLE_FLOOR` too, the
//! floor of wall particles): the same run on 1, 2 and 4 ranks bit-identical, and a restart written by 4 ranks continued on 2 bit-identical to the
//! serial run. Split along z, the grains migrate between ranks as they fall; split along x,
//! contacts straddle the rank boundaries through the ghosts; every contact sum adds its terms in the canonical neighbour
//! order, so the bound is exact equality.
#![cfg(feature = "mpi")]

use dem_settling::custom_constants::DEM_RADIUS;
use glam::DVec3;
use sphdem_core::dem::particle::DemParticle;
use sphdem_io::restart::read_restart_all;
use sphdem_mpi::launcher::{mpirun, succeed};
use std::path::{Path, PathBuf};
use std::process::Command;

const SETUP: &str = env!("CARGO_BIN_EXE_dem_settling-setup");
const RUN: &str = env!("CARGO_BIN_EXE_dem_settling-run");

fn fresh_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sphdem-dem-mpi-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn check(mut command: Command) {
    if let Err(e) = succeed(&mut command, std::time::Duration::from_secs(300)) {
        panic!("{e}");
    }
}

/// `mpirun -n ranks run input step output --maxtime t --split s`.
fn run(ranks: usize, split: &str, input: &str, step: u64, output: &str, maxtime: f64) {
    let mut c = mpirun(ranks, 1, Path::new(RUN));
    c.args([input, &step.to_string(), output, "--quiet"]).args([
        "--maxtime",
        &maxtime.to_string(),
        "--split",
        split,
    ]);
    check(c);
}

fn state(base: &str, step: u64) -> Vec<DemParticle> {
    let mut r = read_restart_all::<DVec3, DemParticle>(base, step).unwrap();
    r.particles.sort_by_key(|p| p.tag);
    r.particles
}

#[test]
fn one_two_and_four_ranks_and_a_restart_across_them_are_bit_identical() {
    let dir = fresh_dir("settle");
    let b = |n: &str| dir.join(n).to_string_lossy().into_owned();
    // 8 × 8 columns, 20 layers (up to z = 23 mm); outputs every 0.005 s (1 000 steps), restarts
    // at each
    let mut c = Command::new(SETUP);
    c.arg(b("s")).args([
        "--columns",
        "8",
        "--layers",
        "20",
        "--maxtime",
        "0.02",
        "--outstep",
        "4",
    ]);
    check(c);
    run(1, "1,1,1", &b("s"), 0, &b("one"), 0.02);
    // split in x: contacts across the rank boundary through ghosts and periodic images
    run(2, "2,1,1", &b("s"), 0, &b("two"), 0.02);
    // split in z at 12.5, 25 and 37.5 mm: the falling grains migrate down into the lower
    // rank's sub-domain
    run(4, "1,1,4", &b("s"), 0, &b("four"), 0.02);
    let serial = state(&b("one"), 4);
    let start = state(&b("s"), 0);
    // grains from above z = 12.5 mm have crossed the z split
    let crossed = start
        .iter()
        .zip(&serial)
        .filter(|(a, b)| a.r.z > 0.0125 && b.r.z < 0.0125)
        .count();
    let top = |ps: &[DemParticle]| ps.iter().map(|p| p.r.z).fold(0.0, f64::max);
    assert!(
        crossed > 50,
        "only {crossed} grains crossed z = 12.5 mm (top {} -> {})",
        top(&start),
        top(&serial)
    );
    assert_eq!(serial.len(), 1280);
    // none has gone through the floor z = 0 (the plane, or with PARTICLE_FLOOR the surface of
    // its wall particles)
    let lowest = serial.iter().map(|p| p.r.z).fold(f64::INFINITY, f64::min);
    assert!(lowest > 0.9 * DEM_RADIUS, "lowest grain at z = {lowest}");
    assert!(
        serial.iter().any(|p| p.contacts > 0.0),
        "the bed has landed"
    );
    assert!(state(&b("two"), 4) == serial, "2 ranks differ from 1");
    assert!(state(&b("four"), 4) == serial, "4 ranks differ from 1");
    // the restart of output 2 written by 4 ranks, continued on 2
    run(2, "2,1,1", &b("four"), 2, &b("more"), 0.02);
    assert!(
        state(&b("more"), 4) == serial,
        "4 -> 2 ranks restart differs"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
