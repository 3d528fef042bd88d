//! The compiled, immutable model.

use crate::{CustomJoint, FrameKind, Pose, SpatialInertia, Vec3};

macro_rules! id_type {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
        pub struct $name(pub usize);
        impl $name {
            /// The index into the model's corresponding list.
            #[inline]
            pub fn index(self) -> usize {
                self.0
            }
        }
    };
}

id_type!(
    /// Index of a compiled segment (`parent[i] < i`).
    SegmentId
);
id_type!(
    /// Index of a compiled joint; joint `i` attaches segment `i` to its parent.
    JointId
);
id_type!(
    /// Index of a named frame.
    FrameId
);
id_type!(
    /// Index of a DOF (an entry of `v`, `a`, `tau`).
    DofId
);

/// The joint model used by the algorithms (a spec's `Universal` becomes `Custom`; `Fixed`
/// joints between segments are merged away, only a segment welded to the world keeps one).
#[derive(Debug, Clone, PartialEq)]
pub enum JointModel {
    /// Rotation about a unit axis.
    Revolute {
        /// Unit axis in the joint frames.
        axis: Vec3,
    },
    /// Translation along a unit axis.
    Prismatic {
        /// Unit axis in the joint frames.
        axis: Vec3,
    },
    /// Ball joint (quaternion, angular velocity in the child frame).
    Spherical,
    /// Planar joint (x, y, θ) in the joint x–y plane.
    Planar,
    /// Floating base (translation + quaternion; body-frame twist).
    Free,
    /// Welded to the world (no DOF).
    Fixed,
    /// Custom joint (unit axes; coordinates indexed within the joint).
    Custom(Box<CustomJoint>),
}

/// A compiled joint. Joint `i` moves segment `i`'s body frame relative to its parent:
/// `parent_X_body(q) = placement · X_J(q)`, where `X_J` is the joint's child frame in its
/// parent frame and the body frame *is* the joint child frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Joint name.
    pub name: String,
    /// Kind, as used by the algorithms.
    pub model: JointModel,
    /// Joint parent frame in the parent segment's body frame (or in the world) [m].
    pub placement: Pose,
    /// First index of this joint's coordinates in `q`.
    pub q_offset: usize,
    /// First index of this joint's DOFs in `v`.
    pub v_offset: usize,
    /// Number of configuration coordinates.
    pub nq: usize,
    /// Number of DOFs.
    pub nv: usize,
}

/// A compiled segment. Its *body frame* is the child frame of its joint; the frame the spec
/// gave for the segment is at [`Segment::body_to_segment`] in it.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// Segment name.
    pub name: String,
    /// Parent segment (`None`: attached to the world). Always `< self`'s id.
    pub parent: Option<SegmentId>,
    /// Spatial inertia about the body-frame origin, in body axes (includes merged segments).
    pub inertia: SpatialInertia,
    /// The spec's segment frame, placed in the body frame.
    pub body_to_segment: Pose,
}

/// A named frame fixed on a compiled segment.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Frame name.
    pub name: String,
    /// Segment it moves with.
    pub segment: SegmentId,
    /// Placement in that segment's body frame [m].
    pub pose: Pose,
    /// What it is for.
    pub kind: FrameKind,
}

/// A spec segment that was welded (fixed joint) into another and merged away.
#[derive(Debug, Clone, PartialEq)]
pub struct MergedSegment {
    /// The spec segment's name.
    pub name: String,
    /// The compiled segment it was merged into.
    pub segment: SegmentId,
    /// The merged segment's frame in that segment's body frame.
    pub pose: Pose,
}

/// An immutable, validated, indexed model (from [`crate::ModelSpec::compile`]).
///
/// Segments are sorted parent before child (`parent[i] < i`); joint `i` belongs to segment `i`.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    pub(crate) name: String,
    pub(crate) gravity: Vec3,
    pub(crate) segments: Vec<Segment>,
    pub(crate) joints: Vec<Joint>,
    pub(crate) frames: Vec<Frame>,
    pub(crate) merged: Vec<MergedSegment>,
    pub(crate) nq: usize,
    pub(crate) nv: usize,
    pub(crate) q_names: Vec<String>,
    pub(crate) dof_names: Vec<String>,
    pub(crate) dof_joint: Vec<JointId>,
    pub(crate) planar: bool,
}

impl Model {
    /// Model name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Gravitational acceleration in the world frame [m/s²].
    pub fn gravity(&self) -> Vec3 {
        self.gravity
    }

