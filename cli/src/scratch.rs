//! Files for the unit tests, in a temporary directory that is removed when the test drops it.

use std::path::PathBuf;

use tempfile::TempDir;

/// A file `name` holding `contents`, in a fresh temporary directory; keep the directory alive
/// while the file is used.
pub fn scratch_file(name: &str, contents: &str) -> (TempDir, PathBuf) {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let path = dir.path().join(name);
    std::fs::write(&path, contents).expect("a writable temporary directory");
    (dir, path)
}
