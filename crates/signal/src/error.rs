//! Errors of the signal-processing functions.

/// Why a signal could not be processed. Each variant says what to change.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SignalError {
    /// The signal has fewer samples than the operation needs.
    #[error(
        "{what}: {len} samples, at least {min} needed; use a longer recording or a shorter filter"
    )]
    TooShort {
        /// The operation.
        what: &'static str,
        /// Samples given.
        len: usize,
        /// Samples needed.
        min: usize,
    },
    /// A sample is NaN or infinite where every sample must be finite.
    #[error(
        "{what}: sample {index} is not finite; fill the gaps first (`exodyn convert --fill-gaps`) or trim the signal"
    )]
    NonFinite {
        /// The operation.
        what: &'static str,
        /// 0-based index of the first non-finite sample.
        index: usize,
    },
    /// The cut-off frequency is not between 0 and the Nyquist frequency.
    #[error(
        "cut-off {cutoff_hz} Hz must be > 0 and below the Nyquist frequency {nyquist_hz} Hz (half the {rate_hz} Hz sampling rate); lower the cut-off"
    )]
    BadCutoff {
        /// The requested cut-off, Hz.
        cutoff_hz: f64,
        /// The Nyquist frequency, Hz.
        nyquist_hz: f64,
        /// The sampling rate, Hz.
        rate_hz: f64,
    },
    /// A parameter is out of its range.
    #[error("{name} = {value}: {hint}")]
    BadParameter {
        /// Parameter name.
        name: &'static str,
        /// Its value, as text.
        value: String,
        /// The allowed range.
        hint: &'static str,
    },
    /// Two inputs that must have the same length do not.
    #[error("{what}: lengths {a} and {b} differ; the inputs must have the same number of samples")]
    LengthMismatch {
        /// The operation.
        what: &'static str,
        /// First length.
        a: usize,
        /// Second length.
        b: usize,
    },
    /// Sample times are not strictly increasing.
    #[error(
        "{what}: times not strictly increasing at sample {index}; sort the samples or remove duplicates"
    )]
    NotIncreasing {
        /// The operation.
        what: &'static str,
        /// 0-based index of the first sample not after its predecessor.
        index: usize,
    },
    /// Resampling uneven times at their smallest step would make far more samples than the
    /// signal has (one tiny step, or one time far from the others).
    #[error(
        "{what}: the smallest time step {dt_min} s over {span} s would resample {samples} samples \
         into more than {limit}; check the time column for a wrong or nearly repeated time"
    )]
    TooUneven {
        /// The operation.
        what: &'static str,
        /// Smallest step [s].
        dt_min: f64,
        /// First to last time [s].
        span: f64,
        /// Samples of the signal.
        samples: usize,
        /// Most samples the resampled signal may have.
        limit: usize,
    },
}

/// At most this many times the samples of a signal when uneven times are resampled at their
/// smallest step (OpenSim's `Storage::resample`); bounds the allocation a bad time asks for.
pub const MAX_RESAMPLE_FACTOR: usize = 100;

/// Samples on the grid `t₀, t₀ + dt_min, …` up to `span` (`floor(span/dt_min + slack) + 1`),
/// or [`SignalError::TooUneven`] if more than [`MAX_RESAMPLE_FACTOR`]·`samples` + 1000.
pub fn resample_count(
    what: &'static str,
    span: f64,
    dt_min: f64,
    samples: usize,
    slack: f64,
) -> Result<usize> {
    let limit = MAX_RESAMPLE_FACTOR.saturating_mul(samples).saturating_add(1000);
    let steps = span / dt_min + slack;
    if !(steps.is_finite() && steps >= 0.0 && steps < limit as f64) {
        return Err(SignalError::TooUneven { what, dt_min, span, samples, limit });
    }
    Ok(steps.floor() as usize + 1)
}

/// Result alias of this crate.
pub type Result<T> = std::result::Result<T, SignalError>;

/// Errors with [`SignalError::NonFinite`] at the first non-finite sample of `x`.
pub(crate) fn check_finite(what: &'static str, x: &[f64]) -> Result<()> {
    match x.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(SignalError::NonFinite { what, index }),
        None => Ok(()),
    }
}

/// Errors with [`SignalError::BadParameter`] unless `rate_hz` is finite and positive.
pub(crate) fn check_rate(rate_hz: f64) -> Result<()> {
    if rate_hz.is_finite() && rate_hz > 0.0 {
        Ok(())
    } else {
        Err(SignalError::BadParameter {
            name: "sampling rate (Hz)",
            value: rate_hz.to_string(),
            hint: "must be a positive number of samples per second",
        })
    }
}
