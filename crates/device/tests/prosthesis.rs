//! Knee linear actuator: moment arm vs finite differences, power balance, closed-form triangle.
#![allow(clippy::needless_range_loop)]

use exodyn_device::DeviceError;
use exodyn_device::prosthesis::{KneeActuatorGeometry, SEED004_STROKE_M, plan};
use std::f64::consts::PI;

fn geom() -> KneeActuatorGeometry {
    // both points behind the knee axis: the moment arm keeps its sign over 5°..65°
    KneeActuatorGeometry { thigh_point: [-0.04, 0.05], shank_point: [-0.03, -0.06] }
}

fn gait_like() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let t: Vec<f64> = (0..=100).map(|i| i as f64 / 100.0).collect();
    // knee flexion 5°..65° and a moment with a stance and a swing lobe
    let th = t.iter().map(|t| (35.0 - 30.0 * (2.0 * PI * t).cos()) * PI / 180.0).collect();
    let m = t.iter().map(|t| 40.0 * (2.0 * PI * t).sin() + 15.0 * (4.0 * PI * t).sin()).collect();
    (t, th, m)
}

#[test]
fn moment_arm_is_the_derivative_of_length() {
    let g = geom();
    for deg in [-5.0, 0.0, 10.0, 35.0, 60.0, 90.0, 120.0] {
        let th = deg * PI / 180.0;
        let h = 1e-6;
        let fd = (g.length(th + h) - g.length(th - h)) / (2.0 * h);
        assert!((g.moment_arm(th) - fd).abs() < 1e-9, "{deg}°");
    }
}

#[test]
fn triangle_closed_form() {
    // D = (0, a) on the thigh axis, E = (0, −b) on the shank axis: the included angle at the
    // knee is π − θ, so L² = a² + b² + 2ab cos θ and r = dL/dθ = −ab sin θ / L
    let (a, b) = (0.05, 0.2);
    let g = KneeActuatorGeometry { thigh_point: [0.0, a], shank_point: [0.0, -b] };
    for deg in [5.0, 30.0, 60.0, 100.0] {
        let th: f64 = deg * PI / 180.0;
        let l = (a * a + b * b + 2.0 * a * b * th.cos()).sqrt();
        assert!((g.length(th) - l).abs() < 1e-14);
        assert!((g.moment_arm(th) + a * b * th.sin() / l).abs() < 1e-14);
    }
    // general points: law of cosines with polar angles αd and αe − θ
    let g = geom();
    let (rd, ad) =
        (g.thigh_point[0].hypot(g.thigh_point[1]), g.thigh_point[1].atan2(g.thigh_point[0]));
    let (re, ae) =
        (g.shank_point[0].hypot(g.shank_point[1]), g.shank_point[1].atan2(g.shank_point[0]));
    for deg in [0.0, 45.0, 80.0] {
        let th: f64 = deg * PI / 180.0;
        let l = (rd * rd + re * re - 2.0 * rd * re * (ad - (ae - th)).cos()).sqrt();
        assert!((g.length(th) - l).abs() < 1e-14);
    }
}

#[test]
fn power_balance_and_velocity() {
    let (t, th, m) = gait_like();
    let p = plan(&geom(), &t, &th, &m, SEED004_STROKE_M, 1e-3).unwrap();
    // F L̇ = M θ̇ at every sample, with θ̇ recovered from L̇ / r
    for i in 0..t.len() {
        let omega = p.velocity[i] / p.moment_arm[i];
        assert!(
            (p.force[i] * p.velocity[i] - m[i] * omega).abs() < 1e-9 * (1.0 + (m[i] * omega).abs())
        );
    }
    // L̇ agrees with the time derivative of L (central differences, interior samples)
    for i in 1..t.len() - 1 {
        let fd = (p.length[i + 1] - p.length[i - 1]) / (t[i + 1] - t[i - 1]);
        assert!((p.velocity[i] - fd).abs() < 2e-3 * p.peak_velocity.0, "{i}");
    }
    // the stroke is the length range, and the report says whether it fits
    let (lo, hi) = p.length_range;
    assert!((p.stroke - (hi - lo)).abs() < 1e-15);
    assert_eq!(p.within_stroke(), p.stroke <= 0.053);
    assert!(p.stroke > 0.0);
}

#[test]
fn stroke_check_and_singular_geometry() {
    let (t, th, m) = gait_like();
    // larger offsets from the knee axis need more than 5.3 cm for 60° of knee motion
    let long = KneeActuatorGeometry { thigh_point: [-0.07, 0.08], shank_point: [-0.06, -0.10] };
    let p = plan(&long, &t, &th, &m, SEED004_STROKE_M, 1e-3).unwrap();
    assert!(!p.within_stroke(), "{}", p.stroke);
    let short = KneeActuatorGeometry { thigh_point: [0.05, 0.03], shank_point: [0.05, -0.04] };
    let p = plan(&short, &t, &th, &m, SEED004_STROKE_M, 1e-3).unwrap();
    assert!(p.within_stroke(), "{}", p.stroke);
    // both points on the segment axes: at θ = 0 the line passes through the knee centre
    let straight = KneeActuatorGeometry { thigh_point: [0.0, 0.05], shank_point: [0.0, -0.2] };
    let th0: Vec<f64> = th.iter().map(|x| x - th[0]).collect();
    match plan(&straight, &t, &th0, &m, SEED004_STROKE_M, 1e-3) {
        Err(DeviceError::SingularMomentArm { sample: 0, .. }) => {}
        other => panic!("expected a singular moment arm at sample 0, got {other:?}"),
    }
    assert!(plan(&geom(), &t, &th[1..], &m, 0.053, 1e-3).is_err());
    assert!(plan(&geom(), &t, &th, &m, -1.0, 1e-3).is_err());
}
