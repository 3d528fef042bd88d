//! Comparison metrics: RMSE per axis and in 2-D (seed 003_64053849cb45ee17, Eqs. 15–16, the
//! sampled form of Eq. 14), maximum absolute deviation, Pearson correlation.

use crate::error::{Result, SignalError, check_finite};

fn pair(what: &'static str, a: &[f64], b: &[f64]) -> Result<()> {
    if a.len() != b.len() {
        return Err(SignalError::LengthMismatch { what, a: a.len(), b: b.len() });
    }
    if a.is_empty() {
        return Err(SignalError::TooShort { what, len: 0, min: 1 });
    }
    check_finite(what, a)?;
    check_finite(what, b)
}

/// `RMSE = sqrt(1/N Σ (a_i − b_i)²)` (seed 003, Eq. 15), in the unit of the inputs.
pub fn rmse(a: &[f64], b: &[f64]) -> Result<f64> {
    pair("RMSE", a, b)?;
    let s: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
    Ok((s / a.len() as f64).sqrt())
}

/// `RMSE_2D = sqrt(1/N Σ [(X_i^a − X_i^b)² + (Y_i^a − Y_i^b)²])` (seed 003, Eq. 16).
pub fn rmse_2d(xa: &[f64], ya: &[f64], xb: &[f64], yb: &[f64]) -> Result<f64> {
    pair("RMSE 2-D (x)", xa, xb)?;
    pair("RMSE 2-D (y)", ya, yb)?;
    if xa.len() != ya.len() {
        return Err(SignalError::LengthMismatch { what: "RMSE 2-D", a: xa.len(), b: ya.len() });
    }
    let s: f64 = (0..xa.len()).map(|i| (xa[i] - xb[i]).powi(2) + (ya[i] - yb[i]).powi(2)).sum();
    Ok((s / xa.len() as f64).sqrt())
}

/// `max_i |a_i − b_i|`.
pub fn max_abs_deviation(a: &[f64], b: &[f64]) -> Result<f64> {
    pair("maximum absolute deviation", a, b)?;
    Ok(a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max))
}

/// Pearson correlation coefficient `r = Σ(a − ā)(b − b̄) / sqrt(Σ(a − ā)² Σ(b − b̄)²)`.
/// Errors when either signal is constant (r undefined) or shorter than 2 samples.
pub fn pearson(a: &[f64], b: &[f64]) -> Result<f64> {
    pair("correlation", a, b)?;
    if a.len() < 2 {
        return Err(SignalError::TooShort { what: "correlation", len: a.len(), min: 2 });
    }
    let n = a.len() as f64;
    let ma = a.iter().sum::<f64>() / n;
    let mb = b.iter().sum::<f64>() / n;
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    if saa == 0.0 || sbb == 0.0 {
        return Err(SignalError::BadParameter {
            name: "signal variance",
            value: "0".into(),
            hint: "correlation is undefined for a constant signal",
        });
    }
    Ok(sab / (saa * sbb).sqrt())
}
