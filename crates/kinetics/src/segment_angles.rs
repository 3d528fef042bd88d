//! Segment angles from marker triads (seed 001, `001_94cce2797cee93b4.txt`, "Data
//! Processing"): each segment's local frame from three (possibly averaged) marker points, and
//! the Cardan (or Euler) angles of a segment relative to another, to the lab or to the
//! progression frame.
//!
//! Construction (theory Eq. K5, with signed axes): the `primary` axis points from the origin
//! point to the axis point (or away from it when negative); the `secondary` axis lies in the
//! plane of the three points, orthogonal to the primary, towards the plane point (away when
//! negative); the third axis completes a right-handed frame. Angles: `R_rel = R_refᵀ R_seg`
//! decomposed in the sequence ([`crate::cardan::decompose`], mobile axes, `R = R_a R_b R_c`).
//!
//! The progression frame: x along the horizontal displacement of a segment's origin from its
//! first to its last valid frame, z the lab's vertical (up), y = z × x.

use crate::KineticsError;
use crate::cardan::{Sequence, decompose};
use nalgebra::{Matrix3, Vector3};

/// A signed frame axis: index (0 = x, 1 = y, 2 = z) and direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SignedAxis {
    /// Axis index.
    pub axis: usize,
    /// True when the axis points away from its marker.
    pub negative: bool,
}

impl SignedAxis {
    /// Parses `x`, `-y`, `+z` (case-insensitive).
    pub fn parse(text: &str) -> Option<SignedAxis> {
        let t = text.trim();
        let (negative, rest) = match t.strip_prefix('-') {
            Some(r) => (true, r),
            None => (false, t.strip_prefix('+').unwrap_or(t)),
        };
        let axis = match rest.to_ascii_lowercase().as_str() {
            "x" => 0,
            "y" => 1,
            "z" => 2,
            _ => return None,
        };
        Some(SignedAxis { axis, negative })
    }
}

/// A segment defined by marker points; each point is the mean of one or more markers.
#[derive(Debug, Clone, PartialEq)]
pub struct SegmentDef {
    /// Segment name.
    pub name: String,
    /// Markers averaged into the frame origin.
    pub origin: Vec<String>,
    /// Markers averaged into the point the primary axis points to.
    pub axis_point: Vec<String>,
    /// Markers averaged into the point that fixes the plane of the secondary axis.
    pub plane_point: Vec<String>,
    /// The primary axis (origin → axis point).
    pub primary: SignedAxis,
    /// The secondary axis (in the plane, towards the plane point).
    pub secondary: SignedAxis,
}

/// What an angle is measured against.
#[derive(Debug, Clone, PartialEq)]
pub enum Reference {
    /// Another segment (the proximal one for a joint angle).
    Segment(String),
    /// The lab frame.
    Lab,
    /// The progression frame, detected from the origin path of the named segment.
    Progression(String),
}

/// One angle output: the distal segment relative to a reference, in a sequence.
#[derive(Debug, Clone, PartialEq)]
pub struct AngleDef {
    /// Output name (columns `<name>_1_<axis>`, `<name>_2_<axis>`, `<name>_3_<axis>`).
    pub name: String,
    /// The moving segment.
    pub segment: String,
    /// What it moves relative to.
    pub reference: Reference,
    /// Rotation sequence (mobile axes).
    pub sequence: Sequence,
}

