//! Bad inputs give one clear error naming the file and the fix, and touch no existing file.

mod common;

use common::*;
use sphdem_io::naming;
use std::fs;
use std::path::Path;
use taylor_green::Case;

fn small() -> Case {
    Case {
        nx: 10,
        maxtime: 0.02,
        outstep: 2,
        ..Default::default()
    }
}

/// Every file in `dir` with its contents.
fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<_> = fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    files.sort();
    files
}

#[test]
fn missing_input_names_the_file_and_setup() {
    let dir = fresh_dir("missing");
    let msg = run_tg(&base(&dir, "nothing"), 0, &base(&dir, "out"))
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("nothingRestart00000_00.vtu not found"),
        "{msg}"
    );
    assert!(msg.contains("run ./setup"), "{msg}");
    assert!(snapshot(&dir).is_empty(), "files were created");
}

#[test]
fn unknown_step_lists_the_available_ones() {
    let dir = fresh_dir("step");
    let init = base(&dir, "tg");
    setup(&init, &small()).unwrap();
    let before = snapshot(&dir);
    let msg = run_tg(&init, 7, &base(&dir, "out"))
        .unwrap_err()
        .to_string();
    assert!(msg.contains("no restart at step 7"), "{msg}");
    assert!(msg.contains("restarts exist for steps 0"), "{msg}");
    assert_eq!(snapshot(&dir), before);
}

#[test]
fn corrupt_and_truncated_restarts_are_reported() {
    let dir = fresh_dir("corrupt");
    let init = base(&dir, "tg");
    setup(&init, &small()).unwrap();
    let restart = naming::restart_vtu(&init, 0, 0);
    let good = fs::read(&restart).unwrap();

    fs::write(&restart, b"this is not a VTK file").unwrap();
    let msg = run_tg(&init, 0, &base(&dir, "out"))
        .unwrap_err()
        .to_string();
    assert!(msg.contains("tgRestart00000_00.vtu"), "{msg}");
    assert!(msg.contains("not a valid sphdem VTU file"), "{msg}");

    fs::write(&restart, &good[..good.len() - 5000]).unwrap();
    let msg = run_tg(&init, 0, &base(&dir, "out2"))
        .unwrap_err()
        .to_string();
    assert!(msg.contains("truncated"), "{msg}");
    // nothing was written for either run
    assert!(!naming::globals(&base(&dir, "out"), 0).exists());
    assert!(!naming::globals(&base(&dir, "out2"), 0).exists());
}

#[test]
fn output_may_not_overwrite_the_input_or_an_earlier_run() {
    let dir = fresh_dir("overwrite");
    let init = base(&dir, "tg");
    setup(&init, &small()).unwrap();
    let before = snapshot(&dir);
    let msg = run_tg(&init, 0, &init).unwrap_err().to_string();
    assert!(msg.contains("would overwrite the input"), "{msg}");
    let msg = run_tg(&init, 0, &format!("{init}Restart"))
        .unwrap_err()
        .to_string();
    assert!(msg.contains("would overwrite the input"), "{msg}");
    assert_eq!(snapshot(&dir), before);

    let out = base(&dir, "out");
    run_tg(&init, 0, &out).unwrap();
    let after_first = snapshot(&dir);
    let msg = run_tg(&init, 0, &out).unwrap_err().to_string();
    assert!(
        msg.contains("already holds a run") && msg.contains("--overwrite"),
        "{msg}"
    );
    assert_eq!(snapshot(&dir), after_first);

    // setup refuses to replace its own files without --force
    let msg = setup(&init, &small()).unwrap_err().to_string();
    assert!(msg.contains("--force"), "{msg}");
    assert_eq!(snapshot(&dir), after_first);
}

#[test]
fn bad_parameters_are_named() {
    let dir = fresh_dir("params");
    let case = Case {
        maxtime: -1.0,
        ..small()
    };
    let msg = setup(&base(&dir, "tg"), &case).unwrap_err().to_string();
    assert!(msg.contains("MAXTIME = -1"), "{msg}");
    assert!(snapshot(&dir).is_empty());
}

#[test]
fn a_kernel_wider_than_the_box_is_refused() {
    let dir = fresh_dir("tiny");
    let case = Case { nx: 4, ..small() };
    let init = base(&dir, "tg");
    setup(&init, &case).unwrap();
    let msg = run_tg(&init, 0, &base(&dir, "out"))
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("kernel support") && msg.contains("more particles"),
        "{msg}"
    );
}
