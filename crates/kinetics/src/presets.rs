//! Subject model presets with the marker sets they expect.
//!
//! - [`lower_body_3d`]: the engine's `lower_body_3d` sample (floating pelvis, spherical hips,
//!   hinge knees, universal ankles; OpenSim frames: x forward, y up, z right) with a
//!   Plug-in-Gait-like lower-body marker set: `RASI LASI RPSI LPSI`, per side `THI KNE TIB ANK
//!   HEE TOE` and a fifth-metatarsal marker `MT5` (the universal ankle's second axis points
//!   along the foot, so heel and toe alone cannot observe it).
//! - [`bipedal_7_segment`]: the seed 004 7-segment bipedal model (pelvis, two thighs, shanks
//!   and feet) with spherical hips, knees and ankles, the same segments and marker set as
//!   [`lower_body_3d`] (every segment carries at least two markers off its joint axis, so
//!   its three rotations are observed).
//! - The sagittal 7-segment model (seed 000) with Winter-like markers (rib, hip, knee, ankle,
//!   heel, metatarsal, toe) is the marker-based [`crate::sagittal`] model used by
//!   `exodyn analyze`; its engine counterpart is the `seven_segment` sample.

use exodyn_model::{FrameKind, JointKind, ModelSpec, Vec3, samples};

/// Marker names of [`lower_body_3d`], in model order.
pub fn lower_body_3d_markers() -> Vec<String> {
    let mut m: Vec<String> =
        ["RASI", "LASI", "RPSI", "LPSI"].iter().map(|s| s.to_string()).collect();
    for side in ["R", "L"] {
        for name in ["THI", "KNE", "TIB", "ANK", "HEE", "TOE", "MT5"] {
            m.push(format!("{side}{name}"));
        }
    }
    m
}

/// The 3-D lower body with its marker frames ([`FrameKind::Marker`]), positions in each
/// segment's frame [m] (pelvis origin between the hips; thigh, shank, foot origins at the hip,
/// knee and ankle centres).
pub fn lower_body_3d() -> ModelSpec {
    let mut s = samples::lower_body_3d_spec();
    let v = Vec3::new;
    for (name, p) in [
        ("RASI", v(0.06, 0.09, 0.12)),
        ("LASI", v(0.06, 0.09, -0.12)),
        ("RPSI", v(-0.12, 0.11, 0.045)),
        ("LPSI", v(-0.12, 0.11, -0.045)),
    ] {
        s.frame(name, "pelvis", p, FrameKind::Marker);
    }
    // Thigh and shank lengths of the sample (knee and ankle positions in their parents).
    let knee_y = joint_offset_y(&s, "shank_r");
    let ankle_y = joint_offset_y(&s, "foot_r");
    for (side, z) in [("r", 1.0), ("l", -1.0)] {
        let up = side.to_uppercase();
        let (thigh, shank, foot) =
            (format!("thigh_{side}"), format!("shank_{side}"), format!("foot_{side}"));
        s.frame(format!("{up}THI"), &thigh, v(0.03, 0.5 * knee_y, z * 0.08), FrameKind::Marker);
        s.frame(format!("{up}KNE"), &thigh, v(0.0, knee_y, z * 0.05), FrameKind::Marker);
        s.frame(format!("{up}TIB"), &shank, v(0.03, 0.5 * ankle_y, z * 0.06), FrameKind::Marker);
        s.frame(format!("{up}ANK"), &shank, v(0.0, ankle_y, z * 0.04), FrameKind::Marker);
        s.frame(format!("{up}HEE"), &foot, v(-0.06, -0.04, 0.0), FrameKind::Marker);
        s.frame(format!("{up}TOE"), &foot, v(0.14, -0.05, 0.0), FrameKind::Marker);
        s.frame(format!("{up}MT5"), &foot, v(0.10, -0.05, z * 0.04), FrameKind::Marker);
    }
    s
}

/// Marker names of [`bipedal_7_segment`], in model order (those of [`lower_body_3d`]).
pub fn bipedal_7_segment_markers() -> Vec<String> {
    lower_body_3d_markers()
}

/// The seed 004 7-segment bipedal model: the segments, masses and marker frames of
/// [`lower_body_3d`] with every joint below the floating pelvis spherical (hips, knees,
/// ankles: 3 rotations each, 24 velocity DOFs in all), as seed 004's model with spherical
/// joints. Named `bipedal_7_segment`.
pub fn bipedal_7_segment() -> ModelSpec {
    let mut s = lower_body_3d();
    s.name = "bipedal_7_segment".into();
    for g in s.segments.iter_mut().filter(|g| g.parent.is_some()) {
        g.joint.kind = JointKind::Spherical;
    }
    s
}

/// The y offset of the joint that attaches `segment` to its parent (negative: below).
fn joint_offset_y(s: &ModelSpec, segment: &str) -> f64 {
    s.segments.iter().find(|g| g.name == segment).map_or(-0.4, |g| g.joint.parent_to_joint.trans.y)
}
