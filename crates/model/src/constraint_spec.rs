//! Named sets of holonomic constraints on a model (contacts, couplings, loop closures), by
//! segment, frame and coordinate names. The dynamics crate resolves a set against a compiled
//! model (`exodyn_dynamics::ConstraintSet::from_spec`) and evaluates `φ(q)`, `J(q)` and `J̇ v`.
//!
//! In the TOML model format (`docs/model-format.md`) a set is a `[[constraint_set]]` table with
//! a `name` and an array of `[[constraint_set.constraint]]` tables.

use crate::Vec3;

/// Which world axes a point or orientation constraint holds, `[x, y, z]`.
pub type Axes = [bool; 3];

/// Where a point is: a named frame's origin, or a point fixed on a segment.
#[derive(Debug, Clone, PartialEq)]
pub enum PointSpec {
    /// The origin of a named frame of the model.
    Frame(String),
    /// A point in a segment's frame (the spec's segment frame) [m].
    OnSegment {
        /// Segment name.
        segment: String,
        /// Position in the segment frame [m].
        point: Vec3,
    },
}

/// How a foot touches the ground.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FootContact {
    /// Flat: the heel point fixed and the foot's orientation fixed.
    Flat,
    /// Pivoting on the heel: the heel point fixed, rotation free.
    Heel,
    /// Pivoting on the toe: the toe point fixed, rotation free.
    Toe,
}

/// One holonomic constraint `φ(q) = 0`.
#[derive(Debug, Clone, PartialEq)]
pub enum ConstraintSpec {
    /// A body point fixed to the ground: `p(q) − anchor = 0` along the chosen world axes.
    /// `anchor: None` takes the point's position at the configuration the set is anchored at.
    Point {
        /// The point.
        point: PointSpec,
        /// World axes held.
        axes: Axes,
        /// World position of the ground point [m].
        anchor: Option<Vec3>,
    },
    /// A segment's orientation fixed about the chosen world axes (small-angle rotation error
    /// from the reference; `None`: the orientation at anchoring).
    Orientation {
        /// Segment name.
        segment: String,
        /// World axes held.
        axes: Axes,
        /// Reference rotation about z [rad] for planar models (`None`: at anchoring).
        angle_z: Option<f64>,
    },
    /// A foot on the ground: flat (heel point + orientation), on its heel or on its toe
    /// (point only), in the sagittal x–y plane.
    Foot {
        /// Foot segment name.
        segment: String,
        /// The heel point.
        heel: PointSpec,
        /// The toe point.
        toe: PointSpec,
        /// Contact kind.
        contact: FootContact,
    },
    /// A linear coupling of two 1-DOF coordinates: `a q_i − b q_j = c`.
    Coupling {
        /// Name of coordinate i.
        qi: String,
        /// Name of coordinate j.
        qj: String,
        /// Coefficient a.
        a: f64,
        /// Coefficient b.
        b: f64,
        /// Constant c [rad or m].
        c: f64,
    },
    /// A loop closure: two body points coincide, `p_a(q) − p_b(q) = 0` along the axes.
    Loop {
        /// Point on the first body.
        a: PointSpec,
        /// Point on the second body.
        b: PointSpec,
        /// World axes held.
        axes: Axes,
    },
}

/// A named set of constraints acting together (one gait phase, one mechanism).
#[derive(Debug, Clone, PartialEq)]
pub struct ConstraintSetSpec {
    /// Set name (e.g. `single_support_r`).
    pub name: String,
    /// Its constraints.
    pub constraints: Vec<ConstraintSpec>,
}

impl ConstraintSetSpec {
    /// An empty set.
    pub fn new(name: impl Into<String>) -> Self {
        ConstraintSetSpec { name: name.into(), constraints: Vec::new() }
    }

    /// Adds a constraint; returns `self` for chaining.
    pub fn with(mut self, c: ConstraintSpec) -> Self {
        self.constraints.push(c);
        self
    }
}

/// Parses axis names (`"x"`, `"y"`, `"z"`) into an [`Axes`] mask; `Err` names the bad entry.
pub fn parse_axes(names: &[String]) -> Result<Axes, String> {
    let mut axes = [false; 3];
    for n in names {
        match n.as_str() {
            "x" => axes[0] = true,
            "y" => axes[1] = true,
            "z" => axes[2] = true,
            other => return Err(format!("unknown axis `{other}` (hint: x, y or z)")),
        }
    }
    Ok(axes)
}
