//! Zero-lag (forward-backward) filtering with odd-reflection edge padding and steady-state
//! initial conditions, as scipy's `sosfiltfilt` (docs/theory/signal.md, Eqs. 6–10), and the
//! double-pass cut-off correction (Winter 2009, §3.4.4.3; Eqs. 11–13).
//!
//! "4th-order zero-lag Butterworth at 6 Hz" (CONVENTIONS.md) is [`ZeroLag::lowpass`]`(4, 6.0,
//! rate)`: a 2nd-order filter run forward and backward whose warped cut-off is divided by
//! `C = (2^(1/2) − 1)^(1/4) ≈ 0.802`, so that the double pass is −3 dB at exactly 6 Hz.

use crate::butterworth::{BandType, Biquad, Sos, butterworth, butterworth_warped, check_cutoff};
use crate::error::{Result, SignalError, check_finite};

/// Winter's correction factor for `n_passes` passes of a Butterworth filter of `order`:
/// `C = (2^(1/n_passes) − 1)^(1/(2·order))` (Eq. 11). The low-pass warped cut-off is divided by
/// C, the high-pass one multiplied by C.
pub fn double_pass_correction(order: usize, n_passes: usize) -> f64 {
    let n = n_passes.max(1) as f64;
    let o = order.max(1) as f64;
    (2f64.powf(1.0 / n) - 1.0).powf(1.0 / (2.0 * o))
}

/// Edge padding length scipy's `sosfiltfilt` uses by default:
/// `3 · (2·n_sections + 1 − min(#(b2 = 0), #(a2 = 0)))`, which is `3·(order + 1)`
/// for a Butterworth cascade.
pub fn default_padlen(sos: &Sos) -> usize {
    let nb = sos.sections.iter().filter(|s| s.b2 == 0.0).count();
    let na = sos.sections.iter().filter(|s| s.a2 == 0.0).count();
    3 * (2 * sos.sections.len() + 1 - nb.min(na))
}

/// Steady-state states of each section (transposed direct form II) for a unit step input,
/// scaled by the DC gain of the sections before it, as scipy's `sosfilt_zi` (Eq. 8).
pub fn sosfilt_zi(sos: &Sos) -> Vec<[f64; 2]> {
    let mut scale = 1.0;
    sos.sections
        .iter()
        .map(|s| {
            let g = s.dc_gain();
            // y = g, z1 = g − b0, z2 = b2 − a2·g
            let zi = [scale * (g - s.b0), scale * (s.b2 - s.a2 * g)];
            scale *= g;
            zi
        })
        .collect()
}

/// Runs the cascade over `x` in place with states `z` (transposed direct form II, Eq. 7).
fn sosfilt_in_place(sections: &[Biquad], z: &mut [[f64; 2]], x: &mut [f64]) {
    for (s, zs) in sections.iter().zip(z.iter_mut()) {
        let (mut z1, mut z2) = (zs[0], zs[1]);
        for v in x.iter_mut() {
            // y = b0 x + z1; z1 ← b1 x − a1 y + z2; z2 ← b2 x − a2 y
            let xin = *v;
            let y = s.b0 * xin + z1;
            z1 = s.b1 * xin - s.a1 * y + z2;
            z2 = s.b2 * xin - s.a2 * y;
            *v = y;
        }
        zs[0] = z1;
        zs[1] = z2;
    }
}

/// A zero-lag filter: a designed cascade, its padding length, its steady-state states and a
/// scratch buffer, so that filtering many channels allocates nothing per call once the buffer
/// has grown to the longest signal.
#[derive(Debug, Clone)]
pub struct ZeroLag {
    sos: Sos,
    padlen: usize,
    zi: Vec<[f64; 2]>,
    z: Vec<[f64; 2]>,
    ext: Vec<f64>,
    copy: Vec<f64>,
    /// Human-readable description for output headers, e.g.
    /// "Butterworth low-pass, 2nd order forward-backward (4th order zero-lag), -3 dB at 6 Hz".
    pub description: String,
}

