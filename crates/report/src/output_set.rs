//! The outputs of one run written together: each file is written to its temporary name and
//! made durable (`fsync`) on a thread of its own, so the waits for the disk overlap instead of
//! adding up (8 outputs of `exodyn analyze`: one wait instead of eight), and the files are
//! renamed to their real names only once all of them are on disk. If any cannot be written,
//! none is renamed and the temporary files are removed: a failed run leaves the previous
//! outputs as they were.

use std::path::{Path, PathBuf};

use crate::Provenance;
use crate::atomic::{WriteError, write_temporary};

/// Outputs collected during a run and written by [`OutputSet::commit`].
#[derive(Debug, Default)]
pub struct OutputSet {
    force: bool,
    files: Vec<(PathBuf, Vec<u8>)>,
}

impl OutputSet {
    /// An empty set; `force` allows replacing existing files (`--force`).
    pub fn new(force: bool) -> OutputSet {
        OutputSet { force, files: Vec::new() }
    }

    /// Adds a file. Refused at once, before any file is written, when `path` exists and
    /// `force` is false ([`WriteError::Exists`]) or when the set has `path` already.
    pub fn add(
        &mut self,
        path: impl AsRef<Path>,
        bytes: impl Into<Vec<u8>>,
    ) -> Result<(), WriteError> {
        let path = path.as_ref();
        if self.files.iter().any(|(p, _)| p == path) {
            return Err(WriteError::Duplicate(path.to_path_buf()));
        }
        if path.exists() && !self.force {
            return Err(WriteError::Exists(path.to_path_buf()));
        }
        self.files.push((path.to_path_buf(), bytes.into()));
        Ok(())
    }

    /// Number of files added.
    pub fn len(&self) -> usize {
        self.files.len()
    }

    /// Whether no file was added.
    pub fn is_empty(&self) -> bool {
        self.files.is_empty()
    }

    /// Writes every file (temporary name, `fsync`, all in parallel), then renames each to its
    /// name in the order added. Returns the paths written. On an error no file that was not
    /// renamed yet is renamed, and the temporary files are removed.
    pub fn commit(self) -> Result<Vec<PathBuf>, WriteError> {
        let written: Vec<Result<PathBuf, WriteError>> = std::thread::scope(|scope| {
            let jobs: Vec<_> = self
                .files
                .iter()
                .map(|(path, bytes)| {
                    let job = std::thread::Builder::new()
                        .name("output-writer".into())
                        .spawn_scoped(scope, || write_temporary(path, bytes));
                    (path, bytes, job)
                })
                .collect();
            jobs.into_iter()
                .map(|(path, bytes, job)| match job {
                    Ok(job) => job.join().unwrap_or_else(|e| std::panic::resume_unwind(e)),
                    // no thread to be had: write this one here
                    Err(_) => write_temporary(path, bytes),
                })
                .collect()
        });
        let mut temporaries = Vec::with_capacity(written.len());
        let mut first_error = None;
        for r in written {
            match r {
                Ok(tmp) => temporaries.push(tmp),
                Err(e) => {
                    first_error.get_or_insert(e);
                }
            }
        }
        if let Some(e) = first_error {
            for tmp in &temporaries {
                let _ = std::fs::remove_file(tmp);
            }
            return Err(e);
        }
        let mut out = Vec::with_capacity(self.files.len());
        for (k, ((path, _), tmp)) in self.files.iter().zip(&temporaries).enumerate() {
            if let Err(source) = std::fs::rename(tmp, path) {
                for tmp in temporaries.iter().skip(k) {
                    let _ = std::fs::remove_file(tmp);
                }
                return Err(WriteError::Io { path: path.clone(), source });
            }
            out.push(path.clone());
        }
        Ok(out)
    }
}

/// Writes a file and its provenance sidecar `<path>.json` as one [`OutputSet`] (both or
/// neither); returns the sidecar's path.
pub fn write_with_sidecar(
    path: &Path,
    bytes: impl Into<Vec<u8>>,
    prov: &Provenance,
    force: bool,
) -> Result<PathBuf, WriteError> {
    // appended to the OS string: a path that is not UTF-8 keeps its bytes
    let mut name = path.as_os_str().to_os_string();
    name.push(".json");
    let sidecar = PathBuf::from(name);
    let mut set = OutputSet::new(force);
    set.add(path, bytes)?;
    set.add(&sidecar, prov.to_json())?;
    set.commit()?;
    Ok(sidecar)
}
