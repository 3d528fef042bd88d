//! OpenSim joints → [`JointSpec`]s: kinds, frames, coordinates.

use super::function::{function_node, read_function};
use super::xml::{self, Ctx};
use super::{MotionType, OsimCoordinate, OsimError};
use crate::{AxisFunction, CustomJoint, JointKind, JointSpec, Pose, Rot3, TransformAxis, Vec3};
use roxmltree::Node;
use std::collections::HashMap;

/// Joint types this reader understands.
const KNOWN: [&str; 8] = [
    "PinJoint",
    "WeldJoint",
    "SliderJoint",
    "UniversalJoint",
    "PlanarJoint",
    "BallJoint",
    "FreeJoint",
    "CustomJoint",
];

/// A joint as read.
pub(crate) struct JointRead {
    /// The joint (kind, frames, coordinate names).
    pub(crate) spec: JointSpec,
    /// Parent body (`None`: the ground).
    pub(crate) parent: Option<String>,
    /// Child body.
    pub(crate) child: String,
    /// Its coordinates, in OpenSim's order.
    pub(crate) coordinates: Vec<OsimCoordinate>,
    /// OpenSim joint type.
    pub(crate) kind_name: &'static str,
}

/// OpenSim's body-fixed X–Y–Z orientation `R = Rx(a) Ry(b) Rz(c)` [rad].
fn xyz_body_fixed(v: Vec3) -> Rot3 {
    Rot3::rot_x(v.x) * Rot3::rot_y(v.y) * Rot3::rot_z(v.z)
}

/// A pose from `translation`/`orientation`-like children of `n` (absent: zero).
fn offset(cx: &Ctx, n: Node, trans_tag: &str, rot_tag: &str) -> Result<Pose, OsimError> {
    let t = match xml::child(n, trans_tag) {
        Some(c) => cx.vec3(c)?,
        None => Vec3::zeros(),
    };
    let r = match xml::child(n, rot_tag) {
        Some(c) => cx.vec3(c)?,
        None => Vec3::zeros(),
    };
    Ok(Pose::new(xyz_body_fixed(r), t))
}

