//! Reader for OpenSim model files (`.osim`, OpenSim 3.x and 4.x layouts).
//!
//! What is read: bodies (mass, mass centre, inertia about the mass centre), joints (`PinJoint`,
//! `WeldJoint`, `SliderJoint`, `UniversalJoint`, `PlanarJoint`, `BallJoint`, `FreeJoint`,
//! `CustomJoint` with its `SpatialTransform`), the joints' parent and child frames (OpenSim 4
//! `PhysicalOffsetFrame`s in a joint's `frames`; OpenSim 3 `location_in_parent`,
//! `orientation_in_parent`, `location`, `orientation`), coordinates (default value and speed,
//! range, clamped, locked, motion type), gravity and the `MarkerSet`. Forces (muscles,
//! actuators), constraints, contact geometry, probes, controllers and wrap objects are skipped;
//! [`OsimModel::skipped`] lists what was skipped, once.
//!
//! # OpenSim semantics kept
//! - Orientations (`orientation`, `orientation_in_parent`) are body-fixed X–Y–Z rotation
//!   sequences: `R = Rx(θ1) · Ry(θ2) · Rz(θ3)`.
//! - A `CustomJoint`'s child frame is placed in its parent frame by the three rotation axes
//!   applied in order, each about the axis as it appears after the rotations before it
//!   (body-fixed), and by the translations along the parent frame's axes (Simbody's
//!   `MobilizedBody::FunctionBased`); see [`crate::CustomJoint`].
//! - A `CustomJoint`'s coordinates are ordered as they first appear in its `SpatialTransform`
//!   (OpenSim reorders them so since 4.4); its motion type follows OpenSim's rule: an axis
//!   driven by a `LinearFunction` of slope ±1 makes the coordinate rotational (rotation axes) or
//!   translational (translation axes), any other function makes it coupled unless it is
//!   already pure on another axis. An OpenSim 3 `<motion_type>` given in the file wins (OpenSim 3
//!   used it: e.g. Rajagopal's `knee_angle_r_beta` is rotational there, in degrees in IK files).
//! - [`OsimModel::coordinates`] is in OpenSim's coordinate order: joints in `JointSet` (or
//!   OpenSim 3 `BodySet`) order, each joint's coordinates in its order. This is the column
//!   order of OpenSim's `inverse_dynamics.sto` for tree models read in that order.
//! - `PinJoint` rotates about the joint frames' z axis, `SliderJoint` translates along x,
//!   `UniversalJoint` rotates about x then the new y, `PlanarJoint` has (rz, tx, ty).
//!   `BallJoint` and `FreeJoint` are read as body-fixed X–Y–Z Euler angles (OpenSim's
//!   coordinates); OpenSim's own generalized forces for those two are along angular-velocity
//!   mobilities, so their moments differ from OpenSim's (a note says so when one is present).

mod function;
mod joint;
mod marker_set;
mod prune;
mod writer;
mod xml;

use crate::{
    CouplingLaw, CouplingSpec, FrameKind, FrameSpec, Mat3, ModelError, ModelSpec, Pose,
    SegmentSpec, Vec3,
};
use roxmltree::{Document, Node};
use std::collections::HashMap;
use std::path::Path;

pub use marker_set::{OsimMarker, parse_marker_set, read_marker_set, update_marker_set};
pub use writer::{WriteError, WriteOptions, Written, write, xyz_body_fixed_angles};
pub(crate) use xml::Ctx;

/// What an OpenSim coordinate moves (OpenSim's `Coordinate::MotionType`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MotionType {
    /// An angle [rad]; its generalized force is a moment (`<name>_moment`, N m).
    Rotational,
    /// A length [m]; its generalized force is a force (`<name>_force`, N).
    Translational,
    /// Drives an axis through a function other than ±identity; OpenSim labels its generalized
    /// force `<name>_force`.
    Coupled,
}

impl MotionType {
    /// Name as OpenSim writes it.
    pub fn name(self) -> &'static str {
        match self {
            MotionType::Rotational => "rotational",
            MotionType::Translational => "translational",
            MotionType::Coupled => "coupled",
        }
    }
}

