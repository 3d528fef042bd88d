//! Atomic file output: write to `.<name>.tmp-<pid>-<n>` in the same folder, `fsync`, then
//! rename (never over an existing file without `force`), then `fsync` the folder.

use std::io::Write;
use std::path::{Path, PathBuf};

/// Why an output could not be written.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// The target exists and overwriting was not allowed.
    #[error("{0} already exists; pass --force to overwrite it")]
    Exists(PathBuf),
    /// The same file was given twice to one [`crate::OutputSet`].
    #[error("{0} is written twice by this run (a bug: please report it)")]
    Duplicate(PathBuf),
    /// An I/O error while writing or renaming.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file that was being written.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
}

/// Writes `bytes` to `path` atomically. Fails with [`WriteError::Exists`] when `path` exists
/// and `force` is false. Parent folders are created when missing.
pub fn write_atomic(path: &Path, bytes: &[u8], force: bool) -> Result<(), WriteError> {
    let mut set = crate::OutputSet::new(force);
    set.add(path, bytes)?;
    set.commit().map(|_| ())
}

/// Writes `bytes` durably (`fsync`) to the temporary file of `path` (`.<name>.tmp-<pid>-<n>` in
/// the same folder, created with its parents when missing) and returns that file's path; on an error
/// the temporary file is removed.
pub(crate) fn write_temporary(path: &Path, bytes: &[u8]) -> Result<PathBuf, WriteError> {
    let io = |source| WriteError::Io { path: path.to_path_buf(), source };
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(io)?;
    }
    let tmp = crate::publish::temporary_name(path, "tmp");
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()
    })();
    match result {
        Ok(()) => Ok(tmp),
        Err(source) => {
            let _ = std::fs::remove_file(&tmp);
            Err(io(source))
        }
    }
}
