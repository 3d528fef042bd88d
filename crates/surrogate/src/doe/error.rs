//! Errors of the design-of-experiments module.

/// Why a design could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DoeError {
    /// No factors given.
    #[error("no factors: give at least one factor with its bounds, e.g. P1=27:33")]
    NoFactors,
    /// Bounds are not finite or not increasing.
    #[error("factor {factor}: bounds {low}:{high} must be finite with low < high")]
    BadBounds {
        /// Factor name.
        factor: String,
        /// Lower bound.
        low: f64,
        /// Upper bound.
        high: f64,
    },
    /// Two factors share a name.
    #[error("factor name {0} is used twice")]
    DuplicateName(String),
    /// A generator string could not be read.
    #[error(
        "generator {text:?}: {reason} (write e.g. F=ABCDE or F=-ABC; letters A, B, … name the factors in order)"
    )]
    BadGenerator {
        /// The generator as written.
        text: String,
        /// What is wrong.
        reason: String,
    },
    /// A setting is out of range.
    #[error("{what}")]
    BadSetting {
        /// What is wrong and what to do.
        what: String,
    },
}
