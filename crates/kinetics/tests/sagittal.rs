//! Tests of `exodyn_kinetics::sagittal` (moved from the unit-test module of `src/sagittal.rs`).

use exodyn_kinetics::newton_euler::Wrench;
use exodyn_kinetics::sagittal::*;
use nalgebra::Vector3;

/// A leg standing still and upright: zero angles, weight-bearing moments from the lever
/// arms only; the hip carries the leg's weight subtracted from the ground reaction.
#[test]
fn quiet_standing_leg() {
    let n = 10;
    let hip = vec![[0.0, 0.9, 0.1]; n];
    let knee = vec![[0.0, 0.5, 0.1]; n];
    let ankle = vec![[0.0, 0.08, 0.1]; n];
    let heel = vec![[-0.05, 0.02, 0.1]; n];
    let toe = vec![[0.15, 0.02, 0.1]; n];
    let asis = vec![[0.1, 1.0, 0.0]; n];
    let sacrum = vec![[-0.06, 1.0, 0.0]; n];
    let pts = LegPoints {
        hip: &hip,
        knee: &knee,
        ankle: &ankle,
        heel: &heel,
        toe: &toe,
        asis: &asis,
        sacrum: &sacrum,
    };
    let plane = Plane { direction: [1.0, 0.0, 0.0], vertical: 1 };
    let seg = |m: f64| PlanarSegment { mass: m, com_fraction: 0.5, inertia: 0.05 };
    let segs = [seg(1.0), seg(3.0), seg(7.0)];
    // 350 N straight up under the ankle plus 0.05 m forward (COP ahead of the ankle).
    let grf = vec![
        Some(Wrench {
            force: Vector3::new(0.0, 350.0, 0.0),
            moment: Vector3::zeros(),
            point: Vector3::new(0.05, 0.0, 0.1)
        });
        n
    ];
    let r = sagittal_leg(&pts, &plane, segs, &grf, 100.0, [0.0, -9.81, 0.0]).unwrap();
    for f in 0..n {
        assert!(
            r.hip_flexion[f].abs() < 1e-12
                && r.knee_flexion[f].abs() < 1e-12
                && r.ankle_dorsiflexion[f].abs() < 1e-12
        );
        assert!(r.pelvic_tilt[f].abs() < 1e-12);
        // Ankle: GRF 0.05 m ahead makes a dorsiflexing external moment; the internal moment
        // is plantarflexor: −350·0.05 plus the foot's weight (COM 0.075 m ahead of the ankle)
        // which the ankle must hold up: +9.81·0.075.
        let want = -350.0 * 0.05 + 1.0 * 9.81 * 0.075;
        assert!((r.ankle_moment[f] - want).abs() < 1e-9, "{}", r.ankle_moment[f]);
        // Vertical reaction on the thigh at the hip: GRF minus the leg's weight (pushing up).
        assert!(
            (r.hip_force[f][1] - (-(350.0 - 11.0 * 9.81))).abs() < 1e-9,
            "{:?}",
            r.hip_force[f]
        );
        assert!(r.hip_power[f].abs() < 1e-9);
    }
    // Unknown ground reaction: kinematics still, kinetics NaN.
    let none = vec![None; n];
    let r = sagittal_leg(&pts, &plane, segs, &none, 100.0, [0.0, -9.81, 0.0]).unwrap();
    assert!(
        r.knee_moment.iter().all(|v| v.is_nan()) && r.knee_flexion.iter().all(|v| v.is_finite())
    );
}
