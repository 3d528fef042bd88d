//! URDF import (ROS `urdf` XML specification).
//!
//! Read: `<link>` with `<inertial>` (`<origin xyz rpy>`, `<mass value>`, `<inertia ixx ixy ixz
//! iyy iyz izz>`); `<joint>` of type revolute, continuous, prismatic, fixed, floating and
//! planar, with `<parent link>`, `<child link>`, `<origin xyz rpy>` and `<axis xyz>` (default
//! x, as the specification says). A joint's child link frame is
//! `parent link frame · origin · motion(q)`, so `parent_to_joint = origin` and
//! `child_to_joint = I`. The root link is welded to the world, as Pinocchio and ROS do (a link
//! named `world` is taken as the world itself). Gravity defaults to (0, 0, −9.81) m/s²
//! (CONVENTIONS.md). Visual, collision, limits, dynamics, mimic, transmission and gazebo
//! elements are ignored, with one note listing what was skipped.

use super::{LoadError, ModelFile};
use crate::{
    FrameKind, FrameSpec, JointKind, JointSpec, Mat3, ModelSpec, Pose, Rot3, SegmentSpec, Vec3,
};
use roxmltree::{Document, Node};
use std::collections::BTreeSet;
use std::path::Path;

/// Gravity of URDF models: z up, as Pinocchio and ROS [m/s²].
pub const URDF_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

struct Ctx<'a> {
    path: &'a Path,
    doc: &'a Document<'a>,
}

impl Ctx<'_> {
    fn err(&self, node: Node, message: String) -> LoadError {
        let pos = self.doc.text_pos_at(node.range().start);
        LoadError::Syntax {
            path: self.path.to_path_buf(),
            line: pos.row as usize,
            column: pos.col as usize,
            message,
        }
    }

    fn floats<const N: usize>(
        &self,
        node: Node,
        attr: &str,
        default: [f64; N],
    ) -> Result<[f64; N], LoadError> {
        let Some(text) = node.attribute(attr) else { return Ok(default) };
        let mut out = [0.0; N];
        let mut n = 0;
        for tok in text.split_whitespace() {
            let v: f64 = tok.parse().map_err(|_| {
                self.err(
                    node,
                    format!(
                        "<{}> attribute {attr}=\"{text}\": `{tok}` is not a number",
                        node.tag_name().name()
                    ),
                )
            })?;
            if n < N {
                out[n] = v;
            }
            n += 1;
        }
        if n != N || out.iter().any(|v| !v.is_finite()) {
            return Err(self.err(
                node,
                format!(
                    "<{}> attribute {attr}=\"{text}\": expected {N} finite numbers",
                    node.tag_name().name()
                ),
            ));
        }
        Ok(out)
    }

    fn float(&self, node: Node, attr: &str) -> Result<f64, LoadError> {
        let text = node.attribute(attr).ok_or_else(|| {
            self.err(node, format!("<{}> needs the attribute {attr}", node.tag_name().name()))
        })?;
        text.trim().parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| {
            self.err(
                node,
                format!(
                    "<{}> attribute {attr}=\"{text}\" is not a finite number",
                    node.tag_name().name()
                ),
            )
        })
    }

    fn origin(&self, parent: Node) -> Result<Pose, LoadError> {
        match child(parent, "origin") {
            None => Ok(Pose::identity()),
            Some(o) => {
                let xyz = self.floats(o, "xyz", [0.0; 3])?;
                let [r, p, y] = self.floats(o, "rpy", [0.0; 3])?;
                Ok(Pose::new(Rot3::from_rpy(r, p, y), Vec3::from(xyz)))
            }
        }
    }
}

fn child<'a, 'i>(node: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
    node.children().find(|c| c.is_element() && c.tag_name().name() == tag)
}

struct Link {
    name: String,
    mass: f64,
    com: Vec3,
    inertia: Mat3,
}

