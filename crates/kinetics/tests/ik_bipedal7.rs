//! Inverse kinematics through the seed 004 7-segment bipedal preset (spherical hips, knees and
//! ankles): a known motion with every joint turning about all three axes gives the markers by
//! forward kinematics at 100 Hz; IK warm-started frame to frame from a neutral pose must give
//! the motion back: every joint rotation within 0.1°, the pelvis within 0.1 mm.

use std::f64::consts::TAU;

use exodyn_kinetics::cardan::{Sequence, compose};
use exodyn_kinetics::ik::{IkOptions, MarkerIk};
use exodyn_kinetics::presets::{bipedal_7_segment, bipedal_7_segment_markers};
use exodyn_model::{JointModel, Model, Rot3};
use nalgebra::Vector3;

/// The known motion: pelvis walking at 1.2 m/s with small rotations; per side (left half a
/// cycle behind) hip, knee and ankle Cardan z-x-y angles [rad] varying over a 1.1 s cycle.
fn known(model: &Model, t: f64) -> Vec<f64> {
    let w = TAU / 1.1;
    let quat = |a: [f64; 3]| Rot3::from_matrix_unchecked(compose(Sequence::ZXY, a)).to_quaternion();
    let off = |name: &str| model.joints()[model.joint_id(name).unwrap().0].q_offset;
    let mut q = model.neutral_q();
    let p = off("pelvis");
    q[p..p + 3].copy_from_slice(&[1.2 * t, 0.9 + 0.02 * (2.0 * w * t).sin(), 0.01 * (w * t).sin()]);
    q[p + 3..p + 7].copy_from_slice(&quat([
        0.05 * (w * t).cos(),
        0.04 * (w * t).sin(),
        0.08 * (w * t).sin(),
    ]));
    for (side, phase) in [("r", 0.0), ("l", 0.5 * TAU)] {
        let s = w * t + phase;
        let set = |q: &mut Vec<f64>, joint: &str, a: [f64; 3]| {
            let o = off(&format!("{joint}_{side}"));
            q[o..o + 4].copy_from_slice(&quat(a));
        };
        set(&mut q, "hip", [0.4 * s.sin(), 0.05 + 0.04 * s.cos(), 0.1 * s.sin()]);
        set(&mut q, "knee", [-(0.6 - 0.5 * s.cos()), 0.03 * s.sin(), 0.08 * s.cos()]);
        set(&mut q, "ankle", [0.2 * s.sin(), 0.1 * s.cos(), 0.06 * s.sin()]);
    }
    q
}

#[test]
fn ik_recovers_a_known_motion_through_the_seed004_spherical_model() {
    let model = bipedal_7_segment().compile().unwrap();
    assert_eq!(model.name(), "bipedal_7_segment");
    assert_eq!(model.nv(), 6 + 6 * 3, "floating pelvis + six spherical joints");
    let names = bipedal_7_segment_markers();
    let mut ik = MarkerIk::new(&model, &names, &vec![1.0; names.len()]).unwrap();
    let mut targets = vec![Vector3::zeros(); names.len()];
    let mut q = model.neutral_q();
    let po = model.joints()[model.joint_id("pelvis").unwrap().0].q_offset;
    q[po..po + 3].copy_from_slice(&[0.05, 0.9, 0.0]);
    let opts = IkOptions::default();
    let (mut worst_rot, mut worst_pos, mut worst_rms) = (0.0f64, 0.0f64, 0.0f64);
    let mut spherical = 0;
    for k in 0..60 {
        let truth = known(&model, k as f64 / 100.0);
        ik.marker_positions(&model, &truth, &mut targets).unwrap();
        let r = ik.solve(&model, &mut q, &targets, &opts).unwrap();
        worst_rms = worst_rms.max(r.rms);
        spherical = 0;
        for j in model.joints() {
            let o = j.q_offset;
            let rot =
                |x: &[f64], i: usize| Rot3::from_quaternion(x[i], x[i + 1], x[i + 2], x[i + 3]);
            match &j.model {
                JointModel::Spherical => {
                    spherical += 1;
                    worst_rot = worst_rot.max(rot(&q, o).angle_to(&rot(&truth, o)));
                }
                JointModel::Free => {
                    worst_rot = worst_rot.max(rot(&q, o + 3).angle_to(&rot(&truth, o + 3)));
                    for i in 0..3 {
                        worst_pos = worst_pos.max((q[o + i] - truth[o + i]).abs());
                    }
                }
                other => panic!("unexpected joint model {other:?}"),
            }
        }
    }
    assert_eq!(spherical, 6);
    eprintln!(
        "bipedal_7_segment IK: worst rotation {:.2e} deg, pelvis {worst_pos:.2e} m, rms {worst_rms:.2e} m",
        worst_rot.to_degrees()
    );
    assert!(worst_rot.to_degrees() < 0.1, "rotation error {} deg", worst_rot.to_degrees());
    assert!(worst_pos < 1e-4, "pelvis error {worst_pos} m");
    assert!(worst_rms < 1e-6, "marker rms {worst_rms} m");
}
