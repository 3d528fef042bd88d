//! Resampling a signal onto new times, by cubic spline or linear interpolation.

use crate::cubic_spline::{CubicSpline, EndCondition};
use crate::error::{Result, SignalError, check_finite, check_rate};

/// How values between samples are obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interpolation {
    /// Straight line between neighbouring samples.
    Linear,
    /// Not-a-knot cubic spline through all samples.
    Spline,
}

/// Values of the signal `(t, x)` at `t_new`. `t` strictly increasing, `x` finite; every
/// `t_new` must lie within `[t₀, t_last]` (no extrapolation).
pub fn resample(t: &[f64], x: &[f64], t_new: &[f64], method: Interpolation) -> Result<Vec<f64>> {
    if t.len() != x.len() {
        return Err(SignalError::LengthMismatch { what: "resample", a: t.len(), b: x.len() });
    }
    if t.len() < 2 {
        return Err(SignalError::TooShort { what: "resample", len: t.len(), min: 2 });
    }
    check_finite("resample", x)?;
    check_finite("resample (times)", t)?;
    if let Some(i) = t.windows(2).position(|w| w[1] <= w[0]) {
        return Err(SignalError::NotIncreasing { what: "resample", index: i + 1 });
    }
    let (t0, t1) = (t[0], t[t.len() - 1]); // ok: len >= 2
    let span_tol = 1e-9 * (t1 - t0);
    if let Some(&bad) = t_new.iter().find(|&&v| !(v >= t0 - span_tol && v <= t1 + span_tol)) {
        return Err(SignalError::BadParameter {
            name: "resampling time (s)",
            value: bad.to_string(),
            hint: "must lie within the signal's time range (no extrapolation)",
        });
    }
    Ok(match method {
        Interpolation::Spline => {
            let s = CubicSpline::new(t, x, EndCondition::NotAKnot)?;
            t_new.iter().map(|&v| s.eval(v)).collect()
        }
        Interpolation::Linear => t_new
            .iter()
            .map(|&v| {
                let i = t.partition_point(|&ti| ti <= v).saturating_sub(1).min(t.len() - 2);
                let w = (v - t[i]) / (t[i + 1] - t[i]);
                x[i] + w * (x[i + 1] - x[i])
            })
            .collect(),
    })
}

/// Largest ratio `rate_out / rate_in` that [`resample_uniform`] accepts.
pub const MAX_UPSAMPLING: f64 = 1000.0;

/// Resamples a uniformly sampled signal from `rate_in` to `rate_out` Hz, keeping the first
/// sample's time and every new sample that lies within the original span. Resampling to a lower
/// rate does not low-pass filter; filter first when the new Nyquist frequency is below the
/// signal's content. An output rate above [`MAX_UPSAMPLING`] times the input rate is an error.
pub fn resample_uniform(
    x: &[f64],
    rate_in: f64,
    rate_out: f64,
    method: Interpolation,
) -> Result<Vec<f64>> {
    check_rate(rate_in)?;
    check_rate(rate_out)?;
    if x.len() < 2 {
        return Err(SignalError::TooShort { what: "resample", len: x.len(), min: 2 });
    }
    // The output is allocated from the rates: bound it by the input it interpolates.
    if rate_out / rate_in > MAX_UPSAMPLING {
        return Err(SignalError::BadParameter {
            name: "output sampling rate (Hz)",
            value: format!("{rate_out} (input {rate_in})"),
            hint: "may be at most 1000 times the input rate; interpolation adds no information",
        });
    }
    let t: Vec<f64> = (0..x.len()).map(|i| i as f64 / rate_in).collect();
    let duration = (x.len() - 1) as f64 / rate_in;
    let n_new = (duration * rate_out + 1e-9).floor() as usize + 1;
    let t_new: Vec<f64> = (0..n_new).map(|i| (i as f64 / rate_out).min(duration)).collect();
    resample(&t, x, &t_new, method)
}
