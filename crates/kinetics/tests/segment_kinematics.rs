//! Tests of `exodyn_kinetics::segment_kinematics` (moved from the unit-test module of `src/segment_kinematics.rs`).

use exodyn_kinetics::cardan::{Sequence, compose};
use exodyn_kinetics::segment_kinematics::*;
use nalgebra::Vector3;

#[test]
#[allow(clippy::needless_range_loop)] // i indexes t and three result vectors
fn recovers_analytic_rates_of_a_planar_rotation() {
    // θ(t) = 0.5 sin(2t) about z; c(t) = (t², cos t, 0).
    let dt = 1e-3;
    let n = 200;
    let t: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
    let rot: Vec<_> =
        t.iter().map(|&t| compose(Sequence::XYZ, [0.0, 0.0, 0.5 * (2.0 * t).sin()])).collect();
    let com: Vec<_> = t.iter().map(|&t| Vector3::new(t * t, t.cos(), 0.0)).collect();
    let k = differentiate(&com, &rot, dt).unwrap();
    // Interior frames: two frames from each end (α differences ω, whose end values are one-sided).
    for i in 2..n - 2 {
        let ti = t[i];
        assert!((k.angular_velocity[i].z - (2.0 * ti).cos()).abs() < 1e-5);
        assert!((k.angular_acceleration[i].z + 2.0 * (2.0 * ti).sin()).abs() < 1e-4);
        assert!((k.com_acceleration[i] - Vector3::new(2.0, -ti.cos(), 0.0)).norm() < 1e-5);
    }
    assert!(differentiate(&com[..3], &rot[..3], dt).is_err());
}

#[test]
fn spatial_rotation_matches_the_angle_rates() {
    // R = Rz(t) Rx(0.3 t): ω = ż e_z + ẋ Rz e_x.
    let dt = 1e-4;
    let rot: Vec<_> = (0..5)
        .map(|k| {
            let t = 1.0 + k as f64 * dt;
            compose(Sequence::ZXY, [t, 0.3 * t, 0.0])
        })
        .collect();
    let com = vec![Vector3::zeros(); 5];
    let k = differentiate(&com, &rot, dt).unwrap();
    let t: f64 = 1.0 + 2.0 * dt;
    let want = Vector3::new(0.0, 0.0, 1.0) + 0.3 * Vector3::new(t.cos(), t.sin(), 0.0);
    assert!((k.angular_velocity[2] - want).norm() < 1e-7, "{}", k.angular_velocity[2]);
}
