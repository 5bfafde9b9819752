//! Errors that name the file, what is wrong, and how to fix it.

use std::fmt;
use std::path::{Path, PathBuf};

/// A file could not be read or written.
#[derive(Debug, Clone, PartialEq)]
pub struct IoError {
    /// The file.
    pub path: PathBuf,
    /// What went wrong (and, where possible, what to do).
    pub message: String,
}

impl IoError {
    /// An error about `path`.
    pub fn new(path: &Path, message: impl Into<String>) -> Self {
        IoError {
            path: path.to_path_buf(),
            message: message.into(),
        }
    }
}

impl fmt::Display for IoError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path.display(), self.message)
    }
}

impl std::error::Error for IoError {}
