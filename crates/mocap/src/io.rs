//! Reading and writing motion files by extension, and the error type of the text formats
//! (TRC, MOT/STO, CSV).
//!
//! Every parse error names the file and the 1-based line, says what was wrong and what to do.

use std::path::{Path, PathBuf};

/// Why a text motion file (TRC, MOT, STO, CSV) could not be read or written.
#[derive(Debug, thiserror::Error)]
pub enum FormatError {
    /// The file could not be opened or read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A line of the file does not follow the format.
    #[error("{path}:{line}: {message} ({hint})")]
    Parse {
        /// The file (or the name given to text read from memory).
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What was wrong.
        message: String,
        /// What to do about it.
        hint: &'static str,
    },
    /// The data to be written is inconsistent (e.g. a row has the wrong number of values).
    #[error("cannot write {what}: {message}")]
    Invalid {
        /// What was being written.
        what: String,
        /// What is inconsistent.
        message: String,
    },
    /// The file's extension names no format exodyn knows, or one not supported for this use.
    #[error("{path}: {message}")]
    Unsupported {
        /// The file.
        path: PathBuf,
        /// Which formats are supported.
        message: String,
    },
}

impl FormatError {
    /// A parse error at `line` (1-based) of `path`.
    pub(crate) fn parse(
        path: &Path,
        line: usize,
        message: impl Into<String>,
        hint: &'static str,
    ) -> Self {
        FormatError::Parse { path: path.to_path_buf(), line, message: message.into(), hint }
    }
}

/// Reads a whole text file; invalid UTF-8 is replaced (labels are ASCII in practice).
pub(crate) fn read_text(path: &Path) -> Result<String, FormatError> {
    let bytes = std::fs::read(path)
        .map_err(|source| FormatError::Io { path: path.to_path_buf(), source })?;
    Ok(match String::from_utf8(bytes) {
        Ok(s) => s,
        Err(e) => String::from_utf8_lossy(e.as_bytes()).into_owned(),
    })
}

/// Parses one numeric field. Accepts `nan`, `NaN`, `-nan(ind)`, `inf` as OpenSim and MATLAB
/// write them.
pub(crate) fn parse_f64(field: &str) -> Option<f64> {
    let f = field.trim();
    if let Ok(v) = f.parse::<f64>() {
        return Some(v);
    }
    let lower = f.to_ascii_lowercase();
    let body = lower.trim_start_matches(['-', '+']);
    if body.starts_with("nan") {
        Some(f64::NAN)
    } else if body.starts_with("inf") || body == "1.#inf" {
        Some(if lower.starts_with('-') { f64::NEG_INFINITY } else { f64::INFINITY })
    } else if body.starts_with("1.#ind") || body.starts_with("1.#qnan") {
        Some(f64::NAN)
    } else {
        None
    }
}

/// Formats a value so that it reads back exactly (shortest round-trip representation);
/// NaN is written `NaN`. Very large or small magnitudes use exponent notation.
pub(crate) fn format_f64(v: f64, out: &mut String) {
    use std::fmt::Write;
    if v.is_nan() {
        out.push_str("NaN");
    } else if v == 0.0 || (1e-5..1e16).contains(&v.abs()) || v.is_infinite() {
        let _ = write!(out, "{v}"); // ok: writing to a String cannot fail
    } else {
        let _ = write!(out, "{v:e}"); // ok: writing to a String cannot fail
    }
}

/// The file formats exodyn reads and writes, chosen by extension (case-insensitive).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// C3D binary motion capture.
    C3d,
    /// OpenSim/Motion Analysis marker trajectories.
    Trc,
    /// OpenSim motion (coordinates, external loads).
    Mot,
    /// OpenSim storage.
    Sto,
    /// Comma-separated values, header row, `time` first.
    Csv,
}

impl Format {
    /// The format named by the extension of `path`.
    pub fn from_path(path: &Path) -> Result<Format, FormatError> {
        let ext =
            path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase()).unwrap_or_default();
        match ext.as_str() {
            "c3d" => Ok(Format::C3d),
            "trc" => Ok(Format::Trc),
            "mot" => Ok(Format::Mot),
            "sto" => Ok(Format::Sto),
            "csv" => Ok(Format::Csv),
            _ => Err(FormatError::Unsupported {
                path: path.to_path_buf(),
                message: format!(
                    "unknown extension {ext:?}; exodyn reads and writes .c3d, .trc, .mot, .sto, .csv"
                ),
            }),
        }
    }
}