/// One OpenSim coordinate (generalized coordinate) and its settings.
#[derive(Debug, Clone, PartialEq)]
pub struct OsimCoordinate {
    /// Coordinate name (also the DOF name in the compiled model).
    pub name: String,
    /// The joint it belongs to.
    pub joint: String,
    /// Motion type (decides rad vs m and `_moment` vs `_force`).
    pub motion: MotionType,
    /// Default value [rad or m].
    pub default_value: f64,
    /// Default speed [rad/s or m/s].
    pub default_speed: f64,
    /// Range `[min, max]` [rad or m].
    pub range: [f64; 2],
    /// Whether values are clamped to the range.
    pub clamped: bool,
    /// Whether the coordinate is locked at its default value.
    pub locked: bool,
}

/// A model read from an `.osim` file.
#[derive(Debug, Clone, PartialEq)]
pub struct OsimModel {
    /// The model, ready for [`ModelSpec::compile`]; segment and joint names are OpenSim's,
    /// DOF names are the coordinate names, markers are frames of kind [`FrameKind::Marker`].
    pub spec: ModelSpec,
    /// Coordinates in OpenSim's order (see the module docs).
    pub coordinates: Vec<OsimCoordinate>,
    /// OpenSim document version (e.g. 30000, 40000).
    pub version: u32,
    /// What was skipped: `(element type, count)`, e.g. `("Thelen2003Muscle", 54)`.
    pub skipped: Vec<(String, usize)>,
    /// Remarks on what was read (approximations, ignored settings).
    pub notes: Vec<String>,
    /// The enabled `CoordinateCouplerConstraint`s, as couplings (dependent = scale · f(independent)).
    pub couplings: Vec<CouplingSpec>,
}

impl OsimModel {
    /// One line listing everything skipped, or `None` if nothing was.
    pub fn skipped_note(&self) -> Option<String> {
        if self.skipped.is_empty() {
            return None;
        }
        let list: Vec<String> = self.skipped.iter().map(|(k, n)| format!("{n} {k}")).collect();
        Some(format!("skipped (not used by rigid-body dynamics): {}", list.join(", ")))
    }

    /// A coordinate by name.
    pub fn coordinate(&self, name: &str) -> Option<&OsimCoordinate> {
        self.coordinates.iter().find(|c| c.name == name)
    }
}

/// Why an `.osim` file was rejected.
#[derive(Debug, thiserror::Error)]
pub enum OsimError {
    /// The file could not be read.
    #[error("{path}: cannot read the file: {source} (hint: check the path and permissions)")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is not well-formed XML.
    #[error("{path}: not well-formed XML: {message} (hint: is this an .osim file?)")]
    Xml {
        /// The file.
        path: String,
        /// The parser's message (with line and column).
        message: String,
    },
    /// An element is missing, malformed or of an unsupported kind.
    #[error("{path}:{line}: <{element}>: {reason}")]
    Element {
        /// The file.
        path: String,
        /// Line of the element (1-based).
        line: u32,
        /// Element tag (and name attribute, if any).
        element: String,
        /// What is wrong and what to do.
        reason: String,
    },
    /// The model read is not a valid rigid-body model.
    #[error("{path}: {source}")]
    Model {
        /// The file.
        path: String,
        /// The validation error.
        source: ModelError,
    },
}

/// Reads an `.osim` file.
pub fn read(path: impl AsRef<Path>) -> Result<OsimModel, OsimError> {
    let path = path.as_ref();
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|source| OsimError::Io { path: shown.clone(), source })?;
    parse(&text, &shown)
}

/// Parses the text of an `.osim` file; `source` names it in messages.
pub fn parse(text: &str, source: &str) -> Result<OsimModel, OsimError> {
    parse_with(text, source, true)
}

