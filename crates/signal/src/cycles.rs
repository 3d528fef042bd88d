//! Cycle time normalisation (0–100 % at N points, 101 by default) and cycle period from peaks.

use crate::cubic_spline::{CubicSpline, EndCondition};
use crate::error::{Result, SignalError, check_finite, check_rate};
use crate::resample::{Interpolation, resample};

/// Default number of points of a normalised cycle (0, 1, …, 100 %).
pub const DEFAULT_CYCLE_POINTS: usize = 101;

/// Resamples one cycle `x` (first sample = 0 %, last sample = 100 %, uniformly sampled) to
/// `n_points` equally spaced points from 0 to 100 % with a not-a-knot cubic spline.
pub fn normalize_cycle(x: &[f64], n_points: usize) -> Result<Vec<f64>> {
    if n_points < 2 {
        return Err(SignalError::BadParameter {
            name: "cycle points",
            value: n_points.to_string(),
            hint: "at least 2 (101 gives 0, 1, …, 100 %)",
        });
    }
    if x.len() < 2 {
        return Err(SignalError::TooShort { what: "cycle normalisation", len: x.len(), min: 2 });
    }
    let t: Vec<f64> = (0..x.len()).map(|i| i as f64 / (x.len() - 1) as f64).collect();
    let u: Vec<f64> = (0..n_points).map(|i| i as f64 / (n_points - 1) as f64).collect();
    resample(&t, x, &u, Interpolation::Spline)
}

/// Resamples the part of `(t, x)` from `t_start` to `t_end` (s, within the signal) to
/// `n_points` equally spaced times, by spline over the whole signal.
pub fn normalize_between(
    t: &[f64],
    x: &[f64],
    t_start: f64,
    t_end: f64,
    n_points: usize,
) -> Result<Vec<f64>> {
    if t_end.partial_cmp(&t_start) != Some(std::cmp::Ordering::Greater) || n_points < 2 {
        return Err(SignalError::BadParameter {
            name: "cycle",
            value: format!("{t_start}..{t_end} s, {n_points} points"),
            hint: "the cycle must end after it starts and have at least 2 points",
        });
    }
    let u: Vec<f64> = (0..n_points)
        .map(|i| t_start + (t_end - t_start) * i as f64 / (n_points - 1) as f64)
        .collect();
    resample(t, x, &u, Interpolation::Spline)
}

/// Peaks of a periodic signal and the period they imply.
#[derive(Debug, Clone, PartialEq)]
pub struct CyclePeaks {
    /// Peak times, s from the first sample (refined by parabolic interpolation).
    pub peak_times_s: Vec<f64>,
    /// Mean time between consecutive peaks, s.
    pub period_s: f64,
    /// Standard deviation of the times between peaks, s (0 for two peaks).
    pub period_std_s: f64,
}

/// Finds the maxima of `x` (sampled at `rate_hz`) that rise above `min + level·(max − min)`
/// (`level` in 0–1, e.g. 0.5) and are at least `min_distance_s` apart (the higher one wins), and
/// returns the mean period between them. Errors when fewer than two peaks are found.
pub fn cycle_period_from_peaks(
    x: &[f64],
    rate_hz: f64,
    level: f64,
    min_distance_s: f64,
) -> Result<CyclePeaks> {
    check_rate(rate_hz)?;
    check_finite("cycle period", x)?;
    if x.len() < 3 {
        return Err(SignalError::TooShort { what: "cycle period", len: x.len(), min: 3 });
    }
    if !(0.0..1.0).contains(&level) {
        return Err(SignalError::BadParameter {
            name: "peak level",
            value: level.to_string(),
            hint: "a fraction of the signal's range, 0 to 1",
        });
    }
    let lo = x.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let threshold = lo + level * (hi - lo);
    let min_dist = (min_distance_s * rate_hz).max(1.0);
    let mut peaks: Vec<(f64, f64)> = Vec::new(); // (time in samples, height)
    for i in 1..x.len() - 1 {
        if x[i] > threshold && x[i] > x[i - 1] && x[i] >= x[i + 1] {
            // parabola through three samples: offset = (x₋ − x₊) / (2(x₋ − 2x₀ + x₊))
            let den = x[i - 1] - 2.0 * x[i] + x[i + 1];
            let off = if den != 0.0 { 0.5 * (x[i - 1] - x[i + 1]) / den } else { 0.0 };
            let p = (i as f64 + off, x[i]);
            match peaks.last_mut() {
                Some(last) if p.0 - last.0 < min_dist => {
                    if p.1 > last.1 {
                        *last = p;
                    }
                }
                _ => peaks.push(p),
            }
        }
    }
    if peaks.len() < 2 {
        return Err(SignalError::TooShort {
            what: "cycle period (peaks found)",
            len: peaks.len(),
            min: 2,
        });
    }
    let times: Vec<f64> = peaks.iter().map(|p| p.0 / rate_hz).collect();
    let d: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    let mean = d.iter().sum::<f64>() / d.len() as f64;
    let var = d.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / d.len() as f64;
    Ok(CyclePeaks { peak_times_s: times, period_s: mean, period_std_s: var.sqrt() })
}

/// A cubic spline through a uniformly sampled cycle, for evaluation at arbitrary phase
/// (0 = start, 1 = end).
pub fn cycle_spline(x: &[f64]) -> Result<CubicSpline> {
    let t: Vec<f64> = (0..x.len()).map(|i| i as f64 / (x.len().max(2) - 1) as f64).collect();
    CubicSpline::new(&t, x, EndCondition::NotAKnot)
}
