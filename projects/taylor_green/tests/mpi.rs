//! Taylor–Green under `mpirun` (build with `--features mpi`): the same run on 1, 2 and 4 ranks
//! with every split, a restart continued on another number of ranks, and a uniform flow that
//! carries many particles across rank boundaries in every step.
//!
//! The bound is none: every neighbour sum adds its terms in one canonical order (by tag, then
//! position; `ParticleData::rebuild`), the ghosts' positions are computed by the same sequence of
//! transforms whatever the split, and the reductions that steer the run (timestep, rebuild
//! trigger) are minima and maxima, so a run is bit-identical on any number of ranks. Before the
//! canonical order the splits differed from the serial run by |Δv| ≈ 2e-14 after 57 steps (as
//! much as a 2.5e-16 shift of the start positions), growing to 1e-9 by t = 0.16 through the
//! instability of the start lattice: exact equality is the only bound that stays meaningful.
#![cfg(feature = "mpi")]

use sphdem_core::diagnostics::compare_by_tag;
use sphdem_io::restart::read_restart_all;
use sphdem_io::{naming, vtk::Vtu};
use sphdem_mpi::launcher::{mpirun, output_within, succeed};
use std::path::{Path, PathBuf};
use std::process::Command;

const SETUP: &str = env!("CARGO_BIN_EXE_taylor_green-setup");
const RUN: &str = env!("CARGO_BIN_EXE_taylor_green-run");

fn fresh_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sphdem-mpi-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn base(dir: &Path, name: &str) -> String {
    dir.join(name).to_string_lossy().into_owned()
}

fn check(mut command: Command) {
    if let Err(e) = succeed(&mut command, std::time::Duration::from_secs(300)) {
        panic!("{e}");
    }
}

fn setup(name: &str, extra: &[&str]) {
    let mut c = Command::new(SETUP);
    c.arg(name).args(["--nx", "40"]).args(extra);
    check(c);
}

/// `mpirun -n ranks run input step output --maxtime t [--split s]`.
fn run(ranks: usize, split: Option<&str>, input: &str, step: u64, output: &str, maxtime: f64) {
    let mut c = mpirun(ranks, 1, Path::new(RUN));
    c.args([input, &step.to_string(), output, "--quiet"])
        .args(["--maxtime", &maxtime.to_string()]);
    if let Some(s) = split {
        c.args(["--split", s]);
    }
    check(c);
}

/// The sorted tags of output `k` of `out`, from all `ranks` files.
fn output_tags(out: &str, k: u64, ranks: usize) -> Vec<i64> {
    let mut tags: Vec<i64> = (0..ranks)
        .flat_map(|r| {
            let vtu = Vtu::read(&naming::output_vtu(out, k, r)).unwrap();
            match &vtu.point_array("tag").unwrap().values {
                sphdem_io::vtk::Values::I64(t) => t.clone(),
                other => panic!("tag is {}", other.type_name()),
            }
        })
        .collect();
    tags.sort_unstable();
    tags
}

fn assert_same_state(a: &str, b: &str, step: u64) {
    let sorted = |base: &str| {
        let mut r = read_restart_all::<glam::DVec2, sphdem_core::particle::Particle<glam::DVec2>>(
            base, step,
        )
        .unwrap();
        r.particles.sort_by_key(|p| p.tag);
        r
    };
    let (ra, rb) = (sorted(a), sorted(b));
    assert_eq!(ra.globals, rb.globals, "{a} and {b}: time, step, dt");
    let dev = compare_by_tag(&ra.particles, &rb.particles).unwrap();
    assert!(
        ra.particles == rb.particles,
        "{a} against {b}: not bit-identical ({dev:?})"
    );
}

