//! The coupled run under `mpirun` (build with `--features mpi`): the settling grain on 1, 2 and
//! 4 ranks bit-identical, and restarts (on the same number of ranks, and written by 4 ranks
//! continued on 2) bit-identical to the uninterrupted serial run, fluid and grain alike. The
//! grain sits on the x split, so its coupling sums reach across the rank boundary through the
//! ghosts of both species; every sum adds its terms in the canonical order, so the bound is
//! exact equality.
#![cfg(feature = "mpi")]

use glam::DVec3;
use sphdem_core::dem::particle::DemParticle;
use sphdem_core::particle::Particle;
use sphdem_io::restart::read_restart_all;
use sphdem_mpi::launcher::{mpirun, succeed};
use std::path::{Path, PathBuf};
use std::process::Command;

const SETUP: &str = env!("CARGO_BIN_EXE_sediment-setup");
const RUN: &str = env!("CARGO_BIN_EXE_sediment-run");

fn fresh_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sphdem-sediment-mpi-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn check(mut command: Command) {
    if let Err(e) = succeed(&mut command, std::time::Duration::from_secs(300)) {
        panic!("{e}");
    }
}

/// `mpirun -n ranks run input step output --split s`.
fn run(ranks: usize, split: &str, input: &str, step: u64, output: &str) {
    let mut c = mpirun(ranks, 1, Path::new(RUN));
    c.args([
        input,
        &step.to_string(),
        output,
        "--quiet",
        "--split",
        split,
    ]);
    check(c);
}

/// The fluid and the grains of restart `step` of run `base`, by tag.
fn state(base: &str, step: u64) -> (Vec<Particle<DVec3>>, Vec<DemParticle>) {
    let mut fluid = read_restart_all::<DVec3, Particle<DVec3>>(base, step)
        .unwrap()
        .particles;
    fluid.sort_by_key(|p| p.tag);
    let mut grains = read_restart_all::<DVec3, DemParticle>(&format!("{base}Dem"), step)
        .unwrap()
        .particles;
    grains.sort_by_key(|p| p.tag);
    (fluid, grains)
}

#[test]
fn one_two_and_four_ranks_and_restarts_across_them_are_bit_identical() {
    let dir = fresh_dir("settle");
    let b = |n: &str| dir.join(n).to_string_lossy().into_owned();
    // released at 1 ms, run to 4 ms with outputs every 0.2 ms and restarts at 10 and 20
    let mut c = Command::new(SETUP);
    c.arg(b("s")).args([
        "--release",
        "0.001",
        "--maxtime",
        "0.004",
        "--outstep",
        "20",
    ]);
    check(c);
    run(1, "1,1,1", &b("s"), 0, &b("one"));
    run(2, "2,1,1", &b("s"), 0, &b("two"));
    run(4, "2,2,1", &b("s"), 0, &b("four"));
    let serial = state(&b("one"), 20);
    assert_eq!(serial.0.len(), 1500);
    assert_eq!(serial.1.len(), 1);
    let grain = serial.1[0];
    assert!(grain.v.z < -1e-3, "the grain is settling: {}", grain.v);
    assert!(
        grain.fluid.z > 1.0,
        "the fluid holds it up: {}",
        grain.fluid
    );
    assert!(state(&b("two"), 20) == serial, "2 ranks differ from 1");
    assert!(state(&b("four"), 20) == serial, "4 ranks differ from 1");
    // restarts: serial from serial, and 4 ranks' restart of output 10 continued on 2
    run(1, "1,1,1", &b("one"), 10, &b("again"));
    assert!(state(&b("again"), 20) == serial, "serial restart differs");
    run(2, "2,1,1", &b("four"), 10, &b("more"));
    assert!(
        state(&b("more"), 20) == serial,
        "4 -> 2 ranks restart differs"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