impl ZeroLag {
    /// A zero-lag filter from any cascade, with scipy's default padding (odd reflection of
    /// [`default_padlen`] samples).
    pub fn from_sos(sos: Sos, description: impl Into<String>) -> ZeroLag {
        let padlen = default_padlen(&sos);
        let zi = sosfilt_zi(&sos);
        let z = zi.clone();
        ZeroLag {
            sos,
            padlen,
            zi,
            z,
            ext: Vec::new(),
            copy: Vec::new(),
            description: description.into(),
        }
    }

    /// Zero-lag Butterworth low-pass of total (effective) order `zero_lag_order` (even, 2–20):
    /// a filter of half that order run forward and backward, its cut-off corrected for the
    /// double pass (Eq. 12), so that the combined response is −3 dB at `cutoff_hz`.
    pub fn lowpass(zero_lag_order: usize, cutoff_hz: f64, rate_hz: f64) -> Result<ZeroLag> {
        Self::corrected(zero_lag_order, cutoff_hz, rate_hz, BandType::LowPass)
    }

    /// Zero-lag Butterworth high-pass, as [`ZeroLag::lowpass`] with the correction applied the
    /// other way (Eq. 13).
    pub fn highpass(zero_lag_order: usize, cutoff_hz: f64, rate_hz: f64) -> Result<ZeroLag> {
        Self::corrected(zero_lag_order, cutoff_hz, rate_hz, BandType::HighPass)
    }

    /// Forward-backward Butterworth of single-pass `order` with NO cut-off correction, i.e.
    /// scipy's `sosfiltfilt(butter(order, fc, output='sos'), x)`: −6 dB at `cutoff_hz`.
    pub fn uncorrected(
        order: usize,
        cutoff_hz: f64,
        rate_hz: f64,
        band: BandType,
    ) -> Result<ZeroLag> {
        let sos = butterworth(order, cutoff_hz, rate_hz, band)?;
        Ok(Self::from_sos(
            sos,
            format!(
                "Butterworth {band:?}, order {order} forward-backward, uncorrected cut-off {cutoff_hz} Hz"
            ),
        ))
    }

    fn corrected(
        zero_lag_order: usize,
        cutoff_hz: f64,
        rate_hz: f64,
        band: BandType,
    ) -> Result<ZeroLag> {
        if zero_lag_order < 2 || !zero_lag_order.is_multiple_of(2) || zero_lag_order > 20 {
            return Err(SignalError::BadParameter {
                name: "zero-lag filter order",
                value: zero_lag_order.to_string(),
                hint: "must be even, 2 to 20 (a forward-backward pass doubles the order)",
            });
        }
        check_cutoff(cutoff_hz, rate_hz)?;
        let order = zero_lag_order / 2;
        let c = double_pass_correction(order, 2);
        let k = (std::f64::consts::PI * cutoff_hz / rate_hz).tan();
        let k = match band {
            BandType::LowPass => k / c,
            BandType::HighPass => k * c,
        };
        // The corrected warped cut-off must still lie below Nyquist (tan finite, positive).
        if !(k.is_finite() && k > 0.0 && k < 1e12) {
            return Err(SignalError::BadCutoff { cutoff_hz, nyquist_hz: rate_hz / 2.0, rate_hz });
        }
        let sos = butterworth_warped(order, k, band)?;
        let kind = match band {
            BandType::LowPass => "low-pass",
            BandType::HighPass => "high-pass",
        };
        Ok(Self::from_sos(
            sos,
            format!(
                "Butterworth {kind}, order {order} forward-backward ({zero_lag_order}th order zero-lag), \
                 cut-off corrected for the double pass (C = {c:.4}), -3 dB at {cutoff_hz} Hz"
            ),
        ))
    }

    /// The designed cascade (one pass).
    pub fn sos(&self) -> &Sos {
        &self.sos
    }

    /// Samples of odd-reflection padding at each end.
    pub fn padlen(&self) -> usize {
        self.padlen
    }

    /// Sets the padding length (scipy's `padlen`); 0 disables padding.
    pub fn set_padlen(&mut self, padlen: usize) {
        self.padlen = padlen;
    }

    /// Magnitude of the forward-backward response at `freq_hz` (the square of one pass).
    pub fn magnitude(&self, freq_hz: f64, rate_hz: f64) -> f64 {
        self.sos.magnitude(freq_hz, rate_hz).powi(2)
    }

