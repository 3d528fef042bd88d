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

use exodyn_model::{
    AxisFunction, CustomJoint, FrameKind, JointKind, JointModel, Model, ModelSpec, TransformAxis,
    Vec3, samples,
};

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
    to_bipedal_7_segment(lower_body_3d())
}

/// A model with the [`lower_body_3d`] segments (e.g. the preset scaled to a subject) turned
/// into the seed 004 model: every joint below the root made spherical, named
/// `bipedal_7_segment`; segments, masses, placements and markers unchanged.
pub fn to_bipedal_7_segment(mut s: ModelSpec) -> ModelSpec {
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

/// Whether `model` has the [`lower_body_3d`] topology, which the 3-D gait analysis's angle and
/// moment columns are defined on: exactly the segments `pelvis` (the only root, joint `pelvis`
/// free), and per side `s` in `l`, `r`: `thigh_s` on `pelvis` (joint `hip_s` spherical),
/// `shank_s` on `thigh_s` (joint `knee_s` a hinge about −z, flexion positive), `foot_s` on
/// `shank_s` (joint `ankle_s` universal, dorsiflexion about z then inversion about x). Joint
/// placements, lengths, masses and markers may be anything (a subject's model). `Err` says the
/// first difference found.
pub fn lower_body_3d_topology(model: &Model) -> Result<(), String> {
    let segments = model.segments();
    if segments.len() != 7 {
        return Err(format!(
            "{} segments after welding fixed joints (lower_body_3d has 7: pelvis, thigh, shank, foot per side)",
            segments.len()
        ));
    }
    let near = |a: &Vec3, b: Vec3| (a - b).norm() < 1e-9;
    let check = |name: &str,
                 parent: Option<&str>,
                 joint: &str,
                 kind: &dyn Fn(&JointModel) -> bool,
                 what: &str| {
        let id = model.segment_id(name).ok_or_else(|| format!("no segment {name}"))?;
        let (seg, j) = (&segments[id.0], &model.joints()[id.0]); // ok: ids index the model's own lists
        let parent_name = seg.parent.and_then(|p| segments.get(p.0)).map(|p| p.name.as_str());
        if parent_name != parent {
            return Err(format!(
                "segment {name} is on {} (lower_body_3d: on {})",
                parent_name.unwrap_or("the world"),
                parent.unwrap_or("the world")
            ));
        }
        if j.name != joint || !kind(&j.model) {
            return Err(format!(
                "segment {name}: joint {} ({:?}) where lower_body_3d has {joint}, {what}",
                j.name, j.model
            ));
        }
        Ok(())
    };
    check("pelvis", None, "pelvis", &|k| matches!(k, JointModel::Free), "free")?;
    for s in ["l", "r"] {
        let (thigh, shank, foot) =
            (format!("thigh_{s}"), format!("shank_{s}"), format!("foot_{s}"));
        check(
            &thigh,
            Some("pelvis"),
            &format!("hip_{s}"),
            &|k| matches!(k, JointModel::Spherical),
            "spherical",
        )?;
        check(
            &shank,
            Some(&thigh),
            &format!("knee_{s}"),
            &|k| matches!(k, JointModel::Revolute { axis } if near(axis, -Vec3::z())),
            "a hinge about -z",
        )?;
        check(
            &foot,
            Some(&shank),
            &format!("ankle_{s}"),
            &|k| matches!(k, JointModel::Custom(c) if universal_zx(c)),
            "universal about z then x",
        )?;
    }
    Ok(())
}

/// Whether a compiled joint is the preset's universal ankle: a rotation about z by its first
/// coordinate, then about x by its second, nothing else moving (what a spec's
/// `Universal { axis1: z, axis2: x }` compiles to).
fn universal_zx(c: &CustomJoint) -> bool {
    let near = |a: &Vec3, b: Vec3| (a - b).norm() < 1e-9;
    let moving = |t: &TransformAxis, axis: Vec3, k: usize| {
        t.coordinate == Some(k)
            && near(&t.axis, axis)
            && matches!(t.function, AxisFunction::Linear { slope, intercept } if slope == 1.0 && intercept == 0.0)
    };
    let still = |t: &TransformAxis| {
        t.coordinate.is_none() && matches!(t.function, AxisFunction::Constant(v) if v == 0.0)
    };
    moving(&c.rotations[0], Vec3::z(), 0)
        && moving(&c.rotations[1], Vec3::x(), 1)
        && still(&c.rotations[2])
        && c.translations.iter().all(still)
}

#[cfg(test)]
#[path = "tests/presets_unit.rs"]
mod tests;
