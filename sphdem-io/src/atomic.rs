//! Write-to-temporary-then-rename, so readers never see a half-written file.

use crate::IoError;
use std::fs;
use std::io::Write;
use std::path::Path;

/// Write `bytes` to `path` atomically: to `path.tmp` first, then rename over `path`.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), IoError> {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = std::path::PathBuf::from(tmp);
    let result = (|| -> std::io::Result<()> {
        let mut f = fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_data()?;
        fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = fs::remove_file(&tmp);
        IoError::new(path, format!("cannot write: {e}"))
    })
}
