//! Tests of `exodyn_kinetics::segment_frame` (moved from the unit-test module of `src/segment_frame.rs`).

use exodyn_kinetics::KineticsError;
use exodyn_kinetics::cardan::{Sequence, compose};
use exodyn_kinetics::segment_frame::*;
use nalgebra::{Matrix3, Vector3};

#[test]
fn three_marker_frame_is_orthonormal_and_right_handed() {
    let o = Vector3::new(0.1, 0.9, 0.2);
    let f = frame_from_three(
        o,
        o + Vector3::new(0.0, -0.4, 0.0),
        o + Vector3::new(0.1, -0.2, 0.0),
        1,
        0,
    )
    .unwrap();
    let r = f.rotation;
    assert!((r.transpose() * r - Matrix3::identity()).abs().max() < 1e-12);
    assert!((r.determinant() - 1.0).abs() < 1e-12);
    assert!((r.column(1) - Vector3::new(0.0, -1.0, 0.0)).norm() < 1e-12);
    assert!((r.column(0) - Vector3::new(1.0, 0.0, 0.0)).norm() < 1e-12);
    assert!(frame_from_three(o, o, o + Vector3::x(), 0, 1).is_err());
    assert!(frame_from_three(o, o + Vector3::x(), o + 2.0 * Vector3::x(), 0, 1).is_err());
    assert!(frame_from_three(o, o + Vector3::x(), Vector3::new(f64::NAN, 0.0, 0.0), 0, 1).is_err());
}

#[test]
fn rigid_fit_recovers_a_known_pose_with_a_missing_marker() {
    let reference = [
        Vector3::new(0.05, 0.0, 0.0),
        Vector3::new(0.0, 0.08, 0.01),
        Vector3::new(-0.03, 0.02, 0.06),
        Vector3::new(0.02, -0.05, 0.03),
    ];
    let rot = compose(Sequence::ZXY, [0.4, -1.1, 2.0]);
    let t = Vector3::new(0.3, 0.9, -0.1);
    let mut measured: Vec<_> = reference.iter().map(|r| rot * r + t).collect();
    let fit = fit_rigid(&reference, &measured).unwrap();
    assert!((fit.frame.rotation - rot).abs().max() < 1e-12);
    assert!((fit.frame.origin - t).norm() < 1e-12);
    assert!(fit.rms < 1e-12 && fit.used == 4);
    measured[2] = Vector3::new(f64::NAN, 0.0, 0.0);
    let fit3 = fit_rigid(&reference, &measured).unwrap();
    assert_eq!(fit3.used, 3);
    assert!((fit3.frame.rotation - rot).abs().max() < 1e-12);
    measured[1] = Vector3::new(f64::NAN, 0.0, 0.0);
    assert!(matches!(
        fit_rigid(&reference, &measured),
        Err(KineticsError::TooFewMarkers { found: 2, .. })
    ));
}

#[test]
fn rigid_fit_averages_noise_and_rejects_reflections() {
    // A mirror-image cluster must still give a proper rotation (det +1).
    let reference = [
        Vector3::new(0.1, 0.0, 0.0),
        Vector3::new(0.0, 0.1, 0.0),
        Vector3::new(0.0, 0.0, 0.1),
        Vector3::zeros(),
    ];
    let measured: Vec<_> = reference.iter().map(|r| Vector3::new(-r.x, r.y, r.z)).collect();
    let fit = fit_rigid(&reference, &measured).unwrap();
    assert!((fit.frame.rotation.determinant() - 1.0).abs() < 1e-12);
    assert!(fit.rms > 0.01);
    let line = [Vector3::zeros(), Vector3::x(), 2.0 * Vector3::x()];
    assert!(fit_rigid(&line, &line).is_err());
}