/// [`parse`], with or without blanking the skipped blocks first (`false`: tests compare both).
fn parse_with(text: &str, source: &str, blank: bool) -> Result<OsimModel, OsimError> {
    // the content of skipped blocks is removed so the parser does not build it
    let pruned = if blank { prune::prune(text) } else { None };
    let (kept, shifts, counted) = match &pruned {
        Some(p) => (p.text.as_str(), p.shifts.as_slice(), p.counts.as_slice()),
        None => (text, &[][..], &[][..]),
    };
    let xml_error =
        |e: roxmltree::Error| OsimError::Xml { path: source.into(), message: e.to_string() };
    let doc = match Document::parse(kept) {
        Ok(doc) => doc,
        // the message (line, column) from the text as it is
        Err(e) if pruned.is_some() => {
            return Err(xml_error(Document::parse(text).err().unwrap_or(e)));
        }
        Err(e) => return Err(xml_error(e)),
    };
    let cx = Ctx { doc: &doc, path: source, shifts };
    let root = doc.root_element();
    let (version, model) = if root.has_tag_name("OpenSimDocument") {
        let version = root.attribute("Version").and_then(|v| v.trim().parse().ok()).unwrap_or(0);
        let model = xml::child(root, "Model").ok_or_else(|| {
            cx.err(root, "has no <Model> element (hint: is this an .osim model?)")
        })?;
        (version, model)
    } else if root.has_tag_name("Model") {
        (0, root)
    } else {
        return Err(cx.err(root, "the root element is neither <OpenSimDocument> nor <Model>"));
    };
    read_model(&cx, model, version, counted)
}

/// A body as read: its mass properties and where it is in the file.
struct Body<'a, 'i> {
    node: Node<'a, 'i>,
    name: String,
    mass: f64,
    com: Vec3,
    inertia: Mat3,
}

