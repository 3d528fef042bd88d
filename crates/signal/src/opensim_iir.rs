//! OpenSim-compatible low-pass filtering of coordinates, as the Inverse Dynamics tool does it
//! (docs/theory/signal.md, Eqs. 14–16).
//!
//! OpenSim's ID tool (`InverseDynamicsTool::run`) pads the coordinate storage with `n/2`
//! samples of odd reflection at each end (`Storage::pad`, `Signal::Pad`: `2x₀ − x_{k}`),
//! then filters each column with `Signal::LowpassIIR`: a **3rd-order** Butterworth low-pass,
//! bilinear transform with prewarping `ω_a = tan(ω_c T / 2)`, run forward and then backward over
//! the padded signal, with **no initial-condition matching**: the first three outputs of each
//! pass are copied from its inputs and the recursion starts at the fourth sample. The cut-off is
//! **not** corrected for the double pass, so the response is −6 dB (|H|² = 1/2) at the cut-off.
//! OpenSim clamps a cut-off at or above Nyquist to 0.49·f_s with a warning; here that is an
//! error.
//!
//! Use this only to reproduce OpenSim results; [`crate::filtfilt::ZeroLag`] is the default.

use crate::butterworth::check_cutoff;
use crate::error::{Result, SignalError, check_finite};

/// Padding OpenSim's ID tool applies at each end: `n / 2` samples (integer division).
pub fn opensim_padlen(n: usize) -> usize {
    n / 2
}

/// Coefficients of OpenSim's 3rd-order IIR (Eq. 15): `y_i = Σ a_k x_{i−k} − Σ_{k≥1} b_k y_{i−k}`.
fn coefficients(cutoff_hz: f64, dt: f64) -> ([f64; 4], [f64; 4]) {
    let wa = (std::f64::consts::PI * cutoff_hz * dt).tan(); // tan(ω_c T/2), ω_c = 2π f_c
    let (wa2, wa3) = (wa * wa, wa * wa * wa);
    let denom = (wa + 1.0) * (wa2 + wa + 1.0);
    let a = [wa3 / denom, 3.0 * wa3 / denom, 3.0 * wa3 / denom, wa3 / denom];
    let b = [
        1.0,
        (3.0 * wa3 + 2.0 * wa2 - 2.0 * wa - 3.0) / denom,
        (3.0 * wa3 - 2.0 * wa2 - 2.0 * wa + 3.0) / denom,
        (wa - 1.0) * (wa2 - wa + 1.0) / denom,
    ];
    (a, b)
}

/// One pass of the recursion over `x` into `y`; `y[0..3] = x[0..3]` (Eq. 16).
fn pass(a: &[f64; 4], b: &[f64; 4], x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x).take(3) {
        *yi = *xi;
    }
    for i in 3..x.len().min(y.len()) {
        y[i] = a[0] * x[i] + a[1] * x[i - 1] + a[2] * x[i - 2] + a[3] * x[i - 3]
            - b[1] * y[i - 1]
            - b[2] * y[i - 2]
            - b[3] * y[i - 3];
    }
}

/// OpenSim's `Signal::LowpassIIR` on an already padded signal: 3rd-order Butterworth at
/// `cutoff_hz`, sample interval `dt` s, forward then backward, into `out` (same length as `x`).
/// `scratch` is resized to `x.len()`. Errors on NaN, fewer than 4 samples, or a bad cut-off.
pub fn opensim_lowpass_iir(
    x: &[f64],
    dt: f64,
    cutoff_hz: f64,
    out: &mut [f64],
    scratch: &mut Vec<f64>,
) -> Result<()> {
    if x.len() != out.len() {
        return Err(SignalError::LengthMismatch {
            what: "OpenSim IIR filter",
            a: x.len(),
            b: out.len(),
        });
    }
    if x.len() < 4 {
        return Err(SignalError::TooShort { what: "OpenSim IIR filter", len: x.len(), min: 4 });
    }
    check_finite("OpenSim IIR filter", x)?;
    check_cutoff(cutoff_hz, 1.0 / dt)?;
    let (a, b) = coefficients(cutoff_hz, dt);
    scratch.clear();
    scratch.resize(x.len(), 0.0);
    pass(&a, &b, x, scratch); // forward: scratch = filtered x
    scratch.reverse();
    pass(&a, &b, scratch, out); // backward on the reversed signal
    out.reverse();
    Ok(())
}

