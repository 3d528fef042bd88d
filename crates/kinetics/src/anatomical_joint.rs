//! Anatomical angles and moments of a lower-body preset's spherical joint (hip, knee, ankle of
//! [`crate::presets::bipedal_7_segment`], the hips of [`crate::presets::lower_body_3d`]):
//! the Cardan decomposition of the distal segment in the proximal joint frame, the sequence a
//! parameter ([`crate::cardan`]), and the joint moment's JCS components for that sequence
//! ([`crate::moment_frame`], Eq. K14), each named by its anatomical axis.
//!
//! Preset axes (OpenSim's: x anterior, y up, z to the right): flexion about z (the knee flexes
//! about −z, so its flexion is the negative z angle), ad/abduction (hip, knee) or inversion
//! (ankle) about x, internal rotation about y; signs for the right side (callers mirror the
//! left side's x and y quantities). With the sequence's axes `[a, b, c]`, the angle about axis
//! `a` is θ₁ and so on; the moment about it is `M·e₁` (e₁ proximal, e₂ floating, e₃ distal).
//! For ZXY (flexion first, the ISB choice of Wu et al. 2002) this is what `exodyn analyze`
//! writes for the hips of the 3-D preset.

use nalgebra::{Matrix3, Vector3};

use crate::cardan::{Sequence, decompose};
use crate::moment_frame::{MomentFrame, resolve_moment};

/// Anatomical names of a joint's three axes, in the order flexion (z), ad/abduction or
/// inversion (x), rotation (y).
pub fn anatomical_names(joint: &str) -> [&'static str; 3] {
    match joint {
        "ankle" => ["dorsiflexion", "inversion", "rotation"],
        _ => ["flexion", "adduction", "rotation"],
    }
}

/// Anatomical angles [rad] (flexion, ad/abduction or inversion, rotation; right-side signs) of
/// `joint` (`hip`, `knee` or `ankle`) from the proximal joint frame and the distal segment
/// (both segment-to-lab rotations), and, when `moment_lab` [N·m, lab axes] is given, the
/// moment's JCS components [N·m] in the same order. A proper Euler sequence (an axis
/// repeated) has no axis for one anatomical slot: it is NaN.
pub fn anatomical_joint(
    joint: &str,
    sequence: Sequence,
    proximal: &Matrix3<f64>,
    distal: &Matrix3<f64>,
    moment_lab: Option<&Vector3<f64>>,
) -> ([f64; 3], Option<[f64; 3]>) {
    let angles = decompose(sequence, &(proximal.transpose() * distal)).angles;
    let jcs = moment_lab.map(|m| resolve_moment(m, MomentFrame::Jcs(sequence), proximal, distal));
    // slot of each axis: z → 0 (flexion), x → 1, y → 2
    let slot = |axis: usize| match axis {
        2 => 0,
        0 => 1,
        _ => 2,
    };
    let sign = |s: usize| if s == 0 && joint == "knee" { -1.0 } else { 1.0 };
    let (mut a, mut m) = ([f64::NAN; 3], [f64::NAN; 3]);
    let mut seen = [false; 3];
    for (k, &axis) in sequence.axes().iter().enumerate() {
        let s = slot(axis);
        if seen[s] {
            a[s] = f64::NAN;
            m[s] = f64::NAN;
            continue;
        }
        seen[s] = true;
        a[s] = sign(s) * angles[k];
        if let Some(j) = &jcs {
            m[s] = sign(s) * j[k];
        }
    }
    (a, jcs.map(|_| m))
}
