//! Unit tests of `pelvis_excursion` (private items).

use super::*;
use crate::Side;

#[test]
fn sinusoidal_pelvis_gives_twice_its_amplitudes() {
    // walking along x, z up: lateral sway 0.06 m amplitude at the stride frequency, vertical
    // 0.025 m at twice it (Table 2's normal 0.05 m lateral, 0.05 m vertical ranges as 2A)
    let rate = 100.0;
    let positions: Vec<[f64; 3]> = (0..=200)
        .map(|i| {
            let t = i as f64 / rate;
            let w = 2.0 * std::f64::consts::PI;
            [1.2 * t, 0.06 * (w * t).sin(), 0.9 + 0.025 * (2.0 * w * t).cos()]
        })
        .collect();
    let cycle = Cycle {
        side: Side::Right,
        start: 0.25,
        end: 1.25,
        foot_off: Some(0.85),
        opposite_foot_off: None,
        opposite_foot_strike: None,
    };
    let (lat, vert) = pelvis_excursion(
        Trajectory { positions: &positions, rate_hz: rate },
        &cycle,
        [1.0, 0.0, 0.0],
        2,
    )
    .unwrap();
    // y = x_up × x: lateral is −y here; its range is the same
    assert!((lat - 0.12).abs() < 1e-12, "{lat}");
    assert!((vert - 0.05).abs() < 1e-12, "{vert}");
}
