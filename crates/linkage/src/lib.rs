//! Planar linkages: mechanisms described in TOML, Assur-dyad and Newton–Raphson position
//! analysis, velocities and accelerations, kinetostatics (joint reactions and drive torque),
//! the seed 003 Chebyshev–pantograph exoskeleton leg, and link-length synthesis; walking:
//! floating-frame forward dynamics of legged copies of a mechanism with ground contact and
//! strapped human legs ([`walker`], [`contact`], [`terrain`], [`ode`]); link lengths as
//! parameters ([`lengths`]).
//!
//! Theory: docs/theory/linkage.md, docs/theory/walking.md; file format: docs/linkage-format.md.

// `!(x > 0.0)` is used on purpose: it also rejects NaN. Index loops mirror the equations' rows.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

pub mod analysis;
pub mod closed_forms;
pub mod compass;
pub mod constraints;
pub mod contact;
pub mod dyad;
pub mod dyad_block;
pub mod dynamics;
pub mod error;
pub mod format;
pub mod kinematics;
pub mod kinetostatics;
pub mod lengths;
pub mod lu;
pub mod mannequin;
pub mod mechanism;
pub mod ode;
pub mod presets;
pub mod structure;
pub mod sweep;
pub mod synthesis;
pub mod terrain;
pub mod vec2;
pub mod walker;

pub use analysis::Analysis;
pub use error::LinkageError;
pub use format::MechanismSpec;
pub use mechanism::{Branch, Mechanism};
pub use vec2::{Pose2, Vec2};
