//! Output writing. `report` consumes results; it never recomputes them. (SVG plots and the
//! HTML report are not built yet.)
//!
//! - [`write_atomic`]: every output file is written to a temporary name and renamed, so an
//!   interrupted run never leaves a half-written file under the real name (CONVENTIONS.md).
//! - [`OutputSet`]: the several outputs of one run written together, their `fsync`s in
//!   parallel, renamed only once all are on disk.
//! - [`Provenance`]: the header every output carries (exodyn version, command line, input files
//!   with their SHA-256, units, filter settings, sign conventions).

pub mod atomic;
pub mod output_set;
pub mod provenance;

pub use atomic::{WriteError, write_atomic};
pub use output_set::OutputSet;
pub use provenance::Provenance;
