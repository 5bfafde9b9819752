//! The `sphdem` command end to end on the quick cases: `validate poiseuille` and
//! `validate dem_bounce` write their pictures (decoded here), `inspect` reads the restart they
//! leave, and bad input is one clear line, never a panic.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn sphdem(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sphdem"))
        .args(["--threads", "1"])
        .args(args)
        .output()
        .unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sphdem-commands-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Width and height of the PNG at `path`, decoded.
fn png_size(path: &Path) -> (u32, u32) {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    (info.width, info.height)
}

/// Standard error of a failed command: one line, no panic.
fn one_line_error(out: &Output) -> String {
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!err.contains("panicked"), "{err}");
    err
}

#[test]
fn poiseuille_validates_draws_and_its_restart_inspects() {
    let dir = scratch("poiseuille");
    let d = dir.to_str().unwrap();
    let out = sphdem(&["validate", "poiseuille", "--dir", d]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    assert!(text.contains("PASS"), "{text}");
    assert_eq!(
        png_size(&dir.join("poiseuille/poiseuille_profile.png")),
        (1000, 700)
    );

    let run = dir.join("poiseuille/out");
    let out = sphdem(&["inspect", run.to_str().unwrap(), "20"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    for expected in [
        "outRestart00020_00.vtu",
        "step 890",
        "particles 200: 200 fluid (SPH)",
        "pieces 1 (one rank file, _00)",
        "VISCOSITY = 0.1",
        "NDIM = 2",
    ] {
        assert!(text.contains(expected), "no {expected:?} in\n{text}");
    }
    assert!(text.lines().count() <= 24, "more than a screen:\n{text}");

    // a step without a restart names the steps that have one
    let err = one_line_error(&sphdem(&["inspect", run.to_str().unwrap(), "7"]));
    assert!(
        err.contains("outRestart00007_00.vtu not found: no restart at step 7 (restarts exist for steps 10, 20)"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn inspect_refuses_bad_input_in_one_line() {
    let dir = scratch("inspect");
    let missing = dir.join("nothing");
    let err = one_line_error(&sphdem(&["inspect", missing.to_str().unwrap(), "0"]));
    assert!(err.contains("no restart files of"), "{err}");
    assert!(err.contains("run ./setup"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");

    // a file that is not a restart
    std::fs::write(dir.join("junkRestart00000_00.vtu"), b"not xml").unwrap();
    let junk = dir.join("junk");
    let err = one_line_error(&sphdem(&["inspect", junk.to_str().unwrap(), "0"]));
    assert!(err.contains("junkRestart00000_00.vtu"), "{err}");
    assert!(err.contains("not a valid sphdem VTU file"), "{err}");

    // a step that is not a number: clap's usage error
    let err = one_line_error(&sphdem(&["inspect", "x", "seven"]));
    assert!(err.contains("invalid value 'seven'"), "{err}");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn dem_bounce_draws_its_apexes() {
    let dir = scratch("bounce");
    let out = sphdem(&["validate", "dem_bounce", "--dir", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert_eq!(
        png_size(&dir.join("dem_bounce/dem_bounce_apexes.png")),
        (1500, 650)
    );
    // its initial state inspects with the DEM constants and without the fluid's
    let init = dir.join("dem_bounce/bounce");
    let out = sphdem(&["inspect", init.to_str().unwrap(), "0"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    for expected in [
        "particles 1: 1 DEM grains",
        "DEM_K = ",
        "DEM_DT = ",
        "left out",
    ] {
        assert!(text.contains(expected), "no {expected:?} in\n{text}");
    }
    // (whole names: DEMGAMMA is the DEM's)
    for fluid_only in ["GAMMA", "SPSOUND", "VISCOSITY"] {
        assert!(
            !text.split_whitespace().any(|w| w == fluid_only),
            "{fluid_only} in\n{text}"
        );
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn options_a_case_cannot_use_are_refused_clearly() {
    let err = one_line_error(&sphdem(&["validate", "taylor_green", "--maxtime", "3"]));
    assert!(err.contains("--maxtime is for lid_driven_cavity"), "{err}");
    let err = one_line_error(&sphdem(&[
        "bench",
        "taylor_green",
        "--options",
        "--dim",
        "3",
    ]));
    assert!(err.contains("--dim 3 is for `bench taylor_green`"), "{err}");
    let err = one_line_error(&sphdem(&["bench", "dem_settling", "--dim", "3"]));
    assert!(err.contains("bench --dim is for taylor_green"), "{err}");
    let err = one_line_error(&sphdem(&["bench", "taylor_green", "--dim", "4"]));
    assert!(err.contains("invalid value '4'"), "{err}");
}

#[test]
fn bench_options_writes_a_row_of_finite_numbers_per_combination() {
    let dir = scratch("options");
    let out = sphdem(&[
        "bench",
        "taylor_green",
        "--options",
        "--nx",
        "16",
        "--maxtime",
        "0.02",
        "--dir",
        dir.to_str().unwrap(),
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    let csv = std::fs::read_to_string(dir.join("bench_options_taylor_green.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    // 3 kernels × 3 viscosities × δ-SPH off and on × corrected gradient off and on
    assert_eq!(rows.len(), 36, "{csv}");
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for row in &rows {
        assert_eq!(row[column("outcome")], "ok", "{row:?}");
        assert_eq!(row[column("nx")], "16");
        assert_eq!(row[column("particles")], "256");
        for name in ["seconds", "particle_steps_per_s", "error"] {
            let x: f64 = row[column(name)].parse().unwrap();
            assert!(x.is_finite() && x >= 0.0, "{name} = {x} in {row:?}");
        }
        assert!(row[column("steps")].parse::<u64>().unwrap() > 0);
    }
    let kernels = ["cubic spline", "Wendland C2", "quintic spline"];
    for kernel in kernels {
        assert_eq!(
            rows.iter()
                .filter(|r| r[column("kernel")] == kernel)
                .count(),
            12,
            "{kernel}: {csv}"
        );
    }
    assert_eq!(
        png_size(&dir.join("bench_options_taylor_green.png")),
        (1000, 700)
    );
    std::fs::remove_dir_all(dir).unwrap();
}
