//! Joint kinds of a [`crate::ModelSpec`].

use crate::{AxisFunction, Vec3};

/// How a segment moves relative to its parent: the motion of the joint's child frame in the
/// joint's parent frame (see [`crate::JointSpec`] for where these frames are).
///
/// Coordinates (`q`) and velocities (`v`, the DOFs) of each kind, in order:
#[derive(Debug, Clone, PartialEq)]
#[allow(clippy::large_enum_variant)] // specs are few and built once; boxing would only hurt ergonomics
pub enum JointKind {
    /// Rotation by the angle `q` [rad] about `axis` (given in the joint frames, normalised at
    /// compile time; right-hand rule). `v = q̇` [rad/s].
    Revolute {
        /// Rotation axis (non-zero).
        axis: Vec3,
    },
    /// Translation by `q` [m] along `axis` (joint frames, normalised). `v = q̇` [m/s].
    Prismatic {
        /// Translation axis (non-zero).
        axis: Vec3,
    },
    /// Two rotations in sequence: first `q1` [rad] about `axis1`, then `q2` about `axis2`,
    /// where `axis2` is fixed in the frame produced by the first rotation (intrinsic order,
    /// a Hooke joint), so `R = R(axis1, q1) · R(axis2, q2)`. `v = q̇`.
    Universal {
        /// First axis, in the joint parent frame.
        axis1: Vec3,
        /// Second axis, in the intermediate frame.
        axis2: Vec3,
    },
    /// Ball joint: `q` = unit quaternion (w, x, y, z) of the child joint frame in the parent
    /// joint frame (nq = 4); `v` = angular velocity ω [rad/s] of the child expressed in the
    /// child joint frame (nv = 3).
    Spherical,
    /// Planar joint in the x–y plane of the joint frame: `q = (x, y, θ)`, translation (x, y)
    /// [m] in the parent joint frame followed by the rotation θ [rad] about z;
    /// `v = q̇ = (ẋ, ẏ, θ̇)`.
    Planar,
    /// Floating base (6 DOFs): `q = (x, y, z, qw, qx, qy, qz)`, the child joint frame's origin
    /// [m] in the parent joint frame and its orientation as a unit quaternion (nq = 7);
    /// `v = (vx, vy, vz, ωx, ωy, ωz)`, the linear velocity of the child origin [m/s] and the
    /// angular velocity [rad/s], both expressed in the child joint frame (nv = 6), as in
    /// Pinocchio's free-flyer.
    Free,
    /// Welded: no DOF. Merged into the parent segment at compile time (a fixed joint to the
    /// world keeps the segment, without DOF).
    Fixed,
    /// OpenSim's `CustomJoint`: six transform axes, each driven by a function of (at most) one
    /// of the joint's coordinates. nq = nv = number of coordinates; `v = q̇`.
    Custom(CustomJoint),
}

impl JointKind {
    /// Short name of the kind (for messages and `model show`).
    pub fn name(&self) -> &'static str {
        match self {
            JointKind::Revolute { .. } => "revolute",
            JointKind::Prismatic { .. } => "prismatic",
            JointKind::Universal { .. } => "universal",
            JointKind::Spherical => "spherical",
            JointKind::Planar => "planar",
            JointKind::Free => "free",
            JointKind::Fixed => "fixed",
            JointKind::Custom(_) => "custom",
        }
    }

    /// A revolute joint about the z axis (the sagittal-plane hinge of OpenSim gait models).
    pub fn revolute_z() -> Self {
        JointKind::Revolute { axis: Vec3::z() }
    }
}

/// One transform axis of a [`CustomJoint`]: a direction and the function of a coordinate that
/// gives the angle [rad] (rotation axes) or the displacement [m] (translation axes).
#[derive(Debug, Clone, PartialEq)]
pub struct TransformAxis {
    /// Direction (normalised at compile time; must be non-zero unless the function is
    /// constant zero).
    pub axis: Vec3,
    /// Index of the joint coordinate the function takes, or `None` for a constant.
    pub coordinate: Option<usize>,
    /// The function of that coordinate.
    pub function: AxisFunction,
}

impl TransformAxis {
    /// An axis that does not move (`f = 0`).
    pub fn fixed(axis: Vec3) -> Self {
        TransformAxis { axis, coordinate: None, function: AxisFunction::Constant(0.0) }
    }

    /// An axis driven one-to-one by coordinate `k` (`f(q) = q`).
    pub fn coordinate(axis: Vec3, k: usize) -> Self {
        TransformAxis { axis, coordinate: Some(k), function: AxisFunction::identity() }
    }
}

/// OpenSim's `CustomJoint` `SpatialTransform`: the child joint frame is placed in the parent
/// joint frame by
///
/// `R = R(r1.axis, f1) · R(r2.axis, f2) · R(r3.axis, f3)` (each rotation about an axis fixed in
/// the frame produced by the rotations before it), and
/// `p = f4 · t1.axis + f5 · t2.axis + f6 · t3.axis` (translations along axes of the parent
/// joint frame), so the joint transform is `Pose { rot: R, trans: p }`.
#[derive(Debug, Clone, PartialEq)]
pub struct CustomJoint {
    /// The three rotation axes, applied in order.
    pub rotations: [TransformAxis; 3],
    /// The three translation axes.
    pub translations: [TransformAxis; 3],
}
