//! `sphdem new-project` copies a project under a new crate name and refuses bad requests.

use std::process::Command;

#[test]
fn copies_and_renames_a_project() {
    let tmp = std::env::temp_dir().join(format!("sphdem-newproject-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    let src = tmp.join("taylor_green");
    std::fs::create_dir_all(src.join("src/bin")).unwrap();
    let here = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../projects/taylor_green");
    for f in ["Cargo.toml", "src/bin/run.rs", "setup"] {
        std::fs::copy(here.join(f), src.join(f)).unwrap();
    }
    std::fs::write(src.join("out00001_00.vtu"), b"output").unwrap();
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_sphdem"))
            .args(args)
            .arg("--projects")
            .arg(&tmp)
            .output()
            .unwrap()
    };
    assert!(run(&["new-project", "demo"]).status.success());
    let dst = tmp.join("demo");
    let toml = std::fs::read_to_string(dst.join("Cargo.toml")).unwrap();
    assert!(
        toml.contains("name = \"demo\"") && toml.contains("name = \"demo-run\""),
        "{toml}"
    );
    let run_rs = std::fs::read_to_string(dst.join("src/bin/run.rs")).unwrap();
    assert!(run_rs.contains("use demo::") && !run_rs.contains("taylor_green"));
    assert!(
        !dst.join("out00001_00.vtu").exists(),
        "run outputs are not copied"
    );
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(dst.join("setup"))
            .unwrap()
            .permissions()
            .mode();
        assert!(mode & 0o111 != 0, "launcher stays executable");
    }
    let again = run(&["new-project", "demo"]);
    assert_eq!(again.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&again.stderr).contains("exists"));
    let bad = run(&["new-project", "Demo-2"]);
    assert!(String::from_utf8_lossy(&bad.stderr).contains("not a valid project name"));
    std::fs::remove_dir_all(&tmp).unwrap();
}
