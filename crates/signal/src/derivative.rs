//! Derivatives of uniformly sampled signals by finite differences (docs/theory/signal.md,
//! Eqs. 20–21). For derivatives of noisy data filter first, or use a smoothing spline
//! ([`crate::smoothing_spline`]).

use crate::error::{Result, SignalError, check_finite, check_rate};

fn check(what: &'static str, x: &[f64], out: &[f64], dt: f64, min: usize) -> Result<()> {
    if x.len() != out.len() {
        return Err(SignalError::LengthMismatch { what, a: x.len(), b: out.len() });
    }
    if x.len() < min {
        return Err(SignalError::TooShort { what, len: x.len(), min });
    }
    check_rate(1.0 / dt)?;
    check_finite(what, x)
}

/// First derivative with step `dt` s into `out`: central differences
/// `(x_{i+1} − x_{i−1})/(2 dt)` inside and second-order one-sided differences
/// `(−3x₀ + 4x₁ − x₂)/(2 dt)` at the ends (Eq. 20); exact for quadratics. Needs 3 samples.
pub fn central_difference(x: &[f64], dt: f64, out: &mut [f64]) -> Result<()> {
    check("central difference", x, out, dt, 3)?;
    let n = x.len();
    for i in 1..n - 1 {
        out[i] = (x[i + 1] - x[i - 1]) / (2.0 * dt);
    }
    out[0] = (-3.0 * x[0] + 4.0 * x[1] - x[2]) / (2.0 * dt);
    out[n - 1] = (3.0 * x[n - 1] - 4.0 * x[n - 2] + x[n - 3]) / (2.0 * dt);
    Ok(())
}

/// Second derivative with step `dt` s into `out`: `(x_{i+1} − 2x_i + x_{i−1})/dt²` inside and
/// `(2x₀ − 5x₁ + 4x₂ − x₃)/dt²` at the ends (Eq. 21); exact for cubics. Needs 4 samples.
pub fn second_difference(x: &[f64], dt: f64, out: &mut [f64]) -> Result<()> {
    check("second difference", x, out, dt, 4)?;
    let n = x.len();
    let dt2 = dt * dt;
    for i in 1..n - 1 {
        out[i] = (x[i + 1] - 2.0 * x[i] + x[i - 1]) / dt2;
    }
    out[0] = (2.0 * x[0] - 5.0 * x[1] + 4.0 * x[2] - x[3]) / dt2;
    out[n - 1] = (2.0 * x[n - 1] - 5.0 * x[n - 2] + 4.0 * x[n - 3] - x[n - 4]) / dt2;
    Ok(())
}