/// The signed-axis frame from three points; `Ok(None)` when a point is missing (NaN); an error
/// naming the segment when the points coincide or are collinear.
pub fn frame_from_points(
    seg: &SegmentDef,
    origin: Vector3<f64>,
    axis_point: Vector3<f64>,
    plane_point: Vector3<f64>,
) -> Result<Option<Matrix3<f64>>, KineticsError> {
    if ![origin, axis_point, plane_point].iter().all(|p| p.iter().all(|x| x.is_finite())) {
        return Ok(None);
    }
    let (p, s) = (seg.primary, seg.secondary);
    if p.axis == s.axis {
        return Err(KineticsError::DegenerateFrame {
            what: format!("segment `{}`: primary and secondary axes are the same axis", seg.name),
        });
    }
    let d1 = axis_point - origin;
    let n1 = d1.norm();
    let v = plane_point - origin;
    let scale = n1.max(v.norm());
    // the points are finite here
    if n1 <= 1e-9 * scale || n1 == 0.0 {
        return Err(KineticsError::DegenerateFrame {
            what: format!(
                "segment `{}`: the origin ({}) and axis point ({}) coincide",
                seg.name,
                seg.origin.join("+"),
                seg.axis_point.join("+")
            ),
        });
    }
    let e1 = d1 / n1;
    let w = v - e1 * e1.dot(&v);
    // collinear when the plane point's distance from the primary line is a tiny fraction
    if w.norm() <= 1e-6 * scale {
        return Err(KineticsError::DegenerateFrame {
            what: format!(
                "segment `{}`: its three points ({}, {}, {}) are collinear",
                seg.name,
                seg.origin.join("+"),
                seg.axis_point.join("+"),
                seg.plane_point.join("+")
            ),
        });
    }
    let e2 = w.normalize();
    let (e1, e2) = (if p.negative { -e1 } else { e1 }, if s.negative { -e2 } else { e2 });
    let third = 3 - p.axis - s.axis;
    let cyclic = (s.axis + 3 - p.axis) % 3 == 1;
    let e3 = if cyclic { e1.cross(&e2) } else { e2.cross(&e1) };
    let mut r = Matrix3::zeros();
    r.set_column(p.axis, &e1);
    r.set_column(s.axis, &e2);
    r.set_column(third, &e3);
    Ok(Some(r))
}

/// The progression frame from an origin path: x along the horizontal displacement between the
/// first and last finite points, z along `up`, y = z × x. `None` when the path has fewer than two
/// finite points or does not move horizontally.
pub fn progression_frame(path: &[Vector3<f64>], up: Vector3<f64>) -> Option<Matrix3<f64>> {
    let finite = |p: &&Vector3<f64>| p.iter().all(|x| x.is_finite());
    let a = path.iter().find(finite)?;
    let b = path.iter().rev().find(finite)?;
    let z = up.try_normalize(1e-12)?;
    let d = b - a;
    let x = (d - z * z.dot(&d)).try_normalize(1e-6)?;
    let y = z.cross(&x);
    Some(Matrix3::from_columns(&[x, y, z]))
}

/// Angles [rad] of `distal` relative to `reference` (both segment-to-lab rotations): the three
/// angles of `R_refᵀ R_distal` in `sequence`, or NaN when either frame is missing.
pub fn relative_angles(
    sequence: Sequence,
    reference: Option<&Matrix3<f64>>,
    distal: Option<&Matrix3<f64>>,
) -> [f64; 3] {
    match (reference, distal) {
        (Some(r), Some(d)) => decompose(sequence, &(r.transpose() * d)).angles,
        _ => [f64::NAN; 3],
    }
}

/// A named set of segment and angle definitions.
#[derive(Debug, Clone, PartialEq)]
pub struct AngleSet {
    /// Segments, each from three marker points.
    pub segments: Vec<SegmentDef>,
    /// Angles to compute.
    pub angles: Vec<AngleDef>,
}

fn def(
    name: &str,
    o: &[&str],
    a: &[&str],
    p: &[&str],
    primary: &str,
    secondary: &str,
) -> SegmentDef {
    let v = |x: &[&str]| x.iter().map(|s| s.to_string()).collect();
    SegmentDef {
        name: name.into(),
        origin: v(o),
        axis_point: v(a),
        plane_point: v(p),
        primary: SignedAxis::parse(primary).expect("preset axis"), // ok: constant axis letters
        secondary: SignedAxis::parse(secondary).expect("preset axis"), // ok: constant axis letters
    }
}

fn angle(name: &str, segment: &str, reference: Reference, sequence: Sequence) -> AngleDef {
    AngleDef { name: name.into(), segment: segment.into(), reference, sequence }
}

