//! C3D files (c3d.org): reader for all three processor types and both storage formats, and a
//! writer (Intel, reals).
//!
//! [`read_c3d`] returns a [`C3dFile`]: the [`Trial`](crate::Trial) in the file's units, the raw
//! parameter groups, the header, and a list of warnings for everything the reader had to
//! assume (missing POINT:UNITS or ANALOG:RATE, inconsistent counts). Malformed files give a
//! [`C3dError`] naming the byte offset, parameter or frame.

pub mod bytes;
pub mod error;
pub mod params;
pub mod reader;
pub mod writer;

pub use bytes::Processor;
pub use error::C3dError;
pub use params::{Group, ParamData, Parameter, Parameters};
pub use reader::{C3dFile, Header, read_c3d, read_c3d_bytes};
pub use writer::{write_c3d, write_c3d_bytes};
