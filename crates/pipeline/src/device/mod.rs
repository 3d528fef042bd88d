//! Assistive-device requirements from joint angles and moments (`exodyn device`; seeds 000,
//! 002, 004; docs/theory/device.md).
//!
//! Inputs are tables (CSV with `time` first, or OpenSim STO/MOT; columns matched by name,
//! [`table`]), an `exodyn analyze` output folder with a side ([`window`]) or, for
//! [`uncertainty`], a states CSV or a coordinates STO/MOT. Angles carry their unit (an
//! STO/MOT's `inDegrees` header, a CSV in rad unless told degrees) and are converted to SI
//! before the analysis. Each analysis returns its CSV text(s) and provenance; the caller
//! writes them (e.g. [`exodyn_report::write_with_sidecar`]).
//!
//! Files import only downwards: `table` ← `window` ← the analyses.

pub mod actuator;
pub mod balance_study;
pub mod demo;
pub mod passive;
pub mod prosthesis;
pub mod stage_peaks;
pub mod table;
pub mod uncertainty;
pub mod window;
