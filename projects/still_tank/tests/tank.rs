//! The still tank at CI size (20 particles deep, t = 40√(H/g)): the lowest fluid layer's
//! pressure within 1 % of ρg times its depth and the largest speed below 1e-3 √(gH) after the
//! start-up (the first quarter of the run), every fluid particle inside the tank; and the
//! setup's one-line errors.

use sphdem_io::naming;
use sphdem_io::vtk::Vtu;
use std::process::Command;
use still_tank::custom_constants::{psep, TANK_WIDTH};
use still_tank::tank_errors;

const NX: usize = 20;

fn fresh_dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("sphdem-still-tank-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn succeed(c: &mut Command) {
    let out = c.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn the_water_stays_at_rest_with_the_hydrostatic_pressure() {
    let dir = fresh_dir("rest");
    let b = |n: &str| dir.join(n).to_string_lossy().into_owned();
    succeed(Command::new(env!("CARGO_BIN_EXE_still_tank-setup")).args([&b("t"), "--nx", "20"]));
    succeed(Command::new(env!("CARGO_BIN_EXE_still_tank-run")).args([
        &b("t"),
        "0",
        &b("o"),
        "--quiet",
    ]));
    let (mut worst_p, mut worst_v) = (0.0f64, 0.0f64);
    for k in 25..=100 {
        let vtu = Vtu::read(&naming::output_vtu(&b("o"), k, 0)).unwrap();
        let r = vtu.points.as_ref().unwrap().values.to_f64();
        let array = |name: &str| vtu.point_array(name).unwrap().values.to_f64();
        let (iam, v, press) = (array("iam"), array("v"), array("press"));
        let (p, speed) = tank_errors(&r, &v, &iam, &press, psep(NX));
        (worst_p, worst_v) = (worst_p.max(p.abs()), worst_v.max(speed));
        let inside = r
            .chunks(3)
            .zip(&iam)
            .all(|(r, &kind)| kind != 0.0 || (r[0] > 0.0 && r[0] < TANK_WIDTH && r[1] > 0.0));
        assert!(inside, "output {k}: a fluid particle is in a wall");
    }
    // measured 0.12 % and 2.4e-4 √(gH)
    assert!(
        worst_p < 0.01,
        "the lowest layer's pressure is {:.3} % off",
        100.0 * worst_p
    );
    assert!(
        worst_v < 1e-3,
        "a fluid particle moves at {worst_v:.2e} √(gH)"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn too_few_particles_is_one_line() {
    let dir = fresh_dir("few");
    let out = Command::new(env!("CARGO_BIN_EXE_still_tank-setup"))
        .args([&*dir.join("t").to_string_lossy(), "--nx", "4"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("--nx 4") && err.contains("at least 8"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
