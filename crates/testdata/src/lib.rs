//! Locates the project's shared validation data (`../shared/data` beside the repository).
//!
//! Tests read public reference data only through [`data_dir`] or [`require`]. When the folder
//! is missing, a test fails if the `CI` environment variable is set (CI always has the data), and
//! elsewhere it is skipped with a message saying so. See `CONVENTIONS.md`, "Data in tests".

use std::path::{Path, PathBuf};

/// The `shared/data` folder, found by walking up from this crate's manifest directory
/// (or from `EXODYN_SHARED_DATA` when set). `None` when it is not there.
pub fn data_dir() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("EXODYN_SHARED_DATA") {
        let p = PathBuf::from(p);
        return p.is_dir().then_some(p);
    }
    let mut dir: Option<&Path> = Some(Path::new(env!("CARGO_MANIFEST_DIR")));
    while let Some(d) = dir {
        let candidate = d.join("shared").join("data");
        if candidate.join("SOURCES.md").is_file() {
            return Some(candidate);
        }
        dir = d.parent();
    }
    None
}

/// The path of `relative` inside the shared data folder, or `None` when the folder is absent
/// outside CI (the caller returns early: the test is skipped, with a message on stderr).
///
/// # Panics
/// When running under CI (`CI` set) and the folder or the file is missing: CI must have the data,
/// so a missing file there is a real failure, not a skip.
pub fn require(relative: &str) -> Option<PathBuf> {
    let in_ci = std::env::var_os("CI").is_some();
    match data_dir() {
        Some(dir) => {
            let p = dir.join(relative);
            if p.exists() {
                Some(p)
            } else if in_ci {
                panic!("shared data file {} is missing under CI", p.display()); // ok: test helper
            } else {
                eprintln!("skipped: shared data file {} not found", p.display());
                None
            }
        }
        None if in_ci => {
            let from = env!("CARGO_MANIFEST_DIR");
            panic!("shared/data not found under CI (walked up from {from})"); // ok: test helper
        }
        None => {
            eprintln!("skipped: shared/data not found; test needs {relative}");
            None
        }
    }
}
