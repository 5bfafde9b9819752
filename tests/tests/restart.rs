//! A run split in two by a restart is bit-identical to the uninterrupted run.

mod common;

use common::*;
use sphdem_io::naming;
use sphdem_io::vtk::Vtu;
use taylor_green::Case;

#[test]
fn restarted_run_is_bit_identical() {
    let dir = fresh_dir("restart");
    // 20 outputs over t ∈ [0, 0.2], a restart every 10 outputs
    let case = Case {
        nx: 20,
        maxtime: 0.2,
        outstep: 20,
        ..Default::default()
    };
    let init = base(&dir, "tg");
    setup(&init, &case).unwrap();
    let whole = base(&dir, "whole");
    let report = run_tg(&init, 0, &whole).unwrap();
    assert_eq!(report.last_output, 20);
    // continue from output 10 of the uninterrupted run
    let second = base(&dir, "second");
    run_tg(&whole, 10, &second).unwrap();

    let a = Vtu::read(&naming::restart_vtu(&whole, 20, 0)).unwrap();
    let b = Vtu::read(&naming::restart_vtu(&second, 20, 0)).unwrap();
    assert_eq!(a.points, b.points, "positions differ");
    assert_eq!(a.point_data.len(), b.point_data.len());
    for (x, y) in a.point_data.iter().zip(&b.point_data) {
        assert_eq!(x, y, "array {} differs", x.name);
    }
    for name in ["TIME", "STEP", "DT"] {
        assert_eq!(a.field(name), b.field(name), "{name} differs");
    }
    // and the particles did move: the state at 20 is not the state at 10
    let c = Vtu::read(&naming::restart_vtu(&whole, 10, 0)).unwrap();
    assert_ne!(a.points, c.points);
    std::fs::remove_dir_all(&dir).unwrap();
}