    /// Filters `x` forward and backward into `out` (same length). Errors when `x` has NaN or
    /// is not longer than the padding, or when the lengths differ.
    ///
    /// Steps (Eqs. 6–10): extend by odd reflection, `2x₀ − x_{p..1}` before and
    /// `2x_{n−1} − x_{n−2..n−1−p}` after; filter forward from steady state `zi·ext₀`; filter the
    /// reversed result from `zi·y_last`; reverse and drop the padding.
    pub fn filter(&mut self, x: &[f64], out: &mut [f64]) -> Result<()> {
        if x.len() != out.len() {
            return Err(SignalError::LengthMismatch {
                what: "zero-lag filter",
                a: x.len(),
                b: out.len(),
            });
        }
        check_finite("zero-lag filter", x)?;
        let n = x.len();
        let p = self.padlen;
        if n <= p || n < 2 {
            return Err(SignalError::TooShort {
                what: "zero-lag filter",
                len: n,
                min: (p + 1).max(2),
            });
        }
        let (first, last) = (x[0], x[n - 1]); // ok: n >= 2
        self.ext.clear();
        self.ext.reserve(n + 2 * p);
        // ext = [2x₀ − x_p, …, 2x₀ − x₁, x₀ … x_{n−1}, 2x_{n−1} − x_{n−2}, …, 2x_{n−1} − x_{n−1−p}]
        self.ext.extend(x[1..=p].iter().rev().map(|v| 2.0 * first - v));
        self.ext.extend_from_slice(x);
        self.ext.extend(x[n - 1 - p..n - 1].iter().rev().map(|v| 2.0 * last - v));
        // Forward pass from the steady state of the first extended sample.
        let e0 = self.ext[0]; // ok: ext has n + 2p >= 2 samples
        for (z, zi) in self.z.iter_mut().zip(&self.zi) {
            *z = [zi[0] * e0, zi[1] * e0];
        }
        sosfilt_in_place(&self.sos.sections, &mut self.z, &mut self.ext);
        // Backward pass from the steady state of the last forward output.
        self.ext.reverse();
        let y0 = self.ext[0]; // ok: as above
        for (z, zi) in self.z.iter_mut().zip(&self.zi) {
            *z = [zi[0] * y0, zi[1] * y0];
        }
        sosfilt_in_place(&self.sos.sections, &mut self.z, &mut self.ext);
        // out[i] = backward-pass output at reversed index.
        for (o, v) in out.iter_mut().zip(self.ext[p..p + n].iter().rev()) {
            *o = *v;
        }
        Ok(())
    }

    /// Filters `x` in place (copies it into an internal buffer first).
    pub fn filter_in_place(&mut self, x: &mut [f64]) -> Result<()> {
        let mut copy = std::mem::take(&mut self.copy);
        copy.clear();
        copy.extend_from_slice(x);
        let r = self.filter(&copy, x);
        self.copy = copy;
        r
    }

    /// Filters every column of a row-major `rows × cols` matrix in place, skipping columns that
    /// contain NaN (returned as their indices so the caller can report them).
    pub fn filter_columns(&mut self, data: &mut [f64], cols: usize) -> Result<Vec<usize>> {
        if cols == 0 {
            return Ok(Vec::new());
        }
        let rows = data.len() / cols;
        let mut col = vec![0.0; rows];
        let mut out = vec![0.0; rows];
        let mut skipped = Vec::new();
        for c in 0..cols {
            for (r, v) in col.iter_mut().enumerate() {
                *v = data[r * cols + c];
            }
            if col.iter().any(|v| !v.is_finite()) {
                skipped.push(c);
                continue;
            }
            self.filter(&col, &mut out)?;
            for (r, v) in out.iter().enumerate() {
                data[r * cols + c] = *v;
            }
        }
        Ok(skipped)
    }
}

/// Convenience: zero-lag filters `x` with `filter` and returns a new vector.
pub fn filtfilt(filter: &mut ZeroLag, x: &[f64]) -> Result<Vec<f64>> {
    let mut out = vec![0.0; x.len()];
    filter.filter(x, &mut out)?;
    Ok(out)
}
