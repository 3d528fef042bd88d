//! The commit manifest of an output folder: `.exodyn-set.json`, written last, lists every file
//! of the set with its size and SHA-256. A folder is a *committed set* when the manifest is
//! there and every file it lists has the bytes it records ([`check_committed`]); readers of
//! exodyn's output folders (`exodyn report`, `device --analysis`) trust nothing else.

use std::path::{Path, PathBuf};

use crate::provenance::sha256_hex;

/// File name of the manifest inside a committed output folder.
pub const MANIFEST: &str = ".exodyn-set.json";

/// Version of the manifest format written by this build.
const FORMAT: u32 = 1;

/// One file of a committed set.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ManifestEntry {
    /// Path relative to the folder, `/`-separated.
    pub path: String,
    /// Size in bytes.
    pub bytes: u64,
    /// Lower-case hex SHA-256 of the file's bytes.
    pub sha256: String,
}

/// The manifest of a committed output folder.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Manifest {
    /// Format version (1).
    pub exodyn_set: u32,
    /// exodyn version that wrote the set.
    pub exodyn_version: String,
    /// The files of the set, in the order they were added.
    pub files: Vec<ManifestEntry>,
}

impl Manifest {
    /// The manifest of `files` given as (path relative to the folder, bytes).
    pub fn of<'a>(files: impl IntoIterator<Item = (&'a Path, &'a [u8])>) -> Manifest {
        Manifest {
            exodyn_set: FORMAT,
            exodyn_version: env!("CARGO_PKG_VERSION").to_string(),
            files: files
                .into_iter()
                .map(|(p, b)| ManifestEntry {
                    path: rel_name(p),
                    bytes: b.len() as u64,
                    sha256: sha256_hex(b),
                })
                .collect(),
        }
    }

    /// The manifest as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|_| "{}".into()) // ok: plain data
    }

    /// Whether `name` (relative to the folder, `/`-separated) is one of the set's files.
    pub fn lists(&self, name: &str) -> bool {
        self.files.iter().any(|f| f.path == name)
    }
}

/// `p` (relative to the folder) as the manifest writes it: components joined by `/`.
pub(crate) fn rel_name(p: &Path) -> String {
    p.components().map(|c| c.as_os_str().to_string_lossy()).collect::<Vec<_>>().join("/")
}

/// Why a folder is not a committed output set.
#[derive(Debug, thiserror::Error)]
pub enum SetError {
    /// No manifest: the run that wrote the folder did not finish, or it is not exodyn's.
    #[error(
        "{0} is not a complete exodyn output folder: it has no {MANIFEST} (the run that wrote it was interrupted, or it predates it); rerun the command that made it"
    )]
    NoManifest(PathBuf),
    /// The manifest cannot be read or parsed.
    #[error("{path}: the output manifest cannot be read ({why}); rerun the command that made it")]
    BadManifest {
        /// The manifest file.
        path: PathBuf,
        /// What is wrong with it.
        why: String,
    },
    /// A listed file is missing or differs from what the manifest records.
    #[error(
        "{path} is not the file its output set committed ({why}); the folder was changed after the run: rerun the command that made it"
    )]
    Changed {
        /// The file.
        path: PathBuf,
        /// Missing, other size or other SHA-256.
        why: String,
    },
}

/// Reads the manifest of folder `dir` without checking the files.
pub fn read_manifest(dir: &Path) -> Result<Manifest, SetError> {
    let path = dir.join(MANIFEST);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(SetError::NoManifest(dir.to_path_buf()));
        }
        Err(e) => return Err(SetError::BadManifest { path, why: e.to_string() }),
    };
    serde_json::from_str(&text).map_err(|e| SetError::BadManifest { path, why: e.to_string() })
}

/// Checks that `dir` is a committed output set: its manifest is there and every file it lists
/// has the recorded size and SHA-256. Returns the manifest. Cost: one read of each listed file.
pub fn check_committed(dir: &Path) -> Result<Manifest, SetError> {
    let m = read_manifest(dir)?;
    for f in &m.files {
        check_file(dir, f)?;
    }
    Ok(m)
}

/// Checks the one file `name` (relative to `dir`) against the committed manifest of `dir`,
/// and returns its bytes: an error when the folder is not committed, the file is not in its
/// set, or it was changed. Readers that use only some files of a set call this per file.
pub fn read_committed(dir: &Path, name: &str) -> Result<Vec<u8>, SetError> {
    let m = read_manifest(dir)?;
    let Some(f) = m.files.iter().find(|f| f.path == name) else {
        return Err(SetError::Changed {
            path: dir.join(name),
            why: "not listed in the folder's manifest".into(),
        });
    };
    check_file(dir, f)
}

fn check_file(dir: &Path, f: &ManifestEntry) -> Result<Vec<u8>, SetError> {
    let path = dir.join(&f.path);
    let bytes = std::fs::read(&path).map_err(|e| SetError::Changed {
        path: path.clone(),
        why: format!("cannot read it: {e}"),
    })?;
    if bytes.len() as u64 != f.bytes {
        return Err(SetError::Changed {
            path,
            why: format!("{} bytes, the manifest records {}", bytes.len(), f.bytes),
        });
    }
    if sha256_hex(&bytes) != f.sha256 {
        return Err(SetError::Changed { path, why: "other SHA-256 than recorded".into() });
    }
    Ok(bytes)
}