/// What the OpenSim ID tool does to one coordinate: pad by [`opensim_padlen`] samples of odd
/// reflection at each end, [`opensim_lowpass_iir`], and return the padded, filtered signal
/// (length `n + 2·(n/2)`; OpenSim keeps the padding for its spline fit). Use
/// [`strip_opensim_padding`] to get the `n` original samples back.
pub fn opensim_filter_padded(x: &[f64], dt: f64, cutoff_hz: f64) -> Result<Vec<f64>> {
    check_finite("OpenSim IIR filter", x)?;
    let n = x.len();
    if n < 2 {
        return Err(SignalError::TooShort { what: "OpenSim IIR filter", len: n, min: 2 });
    }
    let p = opensim_padlen(n);
    let (first, last) = (x[0], x[n - 1]); // ok: n >= 2
    let mut padded = Vec::with_capacity(n + 2 * p);
    // prepend 2x₀ − x_{p..1}; append 2x_{n−1} − x_{n−2..n−1−p}
    padded.extend(x[1..=p].iter().rev().map(|v| 2.0 * first - v));
    padded.extend_from_slice(x);
    padded.extend(x[n - 1 - p..n - 1].iter().rev().map(|v| 2.0 * last - v));
    let mut out = vec![0.0; padded.len()];
    let mut scratch = Vec::new();
    opensim_lowpass_iir(&padded, dt, cutoff_hz, &mut out, &mut scratch)?;
    Ok(out)
}

/// OpenSim's `Storage::pad(n/2)` + `Storage::lowpassIIR(f_c)` on one column with its own
/// times, including the step OpenSim takes when the times are not exactly uniform (as with
/// times rounded to a few decimals in real files): times and values are padded by odd
/// reflection; when `mean Δt − min Δt > ε` (machine epsilon), the padded column is resampled at
/// `t₀ + i·min Δt` (while ≤ the last time) with the natural quintic interpolating spline
/// (OpenSim's `GCVSpline(5)`, error variance 0), then filtered with sample interval `min Δt`.
/// Returns the (possibly resampled) padded times and the filtered values.
pub fn opensim_storage_lowpass(
    times: &[f64],
    x: &[f64],
    cutoff_hz: f64,
) -> Result<(Vec<f64>, Vec<f64>)> {
    if times.len() != x.len() {
        return Err(SignalError::LengthMismatch {
            what: "OpenSim IIR filter",
            a: times.len(),
            b: x.len(),
        });
    }
    check_finite("OpenSim IIR filter (times)", times)?;
    check_finite("OpenSim IIR filter", x)?;
    let n = x.len();
    if n < 4 {
        return Err(SignalError::TooShort { what: "OpenSim IIR filter", len: n, min: 4 });
    }
    if let Some(i) = times.windows(2).position(|w| w[1] <= w[0]) {
        return Err(SignalError::NotIncreasing { what: "OpenSim IIR filter", index: i + 1 });
    }
    let p = opensim_padlen(n);
    let reflect = |v: &[f64]| {
        let (first, last) = (v[0], v[n - 1]); // ok: n >= 4
        let mut out = Vec::with_capacity(n + 2 * p);
        out.extend(v[1..=p].iter().rev().map(|a| 2.0 * first - a));
        out.extend_from_slice(v);
        out.extend(v[n - 1 - p..n - 1].iter().rev().map(|a| 2.0 * last - a));
        out
    };
    let (mut t, mut y) = (reflect(times), reflect(x));
    let m = t.len();
    let dt_min = t.windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min);
    let dt_avg = (t[m - 1] - t[0]) / (m - 1) as f64;
    if dt_avg - dt_min > f64::EPSILON {
        let spline = crate::smoothing_spline::SmoothingSpline::interpolate(&t, &y, 3)?;
        let count = crate::error::resample_count(
            "OpenSim IIR filter (uneven times)",
            t[m - 1] - t[0],
            dt_min,
            m,
            0.0,
        )?;
        let t0 = t[0];
        let tn: Vec<f64> = (0..count).map(|i| t0 + i as f64 * dt_min).collect();
        y = tn.iter().map(|&ti| spline.eval(ti, 0)).collect();
        t = tn;
    }
    let mut out = vec![0.0; y.len()];
    let mut scratch = Vec::new();
    opensim_lowpass_iir(&y, dt_min, cutoff_hz, &mut out, &mut scratch)?;
    Ok((t, out))
}

