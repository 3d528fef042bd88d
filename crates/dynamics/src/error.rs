//! Errors of the dynamics algorithms (wrong input sizes, singular articulated inertias).

/// Why a dynamics call was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DynamicsError {
    /// An input vector has the wrong length for the model.
    #[error(
        "`{what}` has {got} entries but the model needs {expected} (hint: q has nq entries, v/a/tau have nv; see the model's DOF names)"
    )]
    Dimension {
        /// Which input ("q", "v", "a", "tau", "f_ext").
        what: &'static str,
        /// Length the model needs.
        expected: usize,
        /// Length given.
        got: usize,
    },
    /// The joint-space inertia of a joint's subtree is singular (a massless leaf segment
    /// moved by a joint), so forward dynamics is undefined.
    #[error(
        "joint `{joint}`: its subtree has a singular inertia along its DOFs (hint: give the segments it moves a mass and inertia)"
    )]
    SingularJointInertia {
        /// The joint.
        joint: String,
    },
    /// A coordinate coupling cannot be applied to the model (names the coupling and coordinate).
    #[error("{message}")]
    Coupling {
        /// What is wrong and what to do.
        message: String,
    },
    /// A frame or segment id is out of range.
    #[error("{what} id {id} is out of range for this model")]
    BadId {
        /// "frame" or "segment".
        what: &'static str,
        /// The id.
        id: usize,
    },
    /// A constraint set names something the model lacks, or is malformed.
    #[error("constraint set `{set}`: {message}")]
    Constraint {
        /// The set's name.
        set: String,
        /// What is wrong and what to do.
        message: String,
    },
    /// The constraint rows are dependent (or the KKT matrix singular) at this state.
    #[error(
        "constraint set `{set}`: the constraints are dependent or the system is singular at this state (hint: remove redundant constraints, e.g. an axis the model cannot move along)"
    )]
    SingularConstraints {
        /// The set's name.
        set: String,
    },
    /// Constrained inverse dynamics has more unknowns (actuated torques + constraint forces)
    /// than equations and no way to choose among the solutions was given.
    #[error(
        "constraint set `{set}`: indeterminate: {unknowns} unknowns (joint torques and constraint forces) for {equations} equations (hint: give measured ground reactions, or choose least-norm or a weighting)"
    )]
    Indeterminate {
        /// The set's name.
        set: String,
        /// Unknowns.
        unknowns: usize,
        /// Equations (DOFs).
        equations: usize,
    },
}

pub(crate) fn check_len(
    what: &'static str,
    x: &[f64],
    expected: usize,
) -> Result<(), DynamicsError> {
    if x.len() == expected {
        Ok(())
    } else {
        Err(DynamicsError::Dimension { what, expected, got: x.len() })
    }
}
