//! The compiled mechanism: links (rigid bodies carrying named points), joints, the driver,
//! loads and named joint angles, all indexed. Built from a [`crate::MechanismSpec`] by
//! [`crate::MechanismSpec::build`]; never changed by an analysis.
//!
//! Coordinates (Nikravesh's absolute coordinates): every moving link `b ≥ 1` has
//! `q_b = (x_b, y_b, θ_b)`, the world position of its centre of mass [m] and its rotation [rad]
//! from the reference (assembly) pose, so `θ_b = 0` and `(x_b, y_b) = COM` at the reference pose.
//! A point with body coordinates `s` is at `r_b + R(θ_b) s`. Link 0 is the ground (frame).

use crate::vec2::{Pose2, Vec2};

/// Index of a link; 0 is the ground.
pub type LinkId = usize;
/// Index of a joint in [`Mechanism::joints`].
pub type JointId = usize;
/// Index of a named point in [`Mechanism::points`].
pub type PointId = usize;

/// The ground link's index.
pub const GROUND: LinkId = 0;

/// A rigid link.
#[derive(Debug, Clone)]
pub struct Link {
    /// Name (`"ground"` for link 0).
    pub name: String,
    /// Mass [kg].
    pub mass: f64,
    /// Moment of inertia about the centre of mass, normal to the plane [kg m²].
    pub inertia: f64,
    /// Centre of mass at the reference pose, world frame [m] (origin of the link frame).
    pub com_ref: Vec2,
    /// Named points carried, with their link-frame coordinates [m].
    pub points: Vec<(PointId, Vec2)>,
}

/// A named point; `link` is the link whose motion it follows (the first link carrying it).
#[derive(Debug, Clone)]
pub struct NamedPoint {
    /// Name, e.g. `"M"`.
    pub name: String,
    /// Link that carries it (0 when it is fixed to the ground).
    pub link: LinkId,
    /// Coordinates in that link's frame [m].
    pub local: Vec2,
    /// World position at the reference pose [m].
    pub reference: Vec2,
}

/// Kind of a lower pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointKind {
    /// Revolute (pin) joint: the joint point of link `a` and of link `b` coincide.
    Revolute,
    /// Prismatic (slider) joint: link `b` keeps its orientation relative to `a`, and the joint
    /// point of `b` slides on the line through the joint point of `a` along `axis`.
    Prismatic {
        /// Unit slide direction in the frame of link `a`.
        axis: Vec2,
    },
}

/// A joint between links `a` and `b` at a named point.
#[derive(Debug, Clone)]
pub struct Joint {
    /// Name (the point's name unless given).
    pub name: String,
    /// Kind.
    pub kind: JointKind,
    /// First link (reaction forces are those of `a` on `b`).
    pub a: LinkId,
    /// Second link.
    pub b: LinkId,
    /// Joint point in the frame of `a` [m].
    pub s_a: Vec2,
    /// Joint point in the frame of `b` [m].
    pub s_b: Vec2,
    /// The named point at the joint.
    pub point: PointId,
}

/// The input: a rotation law at a revolute joint, `φ(t) = φ0 + ω t`, where the crank angle φ is
/// the direction of the vector from the joint to the `toward` point of link `b`, measured in the
/// frame of link `a` (the world frame when `a` is the ground).
#[derive(Debug, Clone)]
pub struct Driver {
    /// The driven revolute joint.
    pub joint: JointId,
    /// Crank angle at the reference pose [rad].
    pub phi_ref: f64,
    /// Crank angle at t = 0 [rad].
    pub phi0: f64,
    /// Crank speed ω [rad/s]; positive counter-clockwise. For a torque-driven crank, the crank
    /// speed at t = 0.
    pub omega: f64,
    /// A constant drive torque [N m] instead of the speed law (forward dynamics,
    /// [`crate::dynamics`]); `None` for the speed law.
    pub torque: Option<f64>,
}

/// A constant external load on a link: a force [N] (world frame) at a point and a couple [N m].
#[derive(Debug, Clone)]
pub struct PointLoad {
    /// Loaded link.
    pub link: LinkId,
    /// Point of application in the link frame [m].
    pub local: Vec2,
    /// Point name (for reports).
    pub point: String,
    /// Force in world axes [N].
    pub force: Vec2,
    /// Couple [N m], counter-clockwise positive.
    pub torque: f64,
}

/// A named joint angle written to the outputs: `sign·(θ_b − θ_a) + offset` [rad], zero at the
/// reference pose when `offset` is 0.
#[derive(Debug, Clone)]
pub struct AngleOutput {
    /// Output name, e.g. `"hip_angle"`.
    pub name: String,
    /// The joint.
    pub joint: JointId,
    /// +1 (counter-clockwise positive) or −1 (clockwise positive).
    pub sign: f64,
    /// Added constant [rad].
    pub offset: f64,
}