/// The original `n` samples of a signal padded by [`opensim_filter_padded`].
pub fn strip_opensim_padding(padded: &[f64], n: usize) -> &[f64] {
    let p = opensim_padlen(n);
    padded.get(p..p + n).unwrap_or(&[])
}

/// Time stamps of the padded signal: `t₀ − p·dt, …` as OpenSim's `Storage::pad` extends time.
pub fn opensim_padded_times(t0: f64, dt: f64, n: usize) -> Vec<f64> {
    let p = opensim_padlen(n) as f64;
    (0..n + 2 * opensim_padlen(n)).map(|i| t0 + (i as f64 - p) * dt).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A time far from the others (it asked for ~2e9 resampled samples, 16 GB, and aborted the
    /// process) is a TooUneven error; a repeated time is NotIncreasing.
    #[test]
    fn far_time_is_an_error_not_an_allocation_overflow() {
        let mut t: Vec<f64> = (0..50).map(|i| i as f64 * 0.01).collect();
        let x: Vec<f64> = t.iter().map(|v| v.sin()).collect();
        t[49] = 1e7;
        let e = opensim_storage_lowpass(&t, &x, 6.0).unwrap_err();
        assert!(matches!(e, SignalError::TooUneven { samples: 100, .. }), "{e}");
        t[49] = t[48];
        assert!(matches!(
            opensim_storage_lowpass(&t, &x, 6.0),
            Err(SignalError::NotIncreasing { index: 49, .. })
        ));
    }

    #[test]
    fn coefficients_have_unit_dc_gain_and_minus_6db_double_pass() {
        let (a, b) = coefficients(6.0, 0.01);
        let num: f64 = a.iter().sum();
        let den: f64 = b.iter().sum();
        assert!((num / den - 1.0).abs() < 1e-12);
        // |H(e^{iω})|² at the cut-off is 1/2 for one pass, so 1/2 in amplitude after two.
        let w = 2.0 * std::f64::consts::PI * 6.0 * 0.01;
        let h = |c: &[f64; 4]| {
            let (mut re, mut im) = (0.0, 0.0);
            for (k, ck) in c.iter().enumerate() {
                re += ck * (k as f64 * w).cos();
                im -= ck * (k as f64 * w).sin();
            }
            re.hypot(im)
        };
        let mag = h(&a) / h(&b);
        assert!((mag - 0.5f64.sqrt()).abs() < 1e-12, "{mag}");
    }

    #[test]
    fn rejects_bad_input() {
        let mut s = Vec::new();
        let mut out = [0.0; 3];
        assert!(opensim_lowpass_iir(&[1.0, 2.0, 3.0], 0.01, 6.0, &mut out, &mut s).is_err());
        let mut out = [0.0; 5];
        assert!(opensim_lowpass_iir(&[1.0; 5], 0.01, 60.0, &mut out, &mut s).is_err());
        assert!(opensim_filter_padded(&[1.0, f64::NAN, 3.0], 0.01, 6.0).is_err());
    }
}
