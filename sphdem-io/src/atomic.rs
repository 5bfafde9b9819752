//! Durable write-to-temporary-then-rename: readers never see a half-written file, and a power
//! cut never leaves an empty or missing one.
//!
//! The bytes go to `name.tmp`, which is flushed to disk (`fsync`) before it is renamed over
//! `name`; the directory is synced after the rename, so the new name is on disk too. Without the
//! first sync a file system may commit the rename before the data (an empty file after a crash);
//! without the second the rename itself may be lost (the old file, or none, after a crash).

use crate::IoError;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The temporary file `write_atomic` writes before renaming: `path` with `.tmp` appended.
fn temporary(path: &Path) -> PathBuf {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    PathBuf::from(tmp)
}

/// Flush the directory holding `path` to disk, so that a rename into it survives a crash.
fn sync_parent(path: &Path) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    fs::File::open(dir)?.sync_all()
}

/// Write `bytes` to `path` durably and atomically: to `path.tmp`, synced to disk, renamed over
/// `path`, then the directory synced. On failure `path` keeps its old content (if it had one) and
/// the temporary file is removed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), IoError> {
    let tmp = temporary(path);
    let written = (|| -> std::io::Result<()> {
        let mut f = fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        fs::rename(&tmp, path)
    })();
    if let Err(e) = written {
        let _ = fs::remove_file(&tmp);
        return Err(IoError::new(path, format!("cannot write: {e}")));
    }
    sync_parent(path).map_err(|e| {
        IoError::new(
            path,
            format!("written, but its directory cannot be synced to disk: {e}"),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh, empty directory under the system's temporary directory.
    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("sphdem-atomic-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn replaces_the_old_file_and_leaves_no_temporary() {
        let dir = scratch("replace");
        let path = dir.join("runRestart00010_00.vtu");
        write_atomic(&path, b"old content").unwrap();
        write_atomic(&path, b"new, longer content").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"new, longer content");
        assert!(!temporary(&path).exists(), "the .tmp file was left behind");
        let names: Vec<_> = fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["runRestart00010_00.vtu"]);
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_failed_write_keeps_the_old_content_and_names_the_file() {
        let dir = scratch("fail");
        let path = dir.join("runGlobals00.dat");
        write_atomic(&path, b"old content").unwrap();
        // the temporary cannot be created: a directory stands in its place
        fs::create_dir(temporary(&path)).unwrap();
        let err = write_atomic(&path, b"new content").unwrap_err().to_string();
        assert!(err.contains("runGlobals00.dat"), "{err}");
        assert!(err.contains("cannot write"), "{err}");
        assert_eq!(fs::read(&path).unwrap(), b"old content");
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_failed_rename_removes_the_temporary() {
        let dir = scratch("rename");
        // a non-empty directory cannot be replaced by a file: the rename fails
        let path = dir.join("out00001.pvtu");
        fs::create_dir_all(path.join("inside")).unwrap();
        let err = write_atomic(&path, b"new content").unwrap_err().to_string();
        assert!(err.contains("out00001.pvtu"), "{err}");
        assert!(!temporary(&path).exists(), "the .tmp file was left behind");
        assert!(path.join("inside").is_dir());
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_bare_file_name_syncs_the_current_directory() {
        assert!(sync_parent(Path::new("no_directory_part.vtu")).is_ok());
    }
}
