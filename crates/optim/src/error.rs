//! Errors of the optimisation crate.

/// Why an optimisation could not be set up or run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OptimError {
    /// The problem declares no variables or no objectives.
    #[error(
        "the problem has {n_var} variables and {n_obj} objectives; it needs at least one of each"
    )]
    EmptyProblem {
        /// Number of variables declared.
        n_var: usize,
        /// Number of objectives declared.
        n_obj: usize,
    },
    /// A variable's bounds or levels are not usable.
    #[error(
        "variable {index}: {reason}; give finite bounds with lower ≤ upper, or at least one finite level"
    )]
    BadVariable {
        /// Index of the variable.
        index: usize,
        /// What is wrong.
        reason: String,
    },
    /// A setting is out of range.
    #[error("setting {name} = {value}: {hint}")]
    BadSetting {
        /// Name of the setting.
        name: &'static str,
        /// The rejected value, formatted.
        value: String,
        /// What is allowed.
        hint: &'static str,
    },
    /// A level grid is too large to enumerate.
    #[error(
        "the level grid has {size} points, more than the limit {limit}; use NSGA-II (continuous search) or fewer levels"
    )]
    GridTooLarge {
        /// Number of grid points (saturated at `usize::MAX`).
        size: usize,
        /// The allowed maximum.
        limit: usize,
    },
    /// Enumeration needs every variable to be discrete.
    #[error(
        "variable {index} is continuous; enumeration needs every variable to be Integer or Levels"
    )]
    NotDiscrete {
        /// Index of the continuous variable.
        index: usize,
    },
    /// Points or a reference point of mismatched dimension.
    #[error("dimension mismatch: {what}")]
    Dimension {
        /// What did not match.
        what: String,
    },
}
