//! Motion-capture trials and the files they come in: C3D, TRC, MOT/STO, CSV; force platforms.
//!
//! Units are converted once, here at the I/O edge: a [`Trial`] read from a file keeps the
//! file's units in [`Trial::point_units`] and [`Trial::to_metres`] gives SI coordinates.

pub mod c3d;
pub mod forceplate;
pub mod trial;

pub use trial::{Analogs, Event, ForcePlate, LengthUnit, Markers, Trial};