/// Branch of a dyad: the side of the directed line between its two outer joints on which the
/// middle joint lies (the ± of the tangent half-angle solution, seed 003 Eq. 6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Branch {
    /// Middle joint on the left (counter-clockwise side); "+" of Eq. 6 for the first link.
    Left,
    /// Middle joint on the right; "−" of Eq. 6.
    Right,
}

/// Which position solver to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SolverChoice {
    /// Closed-form Assur dyads where the mechanism decomposes, Newton–Raphson for the rest.
    #[default]
    Dyads,
    /// Newton–Raphson loop closure for the whole mechanism.
    Newton,
}

/// A planar mechanism, compiled and indexed.
#[derive(Debug, Clone)]
pub struct Mechanism {
    /// Name.
    pub name: String,
    /// Gravity [m/s²].
    pub gravity: Vec2,
    /// Links; index 0 is the ground.
    pub links: Vec<Link>,
    /// Named points, in the order of the file.
    pub points: Vec<NamedPoint>,
    /// Joints.
    pub joints: Vec<Joint>,
    /// The driver.
    pub driver: Driver,
    /// External loads.
    pub loads: Vec<PointLoad>,
    /// Named joint angles.
    pub angles: Vec<AngleOutput>,
    /// Branch overrides: (middle joint, branch).
    pub branches: Vec<(JointId, Branch)>,
    /// Position solver.
    pub solver: SolverChoice,
}

impl Mechanism {
    /// Number of moving links.
    pub fn moving_links(&self) -> usize {
        self.links.len().saturating_sub(1)
    }

    /// Number of absolute coordinates `3·(moving links)`.
    pub fn n_coords(&self) -> usize {
        3 * self.moving_links()
    }

    /// Offset of link `b`'s coordinates in `q` (`None` for the ground).
    pub fn coord(&self, b: LinkId) -> Option<usize> {
        if b == GROUND { None } else { Some(3 * (b - 1)) }
    }

    /// Coordinates of the reference (assembly) pose: COMs and zero rotations.
    pub fn reference_coords(&self) -> Vec<f64> {
        let mut q = Vec::with_capacity(self.n_coords());
        for l in self.links.iter().skip(1) {
            q.extend_from_slice(&[l.com_ref.x, l.com_ref.y, 0.0]);
        }
        q
    }

    /// Pose of link `b` from coordinates `q` (identity for the ground).
    pub fn pose(&self, q: &[f64], b: LinkId) -> Pose2 {
        match self.coord(b) {
            Some(i) if i + 2 < q.len() => Pose2 { pos: Vec2::new(q[i], q[i + 1]), angle: q[i + 2] },
            _ => Pose2::IDENTITY,
        }
    }

    /// World position of named point `p` for coordinates `q` [m].
    pub fn point_position(&self, q: &[f64], p: PointId) -> Vec2 {
        match self.points.get(p) {
            Some(np) => self.pose(q, np.link).transform(np.local),
            None => Vec2::ZERO,
        }
    }

    /// Index of the point called `name`.
    pub fn point_id(&self, name: &str) -> Option<PointId> {
        self.points.iter().position(|p| p.name == name)
    }

    /// Index of the link called `name`.
    pub fn link_id(&self, name: &str) -> Option<LinkId> {
        self.links.iter().position(|l| l.name == name)
    }

    /// Index of the joint called `name`.
    pub fn joint_id(&self, name: &str) -> Option<JointId> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Index of the named angle output called `name`.
    pub fn angle_id(&self, name: &str) -> Option<usize> {
        self.angles.iter().position(|a| a.name == name)
    }

    /// Crank angle at time `t` [rad].
    pub fn crank_angle(&self, t: f64) -> f64 {
        self.driver.phi0 + self.driver.omega * t
    }

    /// Time of one crank turn, `2π/|ω|` [s] (infinite when ω = 0).
    pub fn period(&self) -> f64 {
        std::f64::consts::TAU / self.driver.omega.abs()
    }

    /// Value of named angle `k` for coordinates `q` [rad].
    pub fn angle_value(&self, q: &[f64], k: usize) -> f64 {
        let Some(a) = self.angles.get(k) else { return f64::NAN };
        let Some(j) = self.joints.get(a.joint) else { return f64::NAN };
        let rel = self.pose(q, j.b).angle - self.pose(q, j.a).angle;
        a.sign * rel + a.offset
    }

    /// Mobility by Grübler's count, `3·(moving links) − Σ(constraints of the joints)`.
    pub fn mobility(&self) -> i64 {
        3 * self.moving_links() as i64 - 2 * self.joints.len() as i64
    }
}
