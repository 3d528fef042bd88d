//! Tests of `exodyn_gait::kinematic_events` (moved from the unit-test module of `src/kinematic_events.rs`).

use exodyn_gait::GaitError;
use exodyn_gait::kinematic_events::*;

#[test]
fn sinusoidal_foot_gives_extrema_at_the_known_times() {
    // Heel and toe oscillating ±0.3 m about the pelvis at 1 Hz, 100 Hz sampling.
    let rate = 100.0;
    let t: Vec<f64> = (0..400).map(|k| k as f64 / rate).collect();
    let pelvis: Vec<[f64; 3]> = t.iter().map(|&t| [1.2 * t, 0.9, 0.0]).collect();
    let heel: Vec<[f64; 3]> = t
        .iter()
        .map(|&t| [1.2 * t + 0.3 * (std::f64::consts::TAU * (t - 0.25)).cos(), 0.05, 0.1])
        .collect();
    let toe: Vec<[f64; 3]> = t
        .iter()
        .map(|&t| [1.2 * t + 0.3 * (std::f64::consts::TAU * (t - 0.25)).cos() + 0.1, 0.05, 0.1])
        .collect();
    let d = progression_direction(&pelvis, 1).unwrap();
    assert!((d[0] - 1.0).abs() < 1e-12);
    let e = zeni_events(&heel, &toe, &pelvis, rate, d, 0.5).unwrap();
    assert_eq!(e.foot_strikes.len(), 4);
    for (i, s) in e.foot_strikes.iter().enumerate() {
        assert!((s - (0.25 + i as f64)).abs() < 1e-3, "{s}");
    }
    for (i, s) in e.foot_offs.iter().enumerate() {
        assert!((s - (0.75 + i as f64)).abs() < 1e-3, "{s}");
    }
    // Treadmill: the same feet about a pelvis that stays put.
    let fixed: Vec<[f64; 3]> = t.iter().map(|_| [0.0, 0.9, 0.0]).collect();
    let h2: Vec<[f64; 3]> =
        heel.iter().zip(&pelvis).map(|(h, p)| [h[0] - p[0], h[1], h[2]]).collect();
    let t2: Vec<[f64; 3]> =
        toe.iter().zip(&pelvis).map(|(h, p)| [h[0] - p[0], h[1], h[2]]).collect();
    let d2 = progression_direction_from_feet(&fixed, [&h2, &h2], [&t2, &t2], 1).unwrap();
    assert!((d2[0] - 1.0).abs() < 1e-9, "{d2:?}");
    let e2 = zeni_events(&h2, &t2, &fixed, rate, d2, 0.5).unwrap();
    assert_eq!(e2, e);
    let still = vec![[0.0, 0.9, 0.0]; 10];
    assert!(matches!(progression_direction(&still, 1), Err(GaitError::NoProgression { .. })));
}
