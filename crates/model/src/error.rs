//! Validation errors of a model.

/// Why a [`crate::ModelSpec`] (or one of its parts) was rejected. Each variant names the
/// segment, joint or frame at fault and says what to change.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// The model has no segment.
    #[error("the model has no segment (hint: add at least one segment attached to the world)")]
    Empty,
    /// A segment names a parent that is not a segment of the model.
    #[error(
        "segment `{segment}`: parent `{parent}` is not a segment of the model (hint: check the spelling, or leave the parent empty to attach it to the world)"
    )]
    UnknownParent {
        /// The segment whose parent is missing.
        segment: String,
        /// The parent name it gives.
        parent: String,
    },
    /// The parent links form a cycle, so these segments never reach the world.
    #[error(
        "segments {segments:?} form a cycle of parents and never reach the world (hint: one of them must be attached to the world or to a segment outside the cycle)"
    )]
    Cycle {
        /// Segments on or behind the cycle.
        segments: Vec<String>,
    },
    /// Two items of the same kind share a name.
    #[error(
        "duplicate {kind} name `{name}` (hint: names of segments, joints, frames and DOFs must be unique)"
    )]
    DuplicateName {
        /// "segment", "joint", "frame" or "DOF".
        kind: &'static str,
        /// The repeated name.
        name: String,
    },
    /// A segment has a negative mass.
    #[error(
        "segment `{segment}`: mass {mass} kg is negative (hint: masses are in kg and must be >= 0)"
    )]
    NegativeMass {
        /// The segment.
        segment: String,
        /// The mass given [kg].
        mass: f64,
    },
    /// The inertia matrix is not symmetric.
    #[error(
        "segment `{segment}`: inertia matrix is not symmetric (hint: give Ixy, Ixz, Iyz once, they fill both triangles)"
    )]
    InertiaNotSymmetric {
        /// The segment.
        segment: String,
    },
    /// The inertia about the centre of mass has a negative principal moment.
    #[error(
        "segment `{segment}`: inertia about the centre of mass is not positive definite (principal moments {principal:?} kg m²) (hint: check signs of the products of inertia; zero inertia is allowed only as a point mass)"
    )]
    InertiaNotPositiveDefinite {
        /// The segment.
        segment: String,
        /// Principal moments [kg m²], ascending.
        principal: [f64; 3],
    },
    /// The principal moments violate the triangle inequality `I1 + I2 >= I3`.
    #[error(
        "segment `{segment}`: principal moments {principal:?} kg m² violate the triangle inequality I1 + I2 >= I3 (no physical body has them) (hint: check units and the centre-of-mass reference)"
    )]
    InertiaTriangleInequality {
        /// The segment.
        segment: String,
        /// Principal moments [kg m²], ascending.
        principal: [f64; 3],
    },
    /// A joint axis has (near) zero length.
    #[error(
        "joint `{joint}`: axis has zero length (hint: give a non-zero direction; it is normalised)"
    )]
    ZeroAxis {
        /// The joint.
        joint: String,
    },
    /// A number is NaN or infinite.
    #[error("{item}: field `{field}` is not a finite number")]
    NonFinite {
        /// The item (e.g. "segment `thigh`").
        item: String,
        /// The field (e.g. "com").
        field: String,
    },
    /// A frame is fixed on a segment that does not exist.
    #[error("frame `{frame}`: segment `{segment}` is not a segment of the model")]
    UnknownFrameSegment {
        /// The frame.
        frame: String,
        /// The segment name it gives.
        segment: String,
    },
    /// A natural cubic spline's knots are unusable.
    #[error(
        "joint `{joint}`: spline {reason} (hint: give at least 2 knots with strictly increasing x, as many y as x)"
    )]
    InvalidSpline {
        /// The joint (empty when the spline was built on its own).
        joint: String,
        /// What is wrong.
        reason: String,
    },
    /// A custom joint's axis refers to a coordinate it does not have.
    #[error(
        "joint `{joint}`: transform axis uses coordinate {index} but the joint has {count} coordinates"
    )]
    BadCoordinate {
        /// The joint.
        joint: String,
        /// The coordinate index used.
        index: usize,
        /// The number of coordinates.
        count: usize,
    },
    /// The number of coordinate names does not fit the joint kind.
    #[error(
        "joint `{joint}`: {given} coordinate names given but a {kind} joint has {expected} DOFs"
    )]
    CoordinateCount {
        /// The joint.
        joint: String,
        /// Joint kind name.
        kind: &'static str,
        /// Names given.
        given: usize,
        /// DOFs of the kind.
        expected: usize,
    },
    /// A joint is otherwise malformed.
    #[error("joint `{joint}`: {reason}")]
    InvalidJoint {
        /// The joint.
        joint: String,
        /// What is wrong.
        reason: String,
    },
}
