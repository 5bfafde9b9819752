//! The Poiseuille channel under `mpirun` (build with `--features mpi`): no-slip mirror walls on 2
//! ranks, cut across the channel (each rank owns one wall and its mirror ghosts) and along it (both
//! ranks own a stretch of both walls, and the mirror images of the ghosts from the other rank
//! fill the corners). The runs must be bit-identical to the serial one (see taylor_green's MPI
//! tests for why that is the bound).
#![cfg(feature = "mpi")]

use poiseuille::custom_constants::{BODY_FORCE, VISCOSITY};
use poiseuille::exact_velocity;
use sphdem_core::diagnostics::compare_by_tag;
use sphdem_io::restart::read_restart_all;
use sphdem_mpi::launcher::{mpirun, succeed};
use std::path::Path;
use std::process::Command;

const SETUP: &str = env!("CARGO_BIN_EXE_poiseuille-setup");
const RUN: &str = env!("CARGO_BIN_EXE_poiseuille-run");

fn check(mut command: Command) {
    if let Err(e) = succeed(&mut command, std::time::Duration::from_secs(300)) {
        panic!("{e}");
    }
}

#[test]
fn walls_on_two_ranks_match_the_serial_run() {
    let dir = std::env::temp_dir().join(format!("sphdem-mpi-walls-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let base = |name: &str| dir.join(name).to_string_lossy().into_owned();
    let init = base("channel");
    let mut setup = Command::new(SETUP);
    setup.arg(&init);
    check(setup);
    // outputs every 0.1; to t = 0.2, about 100 steps, while the flow spreads in from the walls
    let run = |ranks: usize, split: &str, out: &str| {
        let mut c = mpirun(ranks, 1, Path::new(RUN));
        c.args([
            &init,
            "0",
            out,
            "--quiet",
            "--maxtime",
            "0.2",
            "--split",
            split,
        ]);
        check(c);
    };
    let serial = base("serial");
    run(1, "1,1", &serial);
    let mut reference =
        read_restart_all::<glam::DVec2, sphdem_core::particle::Particle<glam::DVec2>>(&serial, 2)
            .unwrap();
    reference.particles.sort_by_key(|p| p.tag);
    let t = reference.globals.time;
    // the flow has started (accuracy against the series is tests/tests/poiseuille.rs's job)
    let exact = exact_velocity(0.5, t, BODY_FORCE, VISCOSITY);
    let umax = reference
        .particles
        .iter()
        .map(|p| p.v.x)
        .fold(0.0, f64::max);
    assert!(
        umax > 0.9 * exact && exact > 0.1,
        "u_max {umax} against {exact}"
    );
    for split in ["1,2", "2,1"] {
        let out = base(&format!("split{}", split.replace(',', "x")));
        run(2, split, &out);
        let mut r =
            read_restart_all::<glam::DVec2, sphdem_core::particle::Particle<glam::DVec2>>(&out, 2)
                .unwrap();
        assert_eq!(r.globals, reference.globals);
        assert!(
            r.particles.iter().all(|p| (0.0..=1.0).contains(&p.r.y)),
            "a particle left the channel"
        );
        let dev = compare_by_tag(&reference.particles, &r.particles).unwrap();
        r.particles.sort_by_key(|p| p.tag);
        assert!(
            r.particles == reference.particles,
            "split {split}: not bit-identical ({dev:?})"
        );
    }
}