/// `counted`: object counts of the sets whose content [`prune::prune`] blanked.
fn read_model(
    cx: &Ctx,
    model: Node,
    version: u32,
    counted: &[(&'static str, Vec<(String, usize)>)],
) -> Result<OsimModel, OsimError> {
    let name = model.attribute("name").unwrap_or("osim").to_string();
    let gravity = match xml::child(model, "gravity") {
        Some(g) => cx.vec3(g)?,
        None => Vec3::new(0.0, -9.80665, 0.0),
    };
    let mut spec = ModelSpec::new(name, gravity);
    let mut skipped: Vec<(String, usize)> = Vec::new();
    let mut notes = Vec::new();

    let ground = xml::child(model, "Ground")
        .and_then(|g| g.attribute("name"))
        .unwrap_or("ground")
        .to_string();

    // bodies (OpenSim 3 keeps the ground as a body and each joint inside its child body)
    let bodyset = xml::child(model, "BodySet")
        .ok_or_else(|| cx.err(model, "has no <BodySet> (hint: is this an OpenSim model?)"))?;
    let mut bodies: Vec<Body> = Vec::new();
    let mut joint_nodes: Vec<Node> = Vec::new();
    for b in xml::objects(bodyset) {
        if !b.has_tag_name("Body") {
            return Err(cx.err(b, "unknown body type (hint: only <Body> is supported)"));
        }
        let bname = cx.name(b)?;
        if bname == ground {
            continue;
        }
        if let Some(j) = xml::child(b, "Joint") {
            joint_nodes.extend(j.children().filter(|c| c.is_element()));
        }
        bodies.push(read_body(cx, b, bname)?);
    }
    if let Some(js) = xml::child(model, "JointSet") {
        joint_nodes.extend(xml::objects(js));
    }

    // joints, in file order; each makes its child body a segment
    let mut seen_coordinates: HashMap<String, ()> = HashMap::new();
    let mut coordinates = Vec::new();
    let mut attached: HashMap<String, usize> = HashMap::new();
    let body_index: HashMap<String, usize> =
        bodies.iter().enumerate().map(|(i, b)| (b.name.clone(), i)).collect();
    for jn in joint_nodes {
        let j = joint::read_joint(cx, jn, &ground, &body_index, version)?;
        if matches!(j.kind_name, "BallJoint" | "FreeJoint") {
            notes.push(format!(
                "joint `{}` ({}): read as body-fixed X-Y-Z Euler angles; OpenSim's generalized forces for this joint are along angular-velocity mobilities and differ",
                j.spec.name, j.kind_name
            ));
        }
        for c in &j.coordinates {
            if seen_coordinates.insert(c.name.clone(), ()).is_some() {
                return Err(cx.err(jn, &format!("coordinate `{}` is defined twice", c.name)));
            }
        }
        coordinates.extend(j.coordinates);
        let Some(&bi) = body_index.get(&j.child) else {
            return Err(cx.err(jn, &format!("child body `{}` is not in the BodySet", j.child)));
        };
        if attached.insert(j.child.clone(), bi).is_some() {
            return Err(cx.err(
                jn,
                &format!(
                    "body `{}` is the child of a second joint (closed loops are not supported)",
                    j.child
                ),
            ));
        }
        let b = &bodies[bi]; // ok: bi comes from body_index over `bodies`
        let (inertia, repaired) = triangle_repair(b.inertia);
        if let Some((from, to)) = repaired {
            notes.push(format!(
                "body `{}`: principal moments violate the triangle inequality I1 + I2 >= I3 (OpenSim accepts them); the largest was lowered from {from:.6e} to {to:.6e} kg m^2",
                b.name
            ));
        }
        spec.segments.push(SegmentSpec {
            name: b.name.clone(),
            parent: j.parent,
            joint: j.spec,
            mass: b.mass,
            com: b.com,
            inertia,
        });
    }
    for b in &bodies {
        if !attached.contains_key(&b.name) {
            return Err(cx.err(
                b.node,
                &format!("body `{}` is attached by no joint (hint: add a joint to its parent or to the ground)", b.name),
            ));
        }
    }

    // markers
    if let Some(ms) = xml::child(model, "MarkerSet") {
        let mut on_ground = 0usize;
        for m in xml::objects(ms) {
            if !m.has_tag_name("Marker") {
                continue;
            }
            let mname = cx.name(m)?;
            let body = match xml::child(m, "socket_parent_frame").or_else(|| xml::child(m, "body"))
            {
                Some(n) => xml::last_path_component(&cx.text(n)).to_string(),
                None => return Err(cx.err(m, "has neither <socket_parent_frame> nor <body>")),
            };
            let location = match xml::child(m, "location") {
                Some(n) => cx.vec3(n)?,
                None => Vec3::zeros(),
            };
            if body == ground {
                on_ground += 1;
                continue;
            }
            if !body_index.contains_key(&body) {
                return Err(
                    cx.err(m, &format!("marker on `{body}`, which is not a body of the model"))
                );
            }
            spec.frames.push(FrameSpec {
                name: mname,
                segment: body,
                pose: Pose::from_translation(location),
                kind: FrameKind::Marker,
            });
        }
        if on_ground > 0 {
            notes.push(format!("{on_ground} marker(s) fixed on the ground were not kept"));
        }
    }

    // everything else is skipped, counted by element type
    let mut count = |tag: &str, by: usize| match skipped.iter_mut().find(|(k, _)| k == tag) {
        Some((_, n)) => *n += by,
        None => skipped.push((tag.to_string(), by)),
    };
    let mut couplings = Vec::new();
    if let Some(set) = xml::child(model, "ConstraintSet") {
        for o in xml::objects(set) {
            match coupler(cx, o)? {
                Some(c) => couplings.push(c),
                None => count(o.tag_name().name(), 1),
            }
        }
    }
    for set in ["ForceSet", "ContactGeometrySet", "ProbeSet", "ControllerSet", "ComponentSet"] {
        if let Some((_, list)) = counted.iter().find(|(s, _)| *s == set) {
            for (tag, n) in list {
                count(tag, *n);
            }
        } else if let Some(s) = xml::child(model, set) {
            for o in xml::objects(s) {
                count(o.tag_name().name(), 1);
            }
        }
    }
    let wraps: usize = model
        .descendants()
        .filter(|n| n.has_tag_name("WrapObjectSet"))
        .map(|n| xml::objects(n).count())
        .sum();
    if wraps > 0 {
        skipped.push(("wrap object".into(), wraps));
    }

    spec.compile().map_err(|source| OsimError::Model { path: cx.path.to_string(), source })?;
    Ok(OsimModel { spec, coordinates, version, skipped, notes, couplings })
}

/// An enabled `CoordinateCouplerConstraint` as a coupling; `None` for any other constraint or a
/// disabled one (counted as skipped).
fn coupler(cx: &Ctx, o: Node) -> Result<Option<CouplingSpec>, OsimError> {
    if !o.has_tag_name("CoordinateCouplerConstraint") {
        return Ok(None);
    }
    let disabled = match xml::child(o, "isDisabled").or_else(|| xml::child(o, "isEnforced")) {
        Some(n) if n.has_tag_name("isDisabled") => cx.boolean(n)?,
        Some(n) => !cx.boolean(n)?,
        None => false,
    };
    if disabled {
        return Ok(None);
    }
    let name = o.attribute("name").unwrap_or("coupler").to_string();
    let text_of = |tag: &str| -> Result<String, OsimError> {
        let n = xml::child(o, tag).ok_or_else(|| cx.err(o, &format!("has no <{tag}>")))?;
        Ok(cx.text(n).trim().to_string())
    };
    let independent = text_of("independent_coordinate_names")?;
    if independent.split_whitespace().count() != 1 {
        return Err(cx.err(
            o,
            &format!(
                "names {} independent coordinates ({independent}); OpenSim and exodyn take exactly one",
                independent.split_whitespace().count()
            ),
        ));
    }
    let dependent = text_of("dependent_coordinate_name")?;
    let holder = xml::child(o, "coupled_coordinates_function")
        .ok_or_else(|| cx.err(o, "has no <coupled_coordinates_function>"))?;
    let f = holder.children().find(|c| c.is_element()).ok_or_else(|| {
        cx.err(holder, "is empty (hint: give a function such as <LinearFunction>)")
    })?;
    let function = function::read_function(cx, f)?;
    let scale = match xml::child(o, "scale_factor") {
        Some(n) => cx.number(n)?,
        None => 1.0,
    };
    Ok(Some(CouplingSpec {
        name,
        dependent,
        law: CouplingLaw::Function { independent, function, scale },
    }))
}

/// Lowers the largest principal moment to the sum of the other two when the triangle
/// inequality fails by more than the compiler's tolerance; returns the old and new moment.
fn triangle_repair(inertia: Mat3) -> (Mat3, Option<(f64, f64)>) {
    let eig = nalgebra::SymmetricEigen::new(inertia);
    let mut ev = eig.eigenvalues;
    let (mut imax, mut max) = (0, ev[0]);
    for k in 1..3 {
        if ev[k] > max {
            (imax, max) = (k, ev[k]);
        }
    }
    let others = ev.sum() - max;
    if others >= max * (1.0 - 1e-9) || max <= 0.0 {
        return (inertia, None);
    }
    ev[imax] = others;
    let repaired = eig.eigenvectors * Mat3::from_diagonal(&ev) * eig.eigenvectors.transpose();
    // keep it exactly symmetric
    let sym = (repaired + repaired.transpose()) * 0.5;
    (sym, Some((max, others)))
}

fn read_body<'a, 'i>(cx: &Ctx, b: Node<'a, 'i>, name: String) -> Result<Body<'a, 'i>, OsimError> {
    let mass = match xml::child(b, "mass") {
        Some(n) => cx.number(n)?,
        None => return Err(cx.err(b, "has no <mass>")),
    };
    let com = match xml::child(b, "mass_center") {
        Some(n) => cx.vec3(n)?,
        None => Vec3::zeros(),
    };
    // OpenSim 4: <inertia> Ixx Iyy Izz Ixy Ixz Iyz; OpenSim 3: <inertia_xx> ... <inertia_yz>
    let [ixx, iyy, izz, ixy, ixz, iyz] = if let Some(n) = xml::child(b, "inertia") {
        let v = cx.numbers(n)?;
        match v.as_slice() {
            [a, b2, c, d, e, f] => [*a, *b2, *c, *d, *e, *f],
            [a, b2, c] => [*a, *b2, *c, 0.0, 0.0, 0.0],
            _ => return Err(cx.err(n, "needs 6 numbers: Ixx Iyy Izz Ixy Ixz Iyz [kg m^2]")),
        }
    } else {
        let mut v = [0.0; 6];
        for (slot, tag) in v.iter_mut().zip([
            "inertia_xx",
            "inertia_yy",
            "inertia_zz",
            "inertia_xy",
            "inertia_xz",
            "inertia_yz",
        ]) {
            if let Some(n) = xml::child(b, tag) {
                *slot = cx.number(n)?;
            }
        }
        v
    };
    let inertia = Mat3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
    Ok(Body { node: b, name, mass, com, inertia })
}

#[cfg(test)]
mod tests;
