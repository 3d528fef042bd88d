//! Model files: exodyn's TOML format (with Denavit–Hartenberg tables as one way to write a
//! serial chain) and URDF. [`load`] picks the reader by the file's extension.
//!
//! The TOML format is documented with a worked example per joint type in
//! `docs/model-format.md`.

mod constraint_toml;
pub mod dh;
pub mod toml;
pub mod urdf;

use crate::{ModelError, ModelSpec};
use std::path::{Path, PathBuf};

/// A model read from a file, with notes on what the reader skipped or assumed.
#[derive(Debug, Clone)]
pub struct ModelFile {
    /// The model as read.
    pub spec: ModelSpec,
    /// Human-readable notes (elements skipped, defaults assumed); empty when none.
    pub notes: Vec<String>,
    /// Coordinate couplings (TOML `[[coupling]]`, `.osim` `CoordinateCouplerConstraint`).
    pub couplings: Vec<crate::CouplingSpec>,
}

/// Why a model file was rejected. Every variant names the file; parse errors name the line.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The file could not be read.
    #[error("cannot read model file {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file's extension names no format exodyn reads.
    #[error(
        "{path}: unknown model file type (hint: exodyn reads .toml (exodyn's format), .urdf and .osim)"
    )]
    UnknownFormat {
        /// The file.
        path: PathBuf,
    },
    /// The file is not well-formed, or a field is missing or has the wrong type.
    #[error("{path}:{line}:{column}: {message}")]
    Syntax {
        /// The file.
        path: PathBuf,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// What is wrong and what to do.
        message: String,
    },
    /// An OpenSim model was rejected (the error names the element and line).
    #[error(transparent)]
    Osim(#[from] crate::osim::OsimError),
    /// A coordinate coupling names a coordinate the model lacks, or is malformed.
    #[error("{path}: {message}")]
    Coupling {
        /// The file.
        path: PathBuf,
        /// What is wrong (names the coupling and the coordinate).
        message: String,
    },
    /// The file parsed, but the model it describes is invalid.
    #[error("{path}: {source}")]
    Model {
        /// The file.
        path: PathBuf,
        /// The validation error (names the segment, joint or frame).
        source: ModelError,
    },
}

/// Reads a model file, choosing the reader by extension (`.toml`, `.urdf`, `.osim`). The model is
/// validated (compiled once) before it is returned.
pub fn load(path: &Path) -> Result<ModelFile, LoadError> {
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    let text = std::fs::read_to_string(path)
        .map_err(|source| LoadError::Io { path: path.to_path_buf(), source })?;
    let file = match ext.as_str() {
        "toml" => toml::parse(&text, path)?,
        "urdf" | "xml" => urdf::parse(&text, path)?,
        "osim" => {
            let m = crate::osim::parse(&text, &path.display().to_string())?;
            let mut notes = Vec::new();
            let count = |t| m.coordinates.iter().filter(|c| c.motion == t).count();
            use crate::osim::MotionType as T;
            notes.push(format!(
                "OpenSim {} model: {} coordinates ({} rotational, {} translational, {} coupled), in OpenSim's order: {}",
                m.version,
                m.coordinates.len(),
                count(T::Rotational),
                count(T::Translational),
                count(T::Coupled),
                m.coordinates.iter().map(|c| c.name.as_str()).collect::<Vec<_>>().join(", ")
            ));
            let locked: Vec<&str> =
                m.coordinates.iter().filter(|c| c.locked).map(|c| c.name.as_str()).collect();
            if !locked.is_empty() {
                notes.push(format!(
                    "locked coordinates (kept free by exodyn): {}",
                    locked.join(", ")
                ));
            }
            notes.extend(m.skipped_note());
            notes.extend(m.notes.iter().cloned());
            ModelFile { spec: m.spec, notes, couplings: m.couplings }
        }
        _ => return Err(LoadError::UnknownFormat { path: path.to_path_buf() }),
    };
    let model = file
        .spec
        .compile()
        .map_err(|source| LoadError::Model { path: path.to_path_buf(), source })?;
    for c in &file.couplings {
        check_coupling(&model, c)
            .map_err(|message| LoadError::Coupling { path: path.to_path_buf(), message })?;
    }
    Ok(file)
}

/// A coupling must name coordinates of the model, its dependent one among a linear law's terms
/// with a non-zero coefficient, each coordinate once, and no coordinate it names may be the
/// dependent of another coupling (chains are not resolved).
pub fn check_coupling(model: &crate::Model, c: &crate::CouplingSpec) -> Result<(), String> {
    let names = model.q_names();
    let known = |n: &str| names.iter().any(|q| q == n);
    let mut all: Vec<&str> = c.independents();
    all.push(&c.dependent);
    for n in &all {
        if !known(n) {
            return Err(format!(
                "coupling `{}` names coordinate `{n}`, which is not in the model (coordinates: {})",
                c.name,
                names.join(", ")
            ));
        }
    }
    for (i, n) in all.iter().enumerate() {
        if all[..i].contains(n) {
            return Err(format!("coupling `{}` names coordinate `{n}` twice", c.name));
        }
    }
    if let crate::CouplingLaw::Linear { terms, constant } = &c.law {
        match terms.iter().find(|(n, _)| *n == c.dependent) {
            None => {
                return Err(format!(
                    "coupling `{}`: the dependent coordinate `{}` is not among its coordinates",
                    c.name, c.dependent
                ));
            }
            Some((_, a)) if !(a.is_finite() && *a != 0.0) => {
                return Err(format!(
                    "coupling `{}`: the dependent coordinate `{}` has coefficient {a}; it must be non-zero",
                    c.name, c.dependent
                ));
            }
            _ => {}
        }
        if let Some((n, a)) = terms.iter().find(|(_, a)| !a.is_finite()) {
            return Err(format!("coupling `{}`: coefficient of `{n}` is {a}", c.name));
        }
        if !constant.is_finite() {
            return Err(format!("coupling `{}`: constant is {constant}", c.name));
        }
    }
    Ok(())
}

/// Line and column (1-based) of byte `offset` in `text`.
pub(crate) fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text.as_bytes()[..offset];
    let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
    let col = offset - before.iter().rposition(|&b| b == b'\n').map_or(0, |p| p + 1) + 1;
    (line, col)
}
