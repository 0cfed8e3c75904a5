//! What the binary's end-to-end tests share: paths, temporary
//! directories, and running the binary.
#![allow(dead_code)] // each test binary uses its own share of these

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub const BIN: &str = env!("CARGO_BIN_EXE_drbench");

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

pub fn test_scene(name: &str) -> PathBuf {
    root().join("tests/scenes").join(name)
}

/// A fresh directory for one test, removed when the test ends (pass or fail).
pub struct TmpDir(pub PathBuf);

impl std::ops::Deref for TmpDir {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<Path> for TmpDir {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

impl Drop for TmpDir {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

pub fn tmp_dir(name: &str) -> TmpDir {
    let d = std::env::temp_dir().join(format!("drbench-test-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).unwrap();
    TmpDir(d)
}

pub fn drbench(args: &[&str]) -> Output {
    let out = Command::new(BIN).args(args).current_dir(root()).output().expect("run drbench");
    out
}

pub fn ok(out: &Output) -> String {
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(out.status.success(), "drbench failed:\n{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    stdout
}
