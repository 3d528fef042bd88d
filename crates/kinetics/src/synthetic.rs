//! The project's synthetic gait trial for the 3-D lower body ([`crate::presets::lower_body_3d`]):
//! a smooth walking-like motion known in closed form, used by the tests (IK and inverse
//! dynamics analysed back) and by `exodyn demo`.

use exodyn_model::{Model, Rot3};

use crate::KineticsError;
use crate::cardan::{Sequence, compose};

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
    set(
        &mut q,
        o + 3,
        &quat(compose(
            Sequence::ZXY,
            [0.1 + 0.05 * (w * t).sin(), 0.05 * (w * t).cos(), 0.08 * (w * t).sin()],
        )),
    )?;
    for (side, phase) in [("r", 0.0), ("l", std::f64::consts::PI)] {
        let s = (w * t + phase).sin();
        let c = (w * t + phase).cos();
        set(
            &mut q,
            off(&format!("hip_{side}"))?,
            &quat(compose(Sequence::ZXY, [0.3 * s + 0.1, 0.08 * c, 0.1 * s])),
        )?;
        set(&mut q, off(&format!("knee_{side}"))?, &[0.6 + 0.5 * c])?;
        set(&mut q, off(&format!("ankle_{side}"))?, &[0.2 * s, 0.1 * c])?;
    }
    Ok(q)
}
