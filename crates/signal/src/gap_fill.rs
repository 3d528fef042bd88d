//! Cubic-spline gap filling with a maximum gap length (CONVENTIONS.md: up to 10 frames by
//! default; longer gaps stay NaN and are reported).
//!
//! Each interior gap (a run of NaN samples with valid samples on both sides) of at most
//! `max_gap` samples is filled from a not-a-knot cubic spline through up to [`CONTEXT`] valid
//! samples on each side (stopping at the next gap), with the sample index as abscissa. Gaps at
//! the start or end are never extrapolated.

use crate::cubic_spline::{CubicSpline, EndCondition};
use crate::error::{Result, SignalError};

/// Default longest gap filled, in samples.
pub const DEFAULT_MAX_GAP: usize = 10;

/// Valid samples taken on each side of a gap for its spline.
pub const CONTEXT: usize = 8;

/// A run of missing samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Gap {
    /// Index of the first missing sample.
    pub start: usize,
    /// Number of missing samples.
    pub len: usize,
}

/// What [`fill_gaps`] did.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct GapReport {
    /// Gaps that were filled.
    pub filled: Vec<Gap>,
    /// Gaps left as NaN: longer than the maximum, at an end, or without enough neighbours.
    pub unfilled: Vec<Gap>,
}

impl GapReport {
    /// Number of samples still missing.
    pub fn missing(&self) -> usize {
        self.unfilled.iter().map(|g| g.len).sum()
    }
}

/// The runs of NaN in `x`.
pub fn find_gaps(x: &[f64]) -> Vec<Gap> {
    let mut gaps = Vec::new();
    let mut i = 0;
    while i < x.len() {
        if x[i].is_nan() {
            let start = i;
            while i < x.len() && x[i].is_nan() {
                i += 1;
            }
            gaps.push(Gap { start, len: i - start });
        } else {
            i += 1;
        }
    }
    gaps
}

/// Fills gaps of at most `max_gap` samples in place; see the module doc. Infinite samples are
/// an error (only NaN marks a gap).
pub fn fill_gaps(x: &mut [f64], max_gap: usize) -> Result<GapReport> {
    if let Some(index) = x.iter().position(|v| v.is_infinite()) {
        return Err(SignalError::NonFinite { what: "gap filling", index });
    }
    let mut report = GapReport::default();
    let gaps = find_gaps(x);
    let mut ts = Vec::with_capacity(2 * CONTEXT);
    let mut ys = Vec::with_capacity(2 * CONTEXT);
    for g in gaps {
        let end = g.start + g.len; // first valid sample after the gap
        if g.len > max_gap || g.start == 0 || end >= x.len() {
            report.unfilled.push(g);
            continue;
        }
        ts.clear();
        ys.clear();
        // up to CONTEXT valid samples before the gap, stopping at NaN …
        let before = (0..g.start).rev().take(CONTEXT).take_while(|&i| !x[i].is_nan());
        let mut left: Vec<usize> = before.collect();
        left.reverse();
        // … and after it.
        let right = (end..x.len()).take(CONTEXT).take_while(|&i| !x[i].is_nan());
        for i in left.into_iter().chain(right) {
            ts.push(i as f64);
            ys.push(x[i]);
        }
        let spline = CubicSpline::new(&ts, &ys, EndCondition::NotAKnot)?;
        for (i, v) in x.iter_mut().enumerate().skip(g.start).take(g.len) {
            *v = spline.eval(i as f64);
        }
        report.filled.push(g);
    }
    Ok(report)
}
