//! The editable, named description of a model.

use crate::{JointKind, Model, ModelError, Pose, Vec3};

/// An editable model: segments by name, each attached to its parent or to the world.
/// [`ModelSpec::compile`] turns it into an immutable [`Model`].
#[derive(Debug, Clone, PartialEq)]
pub struct ModelSpec {
    /// Model name (for messages and output headers).
    pub name: String,
    /// Gravitational acceleration in the world frame [m/s²], e.g. (0, −9.80665, 0) for
    /// OpenSim's y-up convention.
    pub gravity: Vec3,
    /// Segments in any order (compile sorts them parent before child).
    pub segments: Vec<SegmentSpec>,
    /// Named frames fixed on segments.
    pub frames: Vec<FrameSpec>,
    /// Named sets of holonomic constraints (contacts, couplings, loops) the dynamics can
    /// impose ([`crate::ConstraintSetSpec`]); not part of the compiled tree.
    pub constraint_sets: Vec<crate::ConstraintSetSpec>,
}

/// A rigid segment (body) and the joint that attaches it to its parent.
#[derive(Debug, Clone, PartialEq)]
pub struct SegmentSpec {
    /// Unique segment name.
    pub name: String,
    /// Name of the parent segment, or `None` for the world (ground).
    pub parent: Option<String>,
    /// The joint between the parent (or world) and this segment.
    pub joint: JointSpec,
    /// Mass [kg], >= 0.
    pub mass: f64,
    /// Centre of mass in the segment frame [m].
    pub com: Vec3,
    /// Inertia tensor about the centre of mass, in the segment frame's axes [kg m²];
    /// symmetric, positive definite (or zero for a point mass), principal moments obeying the
    /// triangle inequality.
    pub inertia: crate::Mat3,
}

/// A joint: its kind and where its two frames sit.
///
/// The joint has a *parent frame* P fixed on the parent segment and a *child frame* C fixed on
/// this segment; the joint kind moves C relative to P (`P_X_C(q)`). Then the segment's pose in
/// its parent is `parent_X_segment(q) = parent_to_joint · P_X_C(q) · child_to_joint⁻¹`
/// (OpenSim's `PhysicalOffsetFrame`s of a joint; URDF's joint `origin` is `parent_to_joint`
/// with `child_to_joint` the identity).
#[derive(Debug, Clone, PartialEq)]
pub struct JointSpec {
    /// Unique joint name; 1-DOF joints give their DOF this name.
    pub name: String,
    /// The kind of motion.
    pub kind: JointKind,
    /// Placement of the joint parent frame P in the parent segment's frame (or the world).
    pub parent_to_joint: Pose,
    /// Placement of the joint child frame C in this segment's frame.
    pub child_to_joint: Pose,
    /// Optional DOF names overriding the defaults (empty: defaults, see the crate docs); if
    /// given, one per velocity DOF. For a custom joint they are its coordinates' names and
    /// define how many coordinates it has.
    pub coordinates: Vec<String>,
}

impl JointSpec {
    /// A joint with both frames at the segment origins and default DOF names.
    pub fn new(name: impl Into<String>, kind: JointKind) -> Self {
        JointSpec {
            name: name.into(),
            kind,
            parent_to_joint: Pose::identity(),
            child_to_joint: Pose::identity(),
            coordinates: Vec::new(),
        }
    }

    /// Sets the placement of the joint in the parent segment.
    pub fn at(mut self, parent_to_joint: Pose) -> Self {
        self.parent_to_joint = parent_to_joint;
        self
    }

    /// Sets the placement of the joint in the child segment.
    pub fn in_child(mut self, child_to_joint: Pose) -> Self {
        self.child_to_joint = child_to_joint;
        self
    }

    /// Sets the DOF (coordinate) names.
    pub fn with_coordinates<S: Into<String>>(mut self, names: impl IntoIterator<Item = S>) -> Self {
        self.coordinates = names.into_iter().map(Into::into).collect();
        self
    }
}

/// What a named frame is for. Only informative: every frame is a pose fixed on a segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FrameKind {
    /// A motion-capture marker.
    Marker,
    /// A contact point (e.g. heel, toe).
    Contact,
    /// An actuator or device attachment point.
    Attachment,
    /// Anything else (sensor, joint centre, ...).
    #[default]
    Other,
}

/// A named frame fixed on a segment.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameSpec {
    /// Unique frame name.
    pub name: String,
    /// Segment it is fixed on.
    pub segment: String,
    /// Its placement in the segment frame (position in m).
    pub pose: Pose,
    /// What it is for.
    pub kind: FrameKind,
}

impl ModelSpec {
    /// An empty model with the given name and gravity [m/s²].
    pub fn new(name: impl Into<String>, gravity: Vec3) -> Self {
        ModelSpec {
            name: name.into(),
            gravity,
            segments: Vec::new(),
            frames: Vec::new(),
            constraint_sets: Vec::new(),
        }
    }

    /// Adds a segment attached to `parent` (`None`: the world). Returns `self` for chaining.
    #[allow(clippy::too_many_arguments)]
    pub fn segment(
        &mut self,
        name: impl Into<String>,
        parent: Option<&str>,
        joint: JointSpec,
        mass: f64,
        com: Vec3,
        inertia: crate::Mat3,
    ) -> &mut Self {
        self.segments.push(SegmentSpec {
            name: name.into(),
            parent: parent.map(str::to_string),
            joint,
            mass,
            com,
            inertia,
        });
        self
    }

    /// Adds a frame fixed on `segment` at position `position` [m] (axes aligned with the
    /// segment's).
    pub fn frame(
        &mut self,
        name: impl Into<String>,
        segment: &str,
        position: Vec3,
        kind: FrameKind,
    ) -> &mut Self {
        self.frames.push(FrameSpec {
            name: name.into(),
            segment: segment.into(),
            pose: Pose::from_translation(position),
            kind,
        });
        self
    }

    /// Validates and compiles into an immutable [`Model`]; see [`ModelError`] for what is
    /// rejected.
    pub fn compile(&self) -> Result<Model, ModelError> {
        crate::compile::compile(self)
    }
}
