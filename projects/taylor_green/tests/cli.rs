//! The programs themselves: `--help`, and one `error:` line (no panic) with exit status 1.

use std::process::Command;

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("sphdem-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn help_describes_the_arguments() {
    let out = Command::new(env!("CARGO_BIN_EXE_taylor_green-run"))
        .arg("--help")
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    for word in ["NAME", "STEP", "OUT", "--maxtime", "--overwrite"] {
        assert!(text.contains(word), "run --help lacks {word}:\n{text}");
    }
    let out = Command::new(env!("CARGO_BIN_EXE_taylor_green-setup"))
        .arg("--help")
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("--nx") && text.contains("--re"), "{text}");
}

#[test]
fn missing_input_is_one_line_and_exit_status_1() {
    let dir = tmp("missing");
    let out = Command::new(env!("CARGO_BIN_EXE_taylor_green-run"))
        .current_dir(&dir)
        .args(["nothing", "0", "out"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.starts_with("run: error: nothingRestart00000_00.vtu not found"),
        "{err}"
    );
    assert!(!err.contains("panicked"));
}

#[test]
fn setup_then_run_writes_the_files_of_seed_section_5() {
    let dir = tmp("files");
    let status = Command::new(env!("CARGO_BIN_EXE_taylor_green-setup"))
        .current_dir(&dir)
        .args(["tg", "--nx", "8", "--maxtime", "0.02", "--outstep", "2"])
        .status()
        .unwrap();
    assert!(status.success());
    let status = Command::new(env!("CARGO_BIN_EXE_taylor_green-run"))
        .current_dir(&dir)
        .args(["tg", "0", "out", "--quiet"])
        .status()
        .unwrap();
    assert!(status.success());
    for f in [
        "tgRestart00000_00.vtu",
        "tgGlobals00.dat",
        "tgDomain00.dat",
        "out00000_00.vtu",
        "out00002_00.vtu",
        "out00002.pvtu",
        "outGlobals00.dat",
        "outDomain00.dat",
        "outRestart00002_00.vtu",
        "out.pvd",
    ] {
        assert!(dir.join(f).exists(), "{f} missing");
    }
    // no temporary file is left behind
    for e in std::fs::read_dir(&dir).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.ends_with(".tmp"), "{name}");
    }
    // an unknown flag is a one-line usage error from clap, exit status 2
    let out = Command::new(env!("CARGO_BIN_EXE_taylor_green-run"))
        .current_dir(&dir)
        .args(["tg", "0", "out3", "--bogus"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

/// Started by mpirun on several ranks, a build without MPI stops with one line saying how to
/// rebuild, before touching any file (the launcher's environment is what it sees).
#[cfg(not(feature = "mpi"))]
#[test]
fn several_ranks_without_mpi_support_is_one_line() {
    let dir = tmp("no-mpi");
    for (program, args) in [
        (env!("CARGO_BIN_EXE_taylor_green-setup"), vec!["tg"]),
        (
            env!("CARGO_BIN_EXE_taylor_green-run"),
            vec!["tg", "0", "out"],
        ),
    ] {
        let out = Command::new(program)
            .current_dir(&dir)
            .env("OMPI_COMM_WORLD_SIZE", "2")
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains("2 MPI ranks"), "{err}");
    }
    let out = Command::new(env!("CARGO_BIN_EXE_taylor_green-run"))
        .env("OMPI_COMM_WORLD_SIZE", "2")
        .args(["tg", "0", "out"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&out.stderr).contains("--features mpi"));
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "no file written"
    );
}
