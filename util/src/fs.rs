//! Writing files so that a reader never sees half of one.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// A file that could not be written: its path and the OS error.
#[derive(Debug)]
pub struct WriteError {
    /// The file to be written.
    pub path: PathBuf,
    /// What the OS said.
    pub error: std::io::Error,
}

impl std::fmt::Display for WriteError {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(f, "cannot write {}: {}", self.path.display(), self.error)
    }
}

// The OS error is in the message, so it is not also given as the source
// (an error chain would print it twice).
impl std::error::Error for WriteError {}

/// Writes `bytes` to `path` through a temporary file in the same directory
/// (`temp_path`), synced to disk before a rename puts it in place, so a reader
/// (or a run resumed after a crash) never sees a half-written file. The
/// directory is created if need be; a write that fails (a full disk, say)
/// removes what it left of its temporary file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    let tmp = temp_path(path);
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let written = fs::create_dir_all(dir)
        .and_then(|_| fs::File::create(&tmp))
        .and_then(|mut f| f.write_all(bytes).and_then(|_| f.sync_all()))
        .and_then(|_| fs::rename(&tmp, path));
    written.map_err(|error| {
        let _ = fs::remove_file(&tmp); // what is left of it, if anything
        WriteError { path: path.to_path_buf(), error }
    })
}

/// The temporary name a file is written under before its rename: its name
/// with `.tmp` added, in its own directory.
pub fn temp_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().map(|n| n.to_os_string()).unwrap_or_default();
    name.push(".tmp");
    path.with_file_name(name)
}