/// Plug-in Gait marker names (lower body + trunk): three-marker frames with x forward, y to the
/// left, z up in the neutral posture (not the CGM 1.0 joint-centre frames). Segments: pelvis
/// (ASIS and PSIS), thorax (C7, T10, CLAV), thigh (knee, ASIS, thigh wand), shank (ankle, knee,
/// tibia wand), foot (heel, toe, ankle). Angles: pelvis and thorax to the progression frame,
/// thorax to the pelvis, hip, knee and ankle of each side, all X-Y-Z unless `sequence` is given.
pub fn plug_in_gait(sequence: Sequence) -> AngleSet {
    let progression = || Reference::Progression("pelvis".into());
    let mut segments = vec![
        def("pelvis", &["LASI", "RASI"], &["LASI"], &["LPSI", "RPSI"], "y", "-x"),
        def("thorax", &["T10"], &["C7"], &["CLAV"], "z", "x"),
    ];
    let mut angles = vec![
        angle("pelvis", "pelvis", progression(), sequence),
        angle("thorax", "thorax", progression(), sequence),
        angle("spine", "thorax", Reference::Segment("pelvis".into()), sequence),
    ];
    for (s, lateral) in [("R", "-y"), ("L", "y")] {
        let m = |n: &str| format!("{s}{n}");
        let lo = s.to_ascii_lowercase();
        let (asi, kne, thi, ank, tib, hee, toe) =
            (m("ASI"), m("KNE"), m("THI"), m("ANK"), m("TIB"), m("HEE"), m("TOE"));
        segments.push(def(&format!("thigh_{lo}"), &[&kne], &[&asi], &[&thi], "z", lateral));
        segments.push(def(&format!("shank_{lo}"), &[&ank], &[&kne], &[&tib], "z", lateral));
        segments.push(def(&format!("foot_{lo}"), &[&hee], &[&toe], &[&ank], "x", "z"));
        let seg = |n: &str| Reference::Segment(format!("{n}_{lo}"));
        angles.push(angle(
            &format!("hip_{lo}"),
            &format!("thigh_{lo}"),
            Reference::Segment("pelvis".into()),
            sequence,
        ));
        angles.push(angle(&format!("knee_{lo}"), &format!("shank_{lo}"), seg("thigh"), sequence));
        angles.push(angle(&format!("ankle_{lo}"), &format!("foot_{lo}"), seg("shank"), sequence));
    }
    AngleSet { segments, angles }
}

/// Seed 001's marker set (Table 1; names without spaces: `RHeel`, `LToe`, `RAnkle`, `LHip`,
/// `RPSIS`, `LASIS`, `T10`, `C7`, `RShoulder`, …) and its four segments: trunk (above the
/// lesion: C7, shoulders, T10), pelvis (ASIS, PSIS), and the two locked legs (ankle, hip, heel),
/// frames x forward, y left, z up; angles X-Y-Z (the paper's Cardan sequence) of each segment to
/// the lab and to the progression frame, and of the trunk and legs to the pelvis.
pub fn seed001(sequence: Sequence) -> AngleSet {
    let segments = vec![
        def("trunk", &["T10"], &["C7"], &["LShoulder"], "z", "y"),
        def("pelvis", &["LASIS", "RASIS"], &["LASIS"], &["LPSIS", "RPSIS"], "y", "-x"),
        def("leg_r", &["RAnkle"], &["RHip"], &["RToe"], "z", "x"),
        def("leg_l", &["LAnkle"], &["LHip"], &["LToe"], "z", "x"),
    ];
    let mut angles = Vec::new();
    for s in ["trunk", "pelvis", "leg_r", "leg_l"] {
        angles.push(angle(&format!("{s}_lab"), s, Reference::Lab, sequence));
        angles.push(angle(
            &format!("{s}_progression"),
            s,
            Reference::Progression("pelvis".into()),
            sequence,
        ));
    }
    for s in ["trunk", "leg_r", "leg_l"] {
        angles.push(angle(
            &format!("{s}_pelvis"),
            s,
            Reference::Segment("pelvis".into()),
            sequence,
        ));
    }
    AngleSet { segments, angles }
}

#[cfg(test)]
#[path = "tests/segment_angles_unit.rs"]
mod tests;