#[test]
fn same_run_on_1_2_and_4_ranks_with_every_split() {
    let dir = fresh_dir("splits");
    let init = base(&dir, "tg");
    setup(&init, &[]);
    // outputs every 0.02: four outputs, ~55 steps; the last is a restart
    let serial = base(&dir, "serial");
    run(1, None, &init, 0, &serial, 0.08);
    let serial_tags = output_tags(&serial, 2, 1);
    assert_eq!(serial_tags.len(), 1600);
    for (ranks, split) in [(2, "2,1"), (2, "1,2"), (4, "2,2")] {
        let out = base(&dir, &format!("split{}", split.replace(',', "x")));
        run(ranks, Some(split), &init, 0, &out, 0.08);
        for k in 0..=4 {
            assert_eq!(
                output_tags(&out, k, ranks),
                output_tags(&serial, k, 1),
                "output {k}"
            );
        }
        assert_same_state(&serial, &out, 4);
        // rank 0's Globals file holds the totals; the Domain files the split
        let globals = sphdem_io::globals_file::read_table(&naming::globals(&out, 0)).unwrap();
        assert_eq!(globals.column("n").unwrap().last(), Some(&1600.0));
        for r in 0..ranks {
            assert!(naming::domain(&out, r).exists());
        }
    }
}

#[test]
fn restart_written_on_4_ranks_continues_on_2_and_1() {
    let dir = fresh_dir("restart");
    let init = base(&dir, "tg");
    setup(&init, &[]);
    // the reference: one rank, to output 2 (a restart), then on from it to output 4
    let serial_first = base(&dir, "serial_first");
    run(1, None, &init, 0, &serial_first, 0.04);
    let serial_second = base(&dir, "serial_second");
    run(1, None, &serial_first, 2, &serial_second, 0.08);
    let first = base(&dir, "first");
    run(4, None, &init, 0, &first, 0.04);
    assert_same_state(&serial_first, &first, 2);
    for ranks in [2, 1] {
        let second = base(&dir, &format!("second{ranks}"));
        run(ranks, None, &first, 2, &second, 0.08);
        assert_same_state(&serial_second, &second, 4);
    }
}

#[test]
fn uniform_flow_through_rank_boundaries_loses_and_duplicates_nothing() {
    let dir = fresh_dir("advect");
    let init = base(&dir, "tg");
    // U = 3 along both axes: by t = 0.08 about half of the particles have crossed a boundary of the
    // 2×2 split (sub-domains 0.5 wide), some fifty in every rebuild; by t = 0.3 each has moved 0.9
    // along each axis, so every particle has crossed at least two
    setup(&init, &["--advect", "3"]);
    let serial = base(&dir, "serial");
    run(1, None, &init, 0, &serial, 0.08);
    let out = base(&dir, "four");
    run(4, Some("2,2"), &init, 0, &out, 0.08);
    assert_same_state(&serial, &out, 4);
    let more = base(&dir, "more");
    run(4, Some("2,2"), &out, 4, &more, 0.3);
    let serial_more = base(&dir, "serial_more");
    run(1, None, &serial, 4, &serial_more, 0.3);
    assert_same_state(&serial_more, &more, 15);
    let all: Vec<i64> = (1..=1600).collect();
    for k in 0..=4 {
        assert_eq!(output_tags(&out, k, 4), all, "output {k}");
    }
    for k in 4..=15 {
        assert_eq!(output_tags(&more, k, 4), all, "output {k}");
    }
    // rank 0 owns other particles at the end than at the start
    let tags = |out: &str, k| {
        Vtu::read(&naming::output_vtu(out, k, 0))
            .unwrap()
            .point_array("tag")
            .unwrap()
            .values
            .clone()
    };
    assert_ne!(tags(&out, 0), tags(&more, 15));
}

/// A bad split, or sub-domains narrower than the kernel's reach, stop every rank with one line
/// (printed once, by rank 0) that names the fix.
#[test]
fn impossible_splits_are_one_clear_line() {
    let dir = fresh_dir("bad-split");
    let init = base(&dir, "tg");
    // nx = 16: h = 0.125, reach 0.3 > the 0.25 of four sub-domains along x
    let mut c = Command::new(SETUP);
    c.arg(&init).args(["--nx", "16"]);
    check(c);
    for (ranks, split, expected) in [(2, "3,1", "product"), (4, "4,1", "fewer ranks")] {
        let mut c = mpirun(ranks, 1, Path::new(RUN));
        c.args([&init, "0", &base(&dir, "out"), "--split", split]);
        let out = output_within(&mut c, std::time::Duration::from_secs(120)).unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success());
        let ours: Vec<&str> = err
            .lines()
            .filter(|l| l.starts_with("run: error:"))
            .collect();
        assert_eq!(ours.len(), 1, "{err}");
        assert!(ours[0].contains(expected), "{err}");
    }
}
