//! Digital Butterworth filter design in second-order sections (docs/theory/signal.md, Eqs. 1–5).
//!
//! The analog prototype of order N has its poles on the unit circle at
//! `p_k = exp(iπ(2k + N + 1)/(2N))`, k = 0..N−1 (Eq. 1). The cut-off is prewarped,
//! `K = tan(π f_c / f_s)` (Eq. 2), so that the bilinear transform `s = (1 − z⁻¹)/(1 + z⁻¹)`
//! maps the analog −3 dB point exactly onto `f_c`. Each conjugate pole pair with
//! `q = −2 Re p_k` becomes one section (Eqs. 3–4); an odd order adds a first-order section (Eq. 5).

use crate::error::{Result, SignalError, check_rate};

/// One second-order section, `H(z) = (b0 + b1 z⁻¹ + b2 z⁻²) / (1 + a1 z⁻¹ + a2 z⁻²)`.
/// A first-order section has `b2 = a2 = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Biquad {
    /// Numerator coefficient of z⁰.
    pub b0: f64,
    /// Numerator coefficient of z⁻¹.
    pub b1: f64,
    /// Numerator coefficient of z⁻².
    pub b2: f64,
    /// Denominator coefficient of z⁻¹ (a0 = 1).
    pub a1: f64,
    /// Denominator coefficient of z⁻².
    pub a2: f64,
}

impl Biquad {
    /// Gain at zero frequency, `H(1)`.
    pub fn dc_gain(&self) -> f64 {
        (self.b0 + self.b1 + self.b2) / (1.0 + self.a1 + self.a2)
    }

    /// True for a first-order section (`b2 = a2 = 0`).
    pub fn is_first_order(&self) -> bool {
        self.b2 == 0.0 && self.a2 == 0.0
    }

    /// Complex response `H(e^{iω})` at normalised angular frequency `omega` (rad/sample),
    /// as (real, imaginary).
    pub fn response(&self, omega: f64) -> (f64, f64) {
        // z⁻¹ = e^{−iω}, z⁻² = e^{−2iω}
        let (c1, s1) = (omega.cos(), -omega.sin());
        let (c2, s2) = ((2.0 * omega).cos(), -(2.0 * omega).sin());
        let nr = self.b0 + self.b1 * c1 + self.b2 * c2;
        let ni = self.b1 * s1 + self.b2 * s2;
        let dr = 1.0 + self.a1 * c1 + self.a2 * c2;
        let di = self.a1 * s1 + self.a2 * s2;
        let den = dr * dr + di * di;
        ((nr * dr + ni * di) / den, (ni * dr - nr * di) / den)
    }
}

/// Pass band of a Butterworth filter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BandType {
    /// Passes frequencies below the cut-off.
    LowPass,
    /// Passes frequencies above the cut-off.
    HighPass,
}

/// A digital IIR filter as a cascade of second-order sections (applied in order).
#[derive(Debug, Clone, PartialEq)]
pub struct Sos {
    /// The sections, first applied first.
    pub sections: Vec<Biquad>,
}

impl Sos {
    /// Magnitude of the frequency response at `freq_hz` for sampling rate `rate_hz`
    /// (one pass; a forward-backward pass has the square of this).
    pub fn magnitude(&self, freq_hz: f64, rate_hz: f64) -> f64 {
        let omega = 2.0 * std::f64::consts::PI * freq_hz / rate_hz;
        self.sections
            .iter()
            .map(|s| {
                let (re, im) = s.response(omega);
                re.hypot(im)
            })
            .product()
    }

    /// Filter order (number of poles).
    pub fn order(&self) -> usize {
        self.sections.iter().map(|s| if s.is_first_order() { 1 } else { 2 }).sum()
    }
}

/// Checks `0 < cutoff < rate/2`.
pub(crate) fn check_cutoff(cutoff_hz: f64, rate_hz: f64) -> Result<()> {
    check_rate(rate_hz)?;
    let nyquist_hz = rate_hz / 2.0;
    if !(cutoff_hz.is_finite() && cutoff_hz > 0.0 && cutoff_hz < nyquist_hz) {
        return Err(SignalError::BadCutoff { cutoff_hz, nyquist_hz, rate_hz });
    }
    Ok(())
}

/// Designs a Butterworth filter of `order` (1 to 20) with −3 dB point `cutoff_hz` for a
/// signal sampled at `rate_hz`, from the prewarped warped-frequency value
/// `K = tan(π f_c / f_s)` (Eq. 2).
///
/// Sections: the first-order section first (odd orders), then pole pairs from the lowest to the
/// highest quality factor, as scipy's `butter(..., output='sos')` orders them.
pub fn butterworth(order: usize, cutoff_hz: f64, rate_hz: f64, band: BandType) -> Result<Sos> {
    check_cutoff(cutoff_hz, rate_hz)?;
    let k = (std::f64::consts::PI * cutoff_hz / rate_hz).tan();
    butterworth_warped(order, k, band)
}

/// Designs a Butterworth filter from the warped cut-off `k = tan(π f_c/f_s)` directly
/// (used by the double-pass correction, which scales `k`; see [`crate::filtfilt`]).
pub fn butterworth_warped(order: usize, k: f64, band: BandType) -> Result<Sos> {
    if !(1..=20).contains(&order) {
        return Err(SignalError::BadParameter {
            name: "filter order",
            value: order.to_string(),
            hint: "must be 1 to 20",
        });
    }
    if !(k.is_finite() && k > 0.0) {
        return Err(SignalError::BadParameter {
            name: "warped cut-off tan(pi fc/fs)",
            value: k.to_string(),
            hint: "must be positive: the cut-off must lie below the Nyquist frequency",
        });
    }
    let n = order as f64;
    let mut sections = Vec::with_capacity(order.div_ceil(2));
    let k2 = k * k;
    if !order.is_multiple_of(2) {
        // Eq. 5: H(s) = K/(s + K) → (K(1 + z⁻¹)) / ((1 + K) + (K − 1) z⁻¹), low-pass;
        //        H(s) = s/(s + K) → (1 − z⁻¹) / ((1 + K) + (K − 1) z⁻¹), high-pass.
        let a0 = 1.0 + k;
        let (b0, b1) = match band {
            BandType::LowPass => (k / a0, k / a0),
            BandType::HighPass => (1.0 / a0, -1.0 / a0),
        };
        sections.push(Biquad { b0, b1, b2: 0.0, a1: (k - 1.0) / a0, a2: 0.0 });
    }
    // Pole pairs k = 0..N/2: p = exp(iπ(2j + N + 1)/(2N)); q = −2 Re p = 2 sin(π(2j + 1)/(2N)).
    // Largest q (lowest Q) first.
    for j in (0..order / 2).rev() {
        let q = 2.0 * (std::f64::consts::PI * (2.0 * j as f64 + 1.0) / (2.0 * n)).sin();
        // Eq. 3: denominator (1 + qK + K²) + 2(K² − 1) z⁻¹ + (1 − qK + K²) z⁻²
        let a0 = 1.0 + q * k + k2;
        let a1 = 2.0 * (k2 - 1.0) / a0;
        let a2 = (1.0 - q * k + k2) / a0;
        // Eq. 4: numerator K²(1 + z⁻¹)² (low-pass) or (1 − z⁻¹)² (high-pass)
        let (b0, b1, b2) = match band {
            BandType::LowPass => (k2 / a0, 2.0 * k2 / a0, k2 / a0),
            BandType::HighPass => (1.0 / a0, -2.0 / a0, 1.0 / a0),
        };
        sections.push(Biquad { b0, b1, b2, a1, a2 });
    }
    Ok(Sos { sections })
}