/// Reads a joint element (OpenSim 4 in a `JointSet`, or OpenSim 3 inside its child `Body`).
pub(crate) fn read_joint(
    cx: &Ctx,
    jn: Node,
    ground: &str,
    bodies: &HashMap<String, usize>,
    _version: u32,
) -> Result<JointRead, OsimError> {
    let tag = jn.tag_name().name();
    let Some(&kind_name) = KNOWN.iter().find(|k| **k == tag) else {
        return Err(cx.err(
            jn,
            &format!("unsupported joint type `{tag}` (hint: supported are {})", KNOWN.join(", ")),
        ));
    };
    let name = cx.name(jn)?;
    if let Some(r) = xml::child(jn, "reverse")
        && cx.boolean(r)?
    {
        return Err(cx.err(jn, "reversed joints are not supported (hint: set <reverse> to false and swap parent and child)"));
    }
    let body_or_ground = |b: String, at: Node| -> Result<Option<String>, OsimError> {
        if b == ground {
            Ok(None)
        } else if bodies.contains_key(&b) {
            Ok(Some(b))
        } else {
            Err(cx.err(at, &format!("body `{b}` is not in the BodySet (hint: check the spelling)")))
        }
    };

    // parent and child frames
    let (parent, parent_to_joint, child, child_to_joint) = if let Some(pb) =
        xml::child(jn, "parent_body")
    {
        // OpenSim 3: the joint sits in its child body's <Joint>
        let child = jn
            .ancestors()
            .find(|a| a.has_tag_name("Body"))
            .and_then(|b| b.attribute("name"))
            .ok_or_else(|| cx.err(jn, "OpenSim 3 joint outside a <Body>"))?
            .to_string();
        let parent = body_or_ground(cx.text(pb), pb)?;
        let p = offset(cx, jn, "location_in_parent", "orientation_in_parent")?;
        let c = offset(cx, jn, "location", "orientation")?;
        (parent, p, child, c)
    } else {
        let frames: Vec<Node> = xml::child(jn, "frames")
            .map(|f| f.children().filter(|c| c.is_element()).collect())
            .unwrap_or_default();
        let resolve = |tag: &str| -> Result<(Option<String>, Pose), OsimError> {
            let s = xml::child(jn, tag).ok_or_else(|| cx.err(jn, &format!("has no <{tag}>")))?;
            let mut path = cx.text(s);
            let mut pose = Pose::identity();
            let mut at = s;
            // follow offset frames down to a body (at most as many steps as frames)
            for _ in 0..=frames.len() {
                let comp = xml::last_path_component(&path).to_string();
                if let Some(f) = frames.iter().find(|f| f.attribute("name") == Some(&comp)) {
                    pose = offset(cx, *f, "translation", "orientation")? * pose;
                    let sp = xml::child(*f, "socket_parent")
                        .ok_or_else(|| cx.err(*f, "has no <socket_parent>"))?;
                    path = cx.text(sp);
                    at = sp;
                    continue;
                }
                return Ok((body_or_ground(comp, at)?, pose));
            }
            Err(cx.err(s, "offset frames form a cycle"))
        };
        let (parent, p) = resolve("socket_parent_frame")?;
        let (child, c) = resolve("socket_child_frame")?;
        let child = child.ok_or_else(|| cx.err(jn, "the child frame is the ground"))?;
        (parent, p, child, c)
    };

    // coordinate settings as given in the file, by name, in file order
    let coord_nodes: Vec<Node> = match xml::child(jn, "coordinates") {
        Some(c) => {
            c.children().filter(|n| n.is_element() && n.has_tag_name("Coordinate")).collect()
        }
        None => xml::child(jn, "CoordinateSet")
            .map(|s| xml::objects(s).filter(|n| n.has_tag_name("Coordinate")).collect())
            .unwrap_or_default(),
    };
    let mut listed: Vec<String> = Vec::new();
    for c in &coord_nodes {
        listed.push(cx.name(*c)?);
    }
    let coordinate = |cname: &str, motion: MotionType| -> Result<OsimCoordinate, OsimError> {
        let mut c = OsimCoordinate {
            name: cname.to_string(),
            joint: name.clone(),
            motion,
            default_value: 0.0,
            default_speed: 0.0,
            range: [f64::NEG_INFINITY, f64::INFINITY],
            clamped: false,
            locked: false,
        };
        if let Some(n) =
            coord_nodes.iter().find(|n| n.attribute("name").map(str::trim) == Some(cname))
        {
            if let Some(v) = xml::child(*n, "default_value") {
                c.default_value = cx.number(v)?;
            }
            if let Some(v) = xml::child(*n, "default_speed_value") {
                c.default_speed = cx.number(v)?;
            }
            if let Some(v) = xml::child(*n, "range") {
                match cx.numbers(v)?.as_slice() {
                    [lo, hi] => c.range = [*lo, *hi],
                    other => {
                        return Err(
                            cx.err(v, &format!("needs 2 numbers (min max), found {}", other.len()))
                        );
                    }
                }
            }
            if let Some(v) = xml::child(*n, "clamped") {
                c.clamped = cx.boolean(v)?;
            }
            if let Some(v) = xml::child(*n, "locked") {
                c.locked = cx.boolean(v)?;
            }
        }
        Ok(c)
    };
    // names for a fixed-structure joint: the file's, else OpenSim's generated `<joint>_coord_k`
    let fixed_names = |n: usize| -> Result<Vec<String>, OsimError> {
        if listed.is_empty() {
            return Ok((0..n).map(|k| format!("{name}_coord_{k}")).collect());
        }
        if listed.len() != n {
            return Err(cx.err(
                jn,
                &format!("a {kind_name} has {n} coordinates but {} are listed", listed.len()),
            ));
        }
        Ok(listed.clone())
    };
    let (x, y, z) = (Vec3::x(), Vec3::y(), Vec3::z());
    let rot = |axis: Vec3, k: Option<usize>| match k {
        Some(k) => TransformAxis::coordinate(axis, k),
        None => TransformAxis::fixed(axis),
    };
    use MotionType::{Rotational as R, Translational as T};
    let (kind, names, motions): (JointKind, Vec<String>, Vec<MotionType>) = match kind_name {
        "WeldJoint" => (JointKind::Fixed, Vec::new(), Vec::new()),
        "PinJoint" => (JointKind::Revolute { axis: z }, fixed_names(1)?, vec![R]),
        "SliderJoint" => (JointKind::Prismatic { axis: x }, fixed_names(1)?, vec![T]),
        "UniversalJoint" => (
            JointKind::Custom(CustomJoint {
                rotations: [rot(x, Some(0)), rot(y, Some(1)), rot(z, None)],
                translations: [rot(x, None), rot(y, None), rot(z, None)],
            }),
            fixed_names(2)?,
            vec![R, R],
        ),
        "PlanarJoint" => (
            JointKind::Custom(CustomJoint {
                rotations: [rot(z, Some(0)), rot(x, None), rot(y, None)],
                translations: [rot(x, Some(1)), rot(y, Some(2)), rot(z, None)],
            }),
            fixed_names(3)?,
            vec![R, T, T],
        ),
        "BallJoint" => (
            JointKind::Custom(CustomJoint {
                rotations: [rot(x, Some(0)), rot(y, Some(1)), rot(z, Some(2))],
                translations: [rot(x, None), rot(y, None), rot(z, None)],
            }),
            fixed_names(3)?,
            vec![R, R, R],
        ),
        "FreeJoint" => (
            JointKind::Custom(CustomJoint {
                rotations: [rot(x, Some(0)), rot(y, Some(1)), rot(z, Some(2))],
                translations: [rot(x, Some(3)), rot(y, Some(4)), rot(z, Some(5))],
            }),
            fixed_names(6)?,
            vec![R, R, R, T, T, T],
        ),
        _ => custom(cx, jn)?,
    };
    let mut coordinates = Vec::with_capacity(names.len());
    for (n, m) in names.iter().zip(&motions) {
        // OpenSim 3 files state the motion type; OpenSim 3 tools (which made their results)
        // used it, so it wins over the type derived from the transform
        let stated = coord_nodes
            .iter()
            .find(|c| c.attribute("name").map(str::trim) == Some(n.as_str()))
            .and_then(|c| xml::child(*c, "motion_type"))
            .map(|t| cx.text(t).to_ascii_lowercase());
        let m = match stated.as_deref() {
            Some("rotational") => MotionType::Rotational,
            Some("translational") => MotionType::Translational,
            Some("coupled") => MotionType::Coupled,
            _ => *m,
        };
        coordinates.push(coordinate(n, m)?);
    }
    let spec = JointSpec { name, kind, parent_to_joint, child_to_joint, coordinates: names };
    Ok(JointRead { spec, parent, child, coordinates, kind_name })
}

