//! Anatomical angles and JCS moments of a spherical joint: known rotations composed with each
//! sequence come back in the anatomical slots with the knee's flexion sign, and the moments
//! are the generalized forces of the angles (virtual power).

use exodyn_kinetics::anatomical_joint::{anatomical_joint, anatomical_names};
use exodyn_kinetics::cardan::{Sequence, compose};
use nalgebra::{Matrix3, Vector3};

#[test]
fn known_rotations_come_back_in_their_slots() {
    let proximal = compose(Sequence::ZXY, [0.3, -0.2, 0.1]);
    // knee: flexion is the negative z angle
    let rel = compose(Sequence::ZXY, [-0.5, 0.1, 0.2]);
    let (a, m) = anatomical_joint("knee", Sequence::ZXY, &proximal, &(proximal * rel), None);
    assert!((a[0] - 0.5).abs() < 1e-12 && (a[1] - 0.1).abs() < 1e-12 && (a[2] - 0.2).abs() < 1e-12);
    assert!(m.is_none());
    // hip with x-z-y: the x angle goes to adduction, z to flexion, y to rotation
    let rel = compose(Sequence::XZY, [0.15, 0.4, -0.25]);
    let (a, _) = anatomical_joint("hip", Sequence::XZY, &proximal, &(proximal * rel), None);
    assert!(
        (a[0] - 0.4).abs() < 1e-12 && (a[1] - 0.15).abs() < 1e-12 && (a[2] + 0.25).abs() < 1e-12
    );
    assert_eq!(anatomical_names("ankle"), ["dorsiflexion", "inversion", "rotation"]);
    // a proper Euler sequence leaves a slot empty
    let (a, _) = anatomical_joint("hip", Sequence::ZXZ, &proximal, &proximal, None);
    assert!(a[2].is_nan());
}

#[test]
fn moments_are_the_generalized_forces_of_the_angles() {
    // Σ M_k θ̇_k = M · ω_rel for a motion through the three angles (knee, z-x-y)
    let proximal = compose(Sequence::ZXY, [0.2, 0.1, -0.3]);
    let angles = |t: f64| [-(0.6 + 0.5 * t), 0.05 + 0.1 * t, -0.08 * t];
    let moment = Vector3::new(12.0, -30.0, 7.5);
    let (t, h) = (0.3, 1e-6);
    let rot = |t: f64| proximal * compose(Sequence::ZXY, angles(t));
    let (_, m) = anatomical_joint("knee", Sequence::ZXY, &proximal, &rot(t), Some(&moment));
    let (a1, _) = anatomical_joint("knee", Sequence::ZXY, &proximal, &rot(t + h), None);
    let (am, _) = anatomical_joint("knee", Sequence::ZXY, &proximal, &rot(t - h), None);
    let rates: Vec<f64> = (0..3).map(|k| (a1[k] - am[k]) / (2.0 * h)).collect();
    let m = m.unwrap();
    let virtual_power: f64 = (0..3).map(|k| m[k] * rates[k]).sum();
    // ω_rel in the lab from the rotation's derivative: skew(ω) = Ṙ Rᵀ
    let d: Matrix3<f64> = (rot(t + h) - rot(t - h)) / (2.0 * h);
    let w = d * rot(t).transpose();
    let omega = Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
    assert!(
        (virtual_power - moment.dot(&omega)).abs() < 1e-6,
        "{virtual_power} vs {}",
        moment.dot(&omega)
    );
}
