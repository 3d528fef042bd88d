//! Errors of the device crate.

/// What went wrong in a device computation, with what to do about it.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum DeviceError {
    /// Inputs of different lengths.
    #[error("inputs do not match: {what}")]
    Mismatch {
        /// Which lengths differ.
        what: String,
    },
    /// Too few samples for the computation.
    #[error("only {found} samples, {needed} needed{context}")]
    TooFewSamples {
        /// Samples given.
        found: usize,
        /// Minimum needed.
        needed: usize,
        /// Where (e.g. ", stage 2").
        context: String,
    },
    /// A value that must be finite is not.
    #[error("{what} is not a finite number at sample {sample}; fill or remove the gap first")]
    NotFinite {
        /// The quantity (column, joint).
        what: String,
        /// 0-based sample index.
        sample: usize,
    },
    /// An input value out of its valid range.
    #[error("invalid input: {what}; {hint}")]
    InvalidInput {
        /// The value and its name.
        what: String,
        /// What to do about it.
        hint: String,
    },
    /// The actuator's line of action passes (almost) through the knee centre.
    #[error(
        "actuator moment arm is {moment_arm_m:.2e} m at sample {sample} (knee angle {angle_rad:.4} rad), below {min_m} m; move an attachment point off the line through the knee centre"
    )]
    SingularMomentArm {
        /// 0-based sample index.
        sample: usize,
        /// Knee angle there [rad].
        angle_rad: f64,
        /// Moment arm there [m].
        moment_arm_m: f64,
        /// The minimum accepted [m].
        min_m: f64,
    },
    /// The dynamics failed (wrong state sizes for the model).
    #[error("dynamics: {0}")]
    Dynamics(String),
}

impl From<exodyn_dynamics::DynamicsError> for DeviceError {
    fn from(e: exodyn_dynamics::DynamicsError) -> Self {
        DeviceError::Dynamics(e.to_string())
    }
}
/// Checks every value of `x` is finite; `what` names the series in the error.
pub(crate) fn check_finite(what: &str, x: &[f64]) -> Result<(), DeviceError> {
    match x.iter().position(|v| !v.is_finite()) {
        Some(sample) => Err(DeviceError::NotFinite { what: what.to_string(), sample }),
        None => Ok(()),
    }
}

/// Checks `x` has length `n`.
pub(crate) fn check_len(what: &str, x: &[f64], n: usize) -> Result<(), DeviceError> {
    if x.len() == n {
        Ok(())
    } else {
        Err(DeviceError::Mismatch { what: format!("{what} has {} samples, expected {n}", x.len()) })
    }
}
