//! Gait cycles: from a foot strike to the next foot strike of the same foot (CONVENTIONS.md),
//! with the foot's own foot off and the opposite foot's off and strike inside the cycle.

use crate::{FootEvents, Side};

/// One gait cycle of one side, times [s].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Cycle {
    /// The side whose foot strikes start and end the cycle.
    pub side: Side,
    /// Foot strike starting the cycle.
    pub start: f64,
    /// Next foot strike of the same foot.
    pub end: f64,
    /// This foot's foot off within the cycle.
    pub foot_off: Option<f64>,
    /// Opposite foot off within the cycle (end of initial double support).
    pub opposite_foot_off: Option<f64>,
    /// Opposite foot strike within the cycle (start of terminal double support).
    pub opposite_foot_strike: Option<f64>,
}

/// The cycles of `side` from its events and the opposite foot's. Cycles longer than
/// `max_stride_s` (a pause, a missed event) are dropped.
pub fn cycles(
    side: Side,
    own: &FootEvents,
    opposite: &FootEvents,
    max_stride_s: f64,
) -> Vec<Cycle> {
    let within = |times: &[f64], a: f64, b: f64| times.iter().copied().find(|t| *t > a && *t < b);
    own.foot_strikes
        .windows(2)
        .filter(|w| w[1] > w[0] && w[1] - w[0] <= max_stride_s)
        .map(|w| Cycle {
            side,
            start: w[0],
            end: w[1],
            foot_off: within(&own.foot_offs, w[0], w[1]),
            opposite_foot_off: within(&opposite.foot_offs, w[0], w[1]),
            opposite_foot_strike: within(&opposite.foot_strikes, w[0], w[1]),
        })
        .collect()
}
