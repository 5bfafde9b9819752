//! The porous block under `mpirun` (build with `--features mpi`): split across x through the
//! block, 2 ranks give the serial run bit for bit, fluid and grains alike. The block's
//! acceleration is a sum over all its grains, which the ranks share; it is added on a
//! fixed-point grid (`halo::exact_sum`), so it does not depend on which rank holds which grain.
#![cfg(feature = "mpi")]

use glam::DVec3;
use sphdem_core::dem::particle::DemParticle;
use sphdem_core::particle::Particle;
use sphdem_io::restart::particles_by_tag;
use sphdem_mpi::launcher::{mpirun, succeed};
use std::path::Path;
use std::process::Command;

const SETUP: &str = env!("CARGO_BIN_EXE_porous_block-setup");
const RUN: &str = env!("CARGO_BIN_EXE_porous_block-run");

fn check(mut command: Command) {
    if let Err(e) = succeed(&mut command, std::time::Duration::from_secs(600)) {
        panic!("{e}");
    }
}

/// The fluid and the grains of restart `step` of run `base`, by tag.
fn state(base: &str, step: u64) -> (Vec<Particle<DVec3>>, Vec<DemParticle>) {
    (
        particles_by_tag::<DVec3, Particle<DVec3>>(base, step).unwrap(),
        particles_by_tag::<DVec3, DemParticle>(&format!("{base}Dem"), step).unwrap(),
    )
}

#[test]
fn the_block_on_two_ranks_is_bit_identical_to_one() {
    let dir = std::env::temp_dir().join(format!("sphdem-block-mpi-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let b = |n: &str| dir.join(n).to_string_lossy().into_owned();
    // the block test's short column at NX = 10, 1.5 ms past the release
    let maxtime = porous_block::custom_constants::RELEASE_TIME + 0.0015;
    let mut c = Command::new(SETUP);
    c.arg(b("b"))
        .args(["--nx", "10", "--bottom", "3.6e-3", "--outstep", "13"]);
    c.args(["--maxtime", &maxtime.to_string()]);
    check(c);
    for (ranks, split, out) in [(1, "1,1,1", "one"), (2, "2,1,1", "two")] {
        let mut c = mpirun(ranks, 1, Path::new(RUN));
        c.args([&b("b"), "0", &b(out), "--quiet", "--split", split]);
        check(c);
    }
    let (serial, parallel) = (state(&b("one"), 13), state(&b("two"), 13));
    assert!(
        serial.1.len() > 10 && serial.1[0].v.z < 0.0,
        "the block sinks"
    );
    assert!(
        serial.1.iter().all(|g| g.v == serial.1[0].v),
        "one velocity"
    );
    assert!(
        parallel.1 == serial.1,
        "the grains on 2 ranks differ from 1"
    );
    assert!(
        parallel.0 == serial.0,
        "the fluid on 2 ranks differs from 1"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
