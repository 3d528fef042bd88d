//! A synthetic level-walking trial for the demo and tests: sagittal angles of both legs as
//! two-harmonic approximations of normal gait (OpenSim signs, degrees), the pelvis moving
//! forward at a constant speed with a small vertical oscillation, the left leg half a cycle
//! behind the right, and the gait events of each cycle (right heel strike at 0 %, left toe-off
//! at 12 %, left heel strike at 50 %, right toe-off at 62 %).

use super::phases::{GaitEvent, Side};
use super::states::REQUIRED_COLUMNS;
use exodyn_mocap::Table;

/// Angles [deg] of hip flexion, knee angle (OpenSim: flexion negative) and ankle dorsiflexion
/// at cycle phase `p` ∈ [0, 1) from heel strike.
pub fn leg_angles(p: f64) -> [f64; 3] {
    let w = 2.0 * std::f64::consts::PI;
    let hip = 10.0 + 20.0 * (w * p).cos() + 2.0 * (2.0 * w * p).sin();
    let knee_flexion = 28.0 - 24.0 * (w * (p - 0.72)).cos() + 6.0 * (2.0 * w * (p - 0.1)).cos();
    let ankle = 2.0 + 5.0 * (w * (p - 0.35)).cos() - 7.0 * (2.0 * w * (p - 0.15)).cos();
    [hip, -knee_flexion, ankle]
}

/// `cycles` cycles of `period` [s] sampled at `rate` [Hz]: the coordinates table (degrees) and
/// the events.
pub fn synthetic_walk(cycles: usize, period: f64, rate: f64) -> (Table, Vec<GaitEvent>) {
    let cols: Vec<String> = REQUIRED_COLUMNS.iter().map(|s| s.to_string()).collect();
    let mut t = Table::new("synthetic walk", cols, true);
    t.header.push(("units".into(), "degrees and metres".into()));
    let n = (cycles as f64 * period * rate).round() as usize + 1;
    let speed = 1.3;
    for i in 0..n {
        let time = i as f64 / rate;
        let p = (time / period).fract();
        let r = leg_angles(p);
        let l = leg_angles((p + 0.5).fract());
        let ty = 0.93 + 0.015 * (2.0 * 2.0 * std::f64::consts::PI * (p - 0.2)).cos();
        let row = [speed * time, ty, 0.0, r[0], r[1], r[2], l[0], l[1], l[2]];
        let _ = t.push_row(time, &row); // ok: the row has one value per column
    }
    let mut events = Vec::new();
    for c in 0..=cycles {
        let t0 = c as f64 * period;
        for (f, side, hs) in [
            (0.0, Side::Right, true),
            (0.12, Side::Left, false),
            (0.5, Side::Left, true),
            (0.62, Side::Right, false),
        ] {
            events.push(GaitEvent { time: t0 + f * period, side, heel_strike: hs });
        }
    }
    (t, events)
}
