//! Inverse kinematics on a synthetic trial made by the engine: a known motion of the 3-D lower
//! body (floating pelvis, spherical hips, hinge knees, universal ankles) through forward
//! kinematics gives the Plug-in-Gait-like markers; IK from those markers, warm-started frame to
//! frame from a neutral pose, must give the motion back: every joint rotation within 0.1°,
//! the pelvis position within 0.1 mm, marker RMS below 1 µm.

mod common;

use exodyn_kinetics::ik::{IkOptions, MarkerIk};
use exodyn_kinetics::presets::{lower_body_3d, lower_body_3d_markers};
use exodyn_model::{JointModel, Rot3};
use nalgebra::Vector3;

#[test]
fn ik_recovers_a_known_motion_within_a_tenth_of_a_degree() {
    let model = lower_body_3d().compile().unwrap();
    let names = lower_body_3d_markers();
    let weights = vec![1.0; names.len()];
    let mut ik = MarkerIk::new(&model, &names, &weights).unwrap();
    let rate = 100.0;
    let n = 60;
    let joint = |name: &str| {
        let id = model.joint_id(name).unwrap();
        model.joints()[id.0].clone()
    };
    let motion: Vec<Vec<f64>> = (0..n).map(|k| common::known_q(&model, k as f64 / rate)).collect();
    // Its markers.
    let mut targets = vec![Vector3::zeros(); names.len()];
    let mut q = model.neutral_q();
    let po = joint("pelvis").q_offset;
    q[po..po + 3].copy_from_slice(&[0.05, 0.9, 0.0]); // a neutral pose near the start
    let opts = IkOptions::default();
    let (mut worst_rot, mut worst_pos, mut worst_rms) = (0.0f64, 0.0f64, 0.0f64);
    for known in &motion {
        ik.marker_positions(&model, known, &mut targets).unwrap();
        let r = ik.solve(&model, &mut q, &targets, &opts).unwrap();
        worst_rms = worst_rms.max(r.rms);
        for j in model.joints() {
            let (o, nq) = (j.q_offset, j.nq);
            match j.model {
                JointModel::Spherical => {
                    let a = Rot3::from_quaternion(q[o], q[o + 1], q[o + 2], q[o + 3]);
                    let b =
                        Rot3::from_quaternion(known[o], known[o + 1], known[o + 2], known[o + 3]);
                    worst_rot = worst_rot.max(a.angle_to(&b));
                }
                JointModel::Free => {
                    let a = Rot3::from_quaternion(q[o + 3], q[o + 4], q[o + 5], q[o + 6]);
                    let b = Rot3::from_quaternion(
                        known[o + 3],
                        known[o + 4],
                        known[o + 5],
                        known[o + 6],
                    );
                    worst_rot = worst_rot.max(a.angle_to(&b));
                    for i in 0..3 {
                        worst_pos = worst_pos.max((q[o + i] - known[o + i]).abs());
                    }
                }
                _ => {
                    for i in 0..nq {
                        worst_rot = worst_rot.max((q[o + i] - known[o + i]).abs());
                    }
                }
            }
        }
    }
    eprintln!(
        "IK synthetic: worst rotation error {:.2e} deg, pelvis position {:.2e} m, marker RMS {:.2e} m",
        worst_rot.to_degrees(),
        worst_pos,
        worst_rms
    );
    assert!(worst_rot.to_degrees() < 0.1);
    assert!(worst_pos < 1e-4);
    assert!(worst_rms < 1e-6);
}

#[test]
fn ik_rejects_unknown_markers_and_too_few_targets() {
    let model = lower_body_3d().compile().unwrap();
    assert!(MarkerIk::new(&model, &["NOPE".to_string()], &[1.0]).is_err());
    let names = lower_body_3d_markers();
    let mut ik = MarkerIk::new(&model, &names, &vec![1.0; names.len()]).unwrap();
    let mut q = model.neutral_q();
    let none = vec![Vector3::new(f64::NAN, 0.0, 0.0); names.len()];
    assert!(ik.solve(&model, &mut q, &none, &IkOptions::default()).is_err());
}