    /// A copy with another gravity vector [m/s²] (e.g. from `--gravity`).
    pub fn with_gravity(&self, gravity: Vec3) -> Model {
        Model { gravity, ..self.clone() }
    }

    /// Number of compiled segments.
    pub fn n_segments(&self) -> usize {
        self.segments.len()
    }

    /// Segments, parents first.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// Joints; joint `i` attaches segment `i`.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// Named frames.
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// Spec segments merged into others by fixed joints.
    pub fn merged_segments(&self) -> &[MergedSegment] {
        &self.merged
    }

    /// Length of the configuration vector `q`.
    pub fn nq(&self) -> usize {
        self.nq
    }

    /// Number of DOFs: length of `v`, `a`, `tau`.
    pub fn nv(&self) -> usize {
        self.nv
    }

    /// Names of the configuration coordinates, in `q` order (see the crate docs).
    pub fn q_names(&self) -> &[String] {
        &self.q_names
    }

    /// Names of the DOFs, in `v` order (see the crate docs).
    pub fn dof_names(&self) -> &[String] {
        &self.dof_names
    }

    /// The joint a DOF belongs to.
    pub fn dof_joint(&self, dof: DofId) -> Option<JointId> {
        self.dof_joint.get(dof.0).copied()
    }

    /// Parent of segment `i` (`None` for the world or an unknown id).
    #[inline]
    pub fn parent(&self, i: SegmentId) -> Option<SegmentId> {
        self.segments.get(i.0).and_then(|s| s.parent)
    }

    /// True when every joint moves in the world x–y plane (revolute about ±z, prismatic in
    /// x–y, planar, welded roots; all placements rotate about z only): the planar fast path of
    /// the dynamics applies.
    pub fn is_planar(&self) -> bool {
        self.planar
    }

    /// Looks a compiled segment up by name (merged segments: [`Model::segment_frame`]).
    pub fn segment_id(&self, name: &str) -> Option<SegmentId> {
        self.segments.iter().position(|s| s.name == name).map(SegmentId)
    }

    /// Looks a joint up by name.
    pub fn joint_id(&self, name: &str) -> Option<JointId> {
        self.joints.iter().position(|j| j.name == name).map(JointId)
    }

    /// Looks a frame up by name.
    pub fn frame_id(&self, name: &str) -> Option<FrameId> {
        self.frames.iter().position(|f| f.name == name).map(FrameId)
    }

    /// Looks a DOF up by name.
    pub fn dof_id(&self, name: &str) -> Option<DofId> {
        self.dof_names.iter().position(|n| n == name).map(DofId)
    }

    /// Index in `q` of a configuration coordinate, by name.
    pub fn q_index(&self, name: &str) -> Option<usize> {
        self.q_names.iter().position(|n| n == name)
    }

    /// Where a spec segment's frame is: its compiled segment and its pose in that body frame
    /// (works for compiled and merged segments alike).
    pub fn segment_frame(&self, name: &str) -> Option<(SegmentId, Pose)> {
        if let Some(i) = self.segment_id(name) {
            return self.segments.get(i.0).map(|s| (i, s.body_to_segment));
        }
        self.merged.iter().find(|m| m.name == name).map(|m| (m.segment, m.pose))
    }

    /// Total mass [kg].
    pub fn total_mass(&self) -> f64 {
        self.segments.iter().map(|s| s.inertia.mass).sum()
    }

    /// The neutral configuration: zeros, identity quaternions.
    pub fn neutral_q(&self) -> Vec<f64> {
        let mut q = vec![0.0; self.nq];
        for j in &self.joints {
            match j.model {
                JointModel::Spherical => q[j.q_offset] = 1.0,
                JointModel::Free => q[j.q_offset + 3] = 1.0,
                _ => {}
            }
        }
        q
    }

    /// Normalises the quaternions in `q` in place (a zero quaternion becomes the identity).
    /// Does nothing if `q` has the wrong length.
    pub fn normalize_q(&self, q: &mut [f64]) {
        if q.len() != self.nq {
            return;
        }
        for j in &self.joints {
            let o = match j.model {
                JointModel::Spherical => j.q_offset,
                JointModel::Free => j.q_offset + 3,
                _ => continue,
            };
            let n = (q[o] * q[o] + q[o + 1] * q[o + 1] + q[o + 2] * q[o + 2] + q[o + 3] * q[o + 3])
                .sqrt();
            if n > 0.0 && n.is_finite() {
                for v in &mut q[o..o + 4] {
                    *v /= n;
                }
            } else {
                q[o..o + 4].copy_from_slice(&[1.0, 0.0, 0.0, 0.0]);
            }
        }
    }
}
