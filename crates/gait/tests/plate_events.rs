//! Tests of `exodyn_gait::plate_events` (moved from the unit-test module of `src/plate_events.rs`).

use exodyn_gait::Side;
use exodyn_gait::plate_events::*;

#[test]
fn threshold_crossings_are_interpolated() {
    let fz = [0.0, 10.0, 30.0, 500.0, 600.0, 15.0, 0.0, 0.0];
    let c = contacts(&fz, 100.0, 20.0, 0.0).unwrap();
    assert_eq!(c.len(), 1);
    assert_eq!((c[0].on_sample, c[0].off_sample), (2, 5));
    assert!((c[0].strike_time.unwrap() - 0.015).abs() < 1e-12);
    // between 600 N at 0.04 s and 15 N at 0.05 s: 20 N at 0.04 + 580/585·0.01
    assert!((c[0].off_time.unwrap() - (0.04 + 580.0 / 585.0 * 0.01)).abs() < 1e-12);
    // Contact running off the record ends: no times there; short spikes dropped.
    let c = contacts(&[100.0, 100.0, 0.0, 50.0, 0.0, 30.0, 30.0], 100.0, 20.0, 0.015).unwrap();
    assert_eq!(c.len(), 2);
    assert!(c[0].strike_time.is_none() && c[1].off_time.is_none());
    assert!(contacts(&fz, 0.0, 20.0, 0.0).is_err());
}

#[test]
fn nearest_foot_or_a_reason() {
    let cop = [0.5, 0.1];
    assert_eq!(
        assign_foot(cop, Some([0.45, -0.05]), Some([0.52, 0.12]), 0.3, 0.05),
        Assignment::Foot(Side::Right)
    );
    assert!(matches!(
        assign_foot(cop, Some([0.5, 0.05]), Some([0.5, 0.15]), 0.3, 0.05),
        Assignment::Unassigned(_)
    ));
    assert!(matches!(
        assign_foot(cop, Some([1.5, 0.0]), None, 0.3, 0.05),
        Assignment::Unassigned(_)
    ));
    assert_eq!(assign_foot(cop, None, Some([0.6, 0.1]), 0.3, 0.05), Assignment::Foot(Side::Right));
    assert!(matches!(assign_foot(cop, None, None, 0.3, 0.05), Assignment::Unassigned(_)));
}
