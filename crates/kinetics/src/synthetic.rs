//! The project's synthetic gait trial for the 3-D lower body ([`crate::presets::lower_body_3d`]):
//! a smooth walking-like motion known in closed form, used by the tests (IK and inverse
//! dynamics analysed back) and by `exodyn demo`.

use exodyn_model::{Model, Rot3};

use crate::KineticsError;
use crate::cardan::{Sequence, compose};

/// The joint angles of the synthetic walk at `t` [s], in the engine's coordinates of the
/// preset (rad): what an analysis of the trial must recover. Index 0 is the left side, 1 the
/// right; the left side runs half a cycle (1.1 s) behind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WalkAngles {
    /// Pelvis orientation in the lab, z-x-y Cardan (tilt, list, rotation).
    pub pelvis: [f64; 3],
    /// Thigh in pelvis, z-x-y Cardan (engine axes: not mirrored for the left side).
    pub hip: [[f64; 3]; 2],
    /// Knee flexion.
    pub knee: [f64; 2],
    /// Ankle universal joint: rotation about z (dorsiflexion), then x.
    pub ankle: [[f64; 2]; 2],
}

/// [`WalkAngles`] at `t` [s].
pub fn walk_angles(t: f64) -> WalkAngles {
    let w = std::f64::consts::TAU / 1.1;
    let side = |phase: f64| {
        let (s, c) = (w * t + phase).sin_cos();
        ([0.3 * s + 0.1, 0.08 * c, 0.1 * s], 0.6 + 0.5 * c, [0.2 * s, 0.1 * c])
    };
    let (l, r) = (side(std::f64::consts::PI), side(0.0));
    WalkAngles {
        pelvis: [0.1 + 0.05 * (w * t).sin(), 0.05 * (w * t).cos(), 0.08 * (w * t).sin()],
        hip: [l.0, r.0],
        knee: [l.1, r.1],
        ankle: [l.2, r.2],
    }
}

/// Configuration of `model` (the lower-body preset) at time `t` [s]: pelvis travelling at
/// 1.2 m/s with vertical bounce and sway, pelvic tilt/list/rotation, hip rotations about all
/// three axes (Cardan z-x-y, left half a cycle behind), knee flexion 0.1–1.1 rad, ankle flexion
/// ±0.2 rad and inversion ±0.1 rad; cycle 1.1 s. Errors when the model lacks the preset's joints.
pub fn walk_configuration(model: &Model, t: f64) -> Result<Vec<f64>, KineticsError> {
    let w = std::f64::consts::TAU / 1.1;
    let off = |name: &str| {
        model.joint_id(name).and_then(|j| model.joints().get(j.0)).map(|j| j.q_offset).ok_or_else(
            || KineticsError::InvalidInput {
                what: format!("model {} has no joint {name}", model.name()),
                hint: "use the lower_body_3d preset".into(),
            },
        )
    };
    let quat = |m| Rot3::from_matrix_unchecked(m).to_quaternion();
    let mut q = model.neutral_q();
    let o = off("pelvis")?;
    let set = |q: &mut Vec<f64>, at: usize, vals: &[f64]| -> Result<(), KineticsError> {
        q.get_mut(at..at + vals.len())
            .ok_or_else(|| KineticsError::Mismatch {
                what: format!("joint at {at} beyond q ({})", vals.len()),
            })?
            .copy_from_slice(vals);
        Ok(())
    };
    set(&mut q, o, &[1.2 * t, 0.95 + 0.02 * (2.0 * w * t).sin(), 0.01 * (w * t).sin()])?;
    let angles = walk_angles(t);
    set(&mut q, o + 3, &quat(compose(Sequence::ZXY, angles.pelvis)))?;
    for (k, side) in ["l", "r"].iter().enumerate() {
        set(&mut q, off(&format!("hip_{side}"))?, &quat(compose(Sequence::ZXY, angles.hip[k])))?;
        // a spherical knee or ankle (the bipedal_7_segment preset) takes the same rotation as
        // the hinge knee (about −z) and the universal ankle (z, then x) as a quaternion
        let (knee, ankle) = (format!("knee_{side}"), format!("ankle_{side}"));
        if spherical(model, &knee) {
            let r = compose(Sequence::ZXY, [-angles.knee[k], 0.0, 0.0]);
            set(&mut q, off(&knee)?, &quat(r))?;
        } else {
            set(&mut q, off(&knee)?, &[angles.knee[k]])?;
        }
        if spherical(model, &ankle) {
            let [a, b] = angles.ankle[k];
            set(&mut q, off(&ankle)?, &quat(compose(Sequence::ZXY, [a, b, 0.0])))?;
        } else {
            set(&mut q, off(&ankle)?, &angles.ankle[k])?;
        }
    }
    Ok(q)
}

fn spherical(model: &Model, joint: &str) -> bool {
    model
        .joint_id(joint)
        .and_then(|j| model.joints().get(j.0))
        .is_some_and(|j| matches!(j.model, exodyn_model::JointModel::Spherical))
}
