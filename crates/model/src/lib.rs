//! Rigid multibody models: an editable, named [`ModelSpec`] compiled to an immutable, indexed
//! [`Model`].
//!
//! - [`ModelSpec`] holds segments (bodies) by name, each attached to its parent (or the world) by
//!   a [`JointSpec`], and named frames (markers, contacts, attachment points) fixed on segments.
//! - [`ModelSpec::compile`] validates the spec ([`ModelError`]), merges segments welded by
//!   [`JointKind::Fixed`] into their parents, sorts segments so that `parent[i] < i`, and assigns
//!   configuration (`q`, length `nq`) and velocity (`v`, length `nv`) indices.
//!
//! # Units
//! SI throughout: m, kg, kg m², rad, s. Inertias are about the segment's centre of mass, in the
//! segment's frame.
//!
//! # DOF order and names
//! Joints are taken in compiled segment order (parents before children; among siblings, spec
//! order, depth first). Each joint contributes `nq` configuration and `nv` velocity entries.
//! The velocity entries are the *DOFs*; `v`, `a` and `tau` are indexed by DOF. Names
//! ([`Model::dof_names`], [`Model::q_names`]) are, for a joint named `j` (unless
//! [`JointSpec::coordinates`] gives names):
//!
//! | kind | nq | nv | configuration names | DOF (velocity) names |
//! |---|---|---|---|---|
//! | Revolute, Prismatic | 1 | 1 | `j` | `j` |
//! | Universal | 2 | 2 | `j_1`, `j_2` | same |
//! | Planar | 3 | 3 | `j_tx`, `j_ty`, `j_rz` | same |
//! | Spherical | 4 | 3 | `j_qw`, `j_qx`, `j_qy`, `j_qz` | `j_rx`, `j_ry`, `j_rz` |
//! | Free | 7 | 6 | `j_tx`, `j_ty`, `j_tz`, `j_qw`, `j_qx`, `j_qy`, `j_qz` | `j_tx`, `j_ty`, `j_tz`, `j_rx`, `j_ry`, `j_rz` |
//! | Custom | n | n | `j_1` … `j_n` | same |
//! | Fixed | 0 | 0 | — | — |
//!
//! See [`JointKind`] for what each coordinate means (quaternion order is w, x, y, z; spherical
//! and free velocities are expressed in the child joint frame).

pub mod anthropometry;
pub mod argo;
mod compile;
pub mod constraint_spec;
mod coupling;
mod error;
pub mod format;
mod function;
mod joint;
mod model;
pub mod osim;
pub mod samples;
pub mod scale;
mod spec;

pub use constraint_spec::{Axes, ConstraintSetSpec, ConstraintSpec, FootContact, PointSpec};
pub use coupling::{CouplingLaw, CouplingSpec};
pub use error::ModelError;
pub use format::{LoadError, ModelFile, load};
pub use function::{AxisFunction, NaturalCubicSpline, PiecewiseLinear, SimmSpline};
pub use joint::{CustomJoint, JointKind, TransformAxis};
pub use model::{
    DofId, Frame, FrameId, Joint, JointId, JointModel, MergedSegment, Model, Segment, SegmentId,
};
pub use spec::{FrameKind, FrameSpec, JointSpec, ModelSpec, SegmentSpec};

pub use exodyn_spatial::{Mat3, Pose, Rot3, SpatialInertia, Vec3};
