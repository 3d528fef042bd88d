//! Windows of a sampled series by gait cycle: the samples of one cycle, whether a cycle's
//! samples are all known, and the mean cycle (each cycle normalised to `points` samples from 0
//! to 100 % by a not-a-knot spline, then the mean and sample SD across cycles), as
//! `exodyn analyze` writes its `cycles.csv`.
//!
//! A cycle from `start` to `end` [s] covers the samples from the one nearest `start` to the
//! one nearest `end` (both included), times in the series' own time base.

use crate::GaitError;
use exodyn_signal::normalize_cycle;

/// Index of the sample of `time` (ascending) nearest `t`.
pub fn nearest_sample(time: &[f64], t: f64) -> usize {
    let i = time.partition_point(|x| *x < t);
    match (i.checked_sub(1), time.get(i)) {
        (Some(j), Some(b)) if (t - time[j]) <= (b - t) => j, // ok: j < i <= len
        (Some(j), None) => j,
        _ => i.min(time.len().saturating_sub(1)),
    }
}

/// Sample range `a..=b` of the cycle `[start, end]` [s]; `None` when the cycle lies outside
/// the series or covers fewer than 3 samples.
pub fn cycle_samples(
    time: &[f64],
    start: f64,
    end: f64,
) -> Option<std::ops::RangeInclusive<usize>> {
    let (first, last) = (*time.first()?, *time.last()?);
    let half = if time.len() > 1 { 0.5 * (last - first) / (time.len() - 1) as f64 } else { 0.0 };
    if !(start >= first - half && end <= last + half && end > start) {
        return None;
    }
    let (a, b) = (nearest_sample(time, start), nearest_sample(time, end));
    (b >= a + 2).then_some(a..=b)
}

/// Whether every sample of every series is finite inside the cycle `[start, end]`.
pub fn cycle_complete(time: &[f64], series: &[&[f64]], start: f64, end: f64) -> bool {
    cycle_samples(time, start, end).is_some_and(|r| {
        series.iter().all(|s| s.get(r.clone()).is_some_and(|w| w.iter().all(|v| v.is_finite())))
    })
}

/// The mean cycle of several series over several cycles.
#[derive(Debug, Clone, PartialEq)]
pub struct MeanCycle {
    /// 0 … 100 % of the cycle, `points` values.
    pub percent: Vec<f64>,
    /// Per series, the mean over the cycles at each percent.
    pub mean: Vec<Vec<f64>>,
    /// Per series, the sample standard deviation (0 for one cycle).
    pub sd: Vec<Vec<f64>>,
    /// Mean cycle duration [s].
    pub duration_s: f64,
    /// Number of cycles averaged.
    pub cycles: usize,
}

/// The mean cycle of `series` (each sampled at `time`) over `cycles` (`(start, end)` [s]).
/// Errors when a cycle is outside the series or a series has an unknown (non-finite) sample in
/// one of them: the caller chooses the cycles ([`cycle_complete`]).
pub fn mean_cycle(
    time: &[f64],
    series: &[&[f64]],
    cycles: &[(f64, f64)],
    points: usize,
) -> Result<MeanCycle, GaitError> {
    if cycles.is_empty() || points < 2 {
        return Err(GaitError::InvalidInput {
            what: format!("{} cycles, {points} points", cycles.len()),
            hint: "give at least one cycle and 2 points (101: 0, 1, …, 100 %)".into(),
        });
    }
    // curves[j][k]: series j over cycle k, normalised
    let mut curves: Vec<Vec<Vec<f64>>> = vec![Vec::with_capacity(cycles.len()); series.len()];
    let mut duration = 0.0;
    for (k, &(start, end)) in cycles.iter().enumerate() {
        let bad = || GaitError::InvalidInput {
            what: format!("cycle {} ({start:.4} .. {end:.4} s)", k + 1),
            hint: "the cycle must lie inside the series with every sample known".into(),
        };
        let r = cycle_samples(time, start, end).ok_or_else(bad)?;
        duration += time[*r.end()] - time[*r.start()]; // ok: cycle_samples returns indices of time
        for (j, s) in series.iter().enumerate() {
            let w = s.get(r.clone()).ok_or_else(bad)?;
            if !w.iter().all(|v| v.is_finite()) {
                return Err(bad());
            }
            let c = normalize_cycle(w, points).map_err(|e| GaitError::InvalidInput {
                what: format!("cycle {}: {e}", k + 1),
                hint: "check the series".into(),
            })?;
            curves[j].push(c);
        }
    }
    let n = cycles.len() as f64;
    let (mut mean, mut sd) = (Vec::with_capacity(series.len()), Vec::with_capacity(series.len()));
    for c in &curves {
        let m: Vec<f64> = (0..points).map(|i| c.iter().map(|x| x[i]).sum::<f64>() / n).collect();
        let s = (0..points)
            .map(|i| {
                if c.len() > 1 {
                    (c.iter().map(|x| (x[i] - m[i]).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
                } else {
                    0.0
                }
            })
            .collect();
        mean.push(m);
        sd.push(s);
    }
    Ok(MeanCycle {
        percent: (0..points).map(|i| 100.0 * i as f64 / (points - 1) as f64).collect(),
        mean,
        sd,
        duration_s: duration / n,
        cycles: cycles.len(),
    })
}
