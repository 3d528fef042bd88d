//! Errors of the C3D reader and writer.

use std::path::PathBuf;

/// Why a C3D file could not be read or written. Every variant names where in the file
/// (byte offset, parameter or frame) the problem is, and what to do about it.
#[derive(Debug, thiserror::Error)]
pub enum C3dError {
    /// The file could not be opened or read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The file ends before a structure the header promises.
    #[error(
        "truncated C3D: {what} needs bytes {offset}..{end} but the file has {len} bytes; \
         the file was cut short (re-export or re-copy it)"
    )]
    Truncated {
        /// What was being read.
        what: String,
        /// Byte offset where it starts.
        offset: usize,
        /// Byte offset where it would end.
        end: usize,
        /// File length in bytes.
        len: usize,
    },
    /// A header field (first 512-byte block) has an impossible value.
    #[error("bad C3D header: {field} at byte {offset} is {value}: {reason}")]
    Header {
        /// Field name.
        field: &'static str,
        /// Byte offset of the field.
        offset: usize,
        /// The value found.
        value: String,
        /// Why it is rejected, with a hint.
        reason: String,
    },
    /// A parameter record is malformed.
    #[error("bad C3D parameter {name} (record at byte {offset}): {reason}")]
    Parameter {
        /// `GROUP:NAME`, or the record name when the group is unknown.
        name: String,
        /// Byte offset of the record.
        offset: usize,
        /// Why it is rejected.
        reason: String,
    },
    /// A parameter the data layout depends on has an impossible value.
    #[error("C3D parameter {name} is {value}: {reason}")]
    Value {
        /// `GROUP:NAME`.
        name: String,
        /// The value found.
        value: String,
        /// Why it is rejected, with a hint.
        reason: String,
    },
    /// A sample holds a value that cannot be a measurement (NaN or infinite in a float file).
    #[error(
        "C3D {what} at frame {frame} (byte {offset}) is {value}; the data section is corrupt \
         (re-export the trial)"
    )]
    BadSample {
        /// "marker LABEL" or "analog channel LABEL".
        what: String,
        /// Frame number as the file counts it (first frame = `first_frame`).
        frame: usize,
        /// Byte offset of the value.
        offset: usize,
        /// The value (e.g. "NaN").
        value: String,
    },
    /// The trial cannot be written as C3D.
    #[error("cannot write C3D: {0}")]
    Write(String),
    /// An error in a named file.
    #[error("{path}: {source}")]
    InFile {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        source: Box<C3dError>,
    },
}

impl C3dError {
    /// Attaches a file name.
    pub fn in_file(self, path: impl Into<PathBuf>) -> Self {
        C3dError::InFile { path: path.into(), source: Box::new(self) }
    }
}
