//! The known motion of the synthetic trial (3-D lower body), as a function of time.

use exodyn_kinetics::cardan::{Sequence, compose};
use exodyn_model::{Model, Rot3};

fn quat(m: nalgebra::Matrix3<f64>) -> [f64; 4] {
    Rot3::from_matrix_unchecked(m).to_quaternion()
}

/// Configuration of the model at time `t` [s]: walking-like pelvis travel and sway, hip
/// rotations about all three axes (Cardan z-x-y), knee flexion, ankle flexion and inversion.
pub fn known_q(model: &Model, t: f64) -> Vec<f64> {
    let w = std::f64::consts::TAU / 1.1;
    let off = |name: &str| model.joints()[model.joint_id(name).unwrap().0].q_offset;
    let mut q = model.neutral_q();
    let o = off("pelvis");
    q[o..o + 3].copy_from_slice(&[
        1.2 * t,
        0.95 + 0.02 * (2.0 * w * t).sin(),
        0.01 * (w * t).sin(),
    ]);
    q[o + 3..o + 7].copy_from_slice(&quat(compose(
        Sequence::ZXY,
        [0.1 + 0.05 * (w * t).sin(), 0.05 * (w * t).cos(), 0.08 * (w * t).sin()],
    )));
    for (side, phase) in [("r", 0.0), ("l", std::f64::consts::PI)] {
        let s = (w * t + phase).sin();
        let c = (w * t + phase).cos();
        let h = off(&format!("hip_{side}"));
        q[h..h + 4]
            .copy_from_slice(&quat(compose(Sequence::ZXY, [0.3 * s + 0.1, 0.08 * c, 0.1 * s])));
        q[off(&format!("knee_{side}"))] = 0.6 + 0.5 * c;
        let a = off(&format!("ankle_{side}"));
        q[a] = 0.2 * s;
        q[a + 1] = 0.1 * c;
    }
    q
}
