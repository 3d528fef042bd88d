//! Output writing and reports. `report` consumes results; it never recomputes them.
//!
//! - [`write_atomic`]: every output file is written to a temporary name and renamed, so an
//!   interrupted run never leaves a half-written file under the real name (CONVENTIONS.md).
//! - [`OutputSet`]: the several outputs of one run written together, their `fsync`s in
//!   parallel, published all or none even under `kill -9` (a folder set renamed into place in
//!   one step, with a commit manifest), never over an existing output without `--force`, even
//!   when two runs race.
//! - [`check_committed`]: whether a folder is a committed output set (readers of exodyn's
//!   output folders trust nothing else).
//! - [`Provenance`]: the header every output carries (exodyn version, command line, input files
//!   with their SHA-256, units, filter settings, sign conventions).
//! - [`svg`]: a dependency-free SVG line-plot writer (axes, ±SD bands, legend, markers).
//! - [`html`]: a self-contained HTML page (inline CSS and SVG, no scripts, no network).
//! - [`gait_report`]: the gait report of an `exodyn analyze` folder (cycles.csv, summary.json).

pub mod atomic;
pub mod conventions;
pub mod gait_report;
pub mod html;
pub mod manifest;
pub mod output_set;
pub mod provenance;
pub mod publish;
pub mod svg;

pub use atomic::{WriteError, write_atomic};
pub use gait_report::{GaitReportInputs, ReportError, builtin_normative, gait_report, pool_curves};
pub use manifest::{MANIFEST, Manifest, SetError, check_committed, read_committed};
pub use output_set::{OutputSet, sidecar_json, sidecar_matches, write_with_sidecar};
pub use provenance::Provenance;