/// Parses a URDF document. `path` is only used in messages.
pub fn parse(text: &str, path: &Path) -> Result<ModelFile, LoadError> {
    let doc = Document::parse(text).map_err(|e| {
        let pos = e.pos();
        LoadError::Syntax {
            path: path.to_path_buf(),
            line: pos.row as usize,
            column: pos.col as usize,
            message: format!("not well-formed XML: {e}"),
        }
    })?;
    let ctx = Ctx { path, doc: &doc };
    let robot = doc.root_element();
    if robot.tag_name().name() != "robot" {
        return Err(ctx.err(
            robot,
            format!("the root element is <{}>, a URDF file has <robot>", robot.tag_name().name()),
        ));
    }
    let mut skipped = BTreeSet::new();
    let mut links = Vec::new();
    let mut joints = Vec::new();
    for n in robot.children().filter(|n| n.is_element()) {
        match n.tag_name().name() {
            "link" => links.push((n, link(&ctx, n, &mut skipped)?)),
            "joint" => joints.push(n),
            other => {
                skipped.insert(format!("<{other}>"));
            }
        }
    }
    let name_of = |n: Node| n.attribute("name").unwrap_or("").to_string();
    let mut spec =
        ModelSpec::new(robot.attribute("name").unwrap_or("urdf"), Vec3::from(URDF_GRAVITY));
    // child link name → (parent link name, joint spec)
    let mut parent_of = std::collections::HashMap::new();
    for j in &joints {
        let jname = name_of(*j);
        if jname.is_empty() {
            return Err(ctx.err(*j, "<joint> needs a name".into()));
        }
        let link_attr = |tag: &str| -> Result<String, LoadError> {
            child(*j, tag)
                .and_then(|c| c.attribute("link"))
                .map(str::to_string)
                .ok_or_else(|| ctx.err(*j, format!("joint `{jname}`: needs <{tag} link=\"...\"/>")))
        };
        let (parent, child_link) = (link_attr("parent")?, link_attr("child")?);
        let axis = match child(*j, "axis") {
            Some(a) => Vec3::from(ctx.floats(a, "xyz", [1.0, 0.0, 0.0])?),
            None => Vec3::x(),
        };
        let origin = ctx.origin(*j)?;
        let jtype = j.attribute("type").unwrap_or("");
        let mut js = JointSpec::new(jname.clone(), JointKind::Fixed).at(origin);
        js.kind = match jtype {
            "revolute" | "continuous" => JointKind::Revolute { axis },
            "prismatic" => JointKind::Prismatic { axis },
            "fixed" => JointKind::Fixed,
            "floating" => JointKind::Free,
            "planar" => {
                // exodyn's planar joint moves in the x–y plane of its frame: turn that frame so
                // its z is the URDF axis (the plane's normal), and back on the child side.
                let align = align_z_to(&axis)
                    .ok_or_else(|| ctx.err(*j, format!("joint `{jname}`: planar axis is zero")))?;
                js.parent_to_joint = origin.compose(&Pose::from_rotation(align));
                js.child_to_joint = Pose::from_rotation(align);
                JointKind::Planar
            }
            other => {
                return Err(ctx.err(
                    *j,
                    format!("joint `{jname}`: unknown URDF joint type `{other}` (hint: revolute, continuous, prismatic, fixed, floating or planar)"),
                ));
            }
        };
        for c in j.children().filter(|c| c.is_element()) {
            let t = c.tag_name().name();
            if !matches!(t, "parent" | "child" | "origin" | "axis") {
                skipped.insert(format!("<joint><{t}>"));
            }
        }
        if parent_of.insert(child_link.clone(), (parent, js)).is_some() {
            return Err(ctx.err(*j, format!("link `{child_link}` is the child of two joints")));
        }
    }
    let mut frames = Vec::new();
    let has_world = links.iter().any(|(_, l)| l.name == "world");
    for (node, l) in links {
        if l.name == "world" {
            continue;
        }
        let (parent, joint) = match parent_of.remove(&l.name) {
            Some((p, j)) => (if has_world && p == "world" { None } else { Some(p) }, j),
            None => (None, JointSpec::new(format!("{}_root", l.name), JointKind::Fixed)),
        };
        if l.name.is_empty() {
            return Err(ctx.err(node, "<link> needs a name".into()));
        }
        if matches!(joint.kind, JointKind::Fixed) && parent.is_some() {
            frames.push(l.name.clone());
        }
        spec.segments.push(SegmentSpec {
            name: l.name,
            parent,
            joint,
            mass: l.mass,
            com: l.com,
            inertia: l.inertia,
        });
    }
    if let Some((child_link, _)) = parent_of.into_iter().next() {
        return Err(LoadError::Syntax {
            path: path.to_path_buf(),
            line: 1,
            column: 1,
            message: format!(
                "a joint names child link `{child_link}`, which has no <link> element"
            ),
        });
    }
    // A link welded to its parent is merged away at compile time; a frame of the same name
    // keeps it addressable (e.g. for `exodyn dyn fk`).
    spec.frames = frames
        .into_iter()
        .map(|n| FrameSpec {
            name: n.clone(),
            segment: n,
            pose: Pose::identity(),
            kind: FrameKind::Other,
        })
        .collect();
    let notes = if skipped.is_empty() {
        Vec::new()
    } else {
        vec![format!(
            "skipped (not used by dynamics): {}",
            skipped.into_iter().collect::<Vec<_>>().join(", ")
        )]
    };
    Ok(ModelFile { spec, notes, couplings: Vec::new() })
}

fn link(ctx: &Ctx, n: Node, skipped: &mut BTreeSet<String>) -> Result<Link, LoadError> {
    let name = n.attribute("name").unwrap_or("").to_string();
    for c in n.children().filter(|c| c.is_element()) {
        let t = c.tag_name().name();
        if t != "inertial" {
            skipped.insert(format!("<link><{t}>"));
        }
    }
    let Some(inertial) = child(n, "inertial") else {
        return Ok(Link { name, mass: 0.0, com: Vec3::zeros(), inertia: Mat3::zeros() });
    };
    let origin = ctx.origin(inertial)?;
    let mass = match child(inertial, "mass") {
        Some(m) => ctx.float(m, "value")?,
        None => 0.0,
    };
    let inertia_local = match child(inertial, "inertia") {
        None => Mat3::zeros(),
        Some(i) => {
            let g = |a: &str| ctx.float(i, a);
            let (xx, xy, xz, yy, yz, zz) =
                (g("ixx")?, g("ixy")?, g("ixz")?, g("iyy")?, g("iyz")?, g("izz")?);
            Mat3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)
        }
    };
    // The inertia is given in the inertial frame (rotated by rpy): I_link = R I Rᵀ.
    let r = origin.rot.m;
    Ok(Link { name, mass, com: origin.trans, inertia: r * inertia_local * r.transpose() })
}

/// A rotation whose z axis is `axis` (normalised); `None` for a zero axis.
fn align_z_to(axis: &Vec3) -> Option<Rot3> {
    let z = axis.try_normalize(1e-12)?;
    let helper = if z.x.abs() < 0.9 { Vec3::x() } else { Vec3::y() };
    let x = helper.cross(&z).normalize().cross(&z) * -1.0;
    let y = z.cross(&x);
    Some(Rot3::from_matrix_unchecked(Mat3::from_columns(&[x, y, z])))
}