/// A `CustomJoint`'s `SpatialTransform`: six axes, the coordinates in order of first
/// appearance, and OpenSim's motion type of each.
fn custom(cx: &Ctx, jn: Node) -> Result<(JointKind, Vec<String>, Vec<MotionType>), OsimError> {
    let st = xml::child(jn, "SpatialTransform")
        .ok_or_else(|| cx.err(jn, "a CustomJoint needs a <SpatialTransform>"))?;
    let axes: Vec<Node> =
        st.children().filter(|c| c.is_element() && c.has_tag_name("TransformAxis")).collect();
    if axes.len() != 6 {
        return Err(cx.err(
            st,
            &format!(
                "needs 6 <TransformAxis> (3 rotations, then 3 translations), found {}",
                axes.len()
            ),
        ));
    }
    let mut names: Vec<String> = Vec::new();
    let mut motions: Vec<Option<MotionType>> = Vec::new();
    let mut built: Vec<TransformAxis> = Vec::with_capacity(6);
    for (j, a) in axes.iter().enumerate() {
        let axis = match xml::child(*a, "axis") {
            Some(n) => cx.vec3(n)?,
            None => return Err(cx.err(*a, "has no <axis>")),
        };
        let coord_names: Vec<String> = xml::child(*a, "coordinates")
            .map(|n| cx.text(n).split_whitespace().map(str::to_string).collect())
            .unwrap_or_default();
        let function = read_function(cx, function_node(cx, *a)?)?;
        let coordinate = match coord_names.as_slice() {
            [] => None,
            [c] => Some(match names.iter().position(|n| n == c) {
                Some(k) => k,
                None => {
                    names.push(c.clone());
                    motions.push(None);
                    names.len() - 1
                }
            }),
            _ => return Err(cx.err(*a, "functions of several coordinates are not supported")),
        };
        if let Some(k) = coordinate
            && let Some(m) = motions.get_mut(k)
        {
            // OpenSim: a ±identity LinearFunction makes the axis pure; anything else couples
            let pure = matches!(function, AxisFunction::Linear { slope, .. } if slope == 1.0 || slope == -1.0);
            if pure {
                *m = Some(if j < 3 { MotionType::Rotational } else { MotionType::Translational });
            } else if m.is_none() {
                *m = Some(MotionType::Coupled);
            }
        }
        built.push(TransformAxis { axis, coordinate, function });
    }
    let mut it = built.into_iter();
    let mut next = || it.next().ok_or_else(|| cx.err(st, "needs 6 transform axes"));
    let rotations = [next()?, next()?, next()?];
    let translations = [next()?, next()?, next()?];
    let motions = motions.into_iter().map(|m| m.unwrap_or(MotionType::Coupled)).collect();
    Ok((JointKind::Custom(CustomJoint { rotations, translations }), names, motions))
}
