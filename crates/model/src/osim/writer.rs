//! Writer for OpenSim 4 model files (`.osim`, document version 40000): the inverse of
//! [`super::read`] for what that reader keeps.
//!
//! What is written: the ground, every segment as a `<Body>` (mass, mass centre, inertia about
//! the mass centre: `Ixx Iyy Izz Ixy Ixz Iyz` [kg m²]), every joint with its parent and child
//! `PhysicalOffsetFrame`s (translation [m] and body-fixed X–Y–Z orientation [rad], the
//! convention the reader uses), the coordinates (default value and speed, range, clamped,
//! locked), the markers (`MarkerSet`, with OpenSim's `fixed` flag) and the enabled
//! function couplings (`CoordinateCouplerConstraint`). Numbers are printed in Rust's shortest
//! round-trip form, so reading the file back gives the same `f64`s.
//!
//! Joint kinds: `Fixed` → `WeldJoint`; `Revolute` about z → `PinJoint`, `Prismatic` along x →
//! `SliderJoint`; other revolute and prismatic axes, `Universal`, `Planar` and `Custom` →
//! `CustomJoint` with the equivalent `SpatialTransform`. `Spherical` and `Free` (quaternion
//! coordinates) have no OpenSim counterpart with the same coordinates and are refused.
//! Frames that are not markers (contacts, attachment points) are not written; the writer
//! returns a note listing them.

use super::{MotionType, OsimCoordinate};
use crate::{
    AxisFunction, CouplingLaw, CouplingSpec, FrameKind, JointKind, ModelSpec, Pose, Rot3,
    SegmentSpec, Vec3,
};
use std::fmt::Write as _;

/// Why a model cannot be written as `.osim`.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {what} as OpenSim XML: {reason}")]
pub struct WriteError {
    /// The segment, joint, coordinate or frame.
    pub what: String,
    /// Why, and what to do.
    pub reason: String,
}

/// What the writer needs besides the model.
#[derive(Debug, Clone, Copy, Default)]
pub struct WriteOptions<'a> {
    /// Coordinate settings by name (default value, range, locks); a coordinate not listed is
    /// written with default 0, range ±π rad (rotational) or ±10 m (translational), free.
    pub coordinates: &'a [OsimCoordinate],
    /// Couplings written as `CoordinateCouplerConstraint`s (only [`CouplingLaw::Function`]).
    pub couplings: &'a [CouplingSpec],
    /// Markers whose OpenSim `fixed` flag is set (marker placement must not move them).
    pub fixed_markers: &'a [String],
    /// Lines written as an XML comment after the declaration (e.g. provenance).
    pub comment_lines: &'a [String],
}

/// A written model and what was left out.
#[derive(Debug, Clone)]
pub struct Written {
    /// The `.osim` text.
    pub text: String,
    /// Remarks (frames not written, coordinates without settings).
    pub notes: Vec<String>,
}

/// `f64` in shortest round-trip form; errors on NaN and infinities.
fn num(v: f64, what: &str) -> Result<String, WriteError> {
    if !v.is_finite() {
        return Err(WriteError {
            what: what.to_string(),
            reason: format!("the value {v} is not finite (OpenSim cannot read it)"),
        });
    }
    // -0.0 prints as "-0"; OpenSim reads it, but keep the file tidy
    Ok(if v == 0.0 { "0".into() } else { format!("{v:?}") })
}

fn nums(v: &[f64], what: &str) -> Result<String, WriteError> {
    let mut parts = Vec::with_capacity(v.len());
    for x in v {
        parts.push(num(*x, what)?);
    }
    Ok(parts.join(" "))
}

fn vec3(v: Vec3, what: &str) -> Result<String, WriteError> {
    nums(&[v.x, v.y, v.z], what)
}

/// XML-escapes a name or text.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// OpenSim's body-fixed X–Y–Z angles `(a, b, c)` with `R = Rx(a) Ry(b) Rz(c)` [rad].
pub fn xyz_body_fixed_angles(r: &Rot3) -> Vec3 {
    let m = &r.m;
    // R = [[cb cc, -cb sc, sb], [.., .., -sa cb], [.., .., ca cb]]
    let b = m[(0, 2)].clamp(-1.0, 1.0).asin();
    let cb = (m[(0, 0)] * m[(0, 0)] + m[(0, 1)] * m[(0, 1)]).sqrt();
    if cb > 1e-12 {
        let a = (-m[(1, 2)]).atan2(m[(2, 2)]);
        let c = (-m[(0, 1)]).atan2(m[(0, 0)]);
        Vec3::new(a, m[(0, 2)].atan2(cb), c)
    } else {
        // gimbal lock: b = ±π/2, only a ± c is defined; take c = 0
        let a = m[(2, 1)].atan2(m[(1, 1)]);
        Vec3::new(a, b, 0.0)
    }
}

/// A function element as OpenSim writes it (`name="function"` as in OpenSim 4 files).
fn function(f: &AxisFunction, what: &str, indent: &str) -> Result<String, WriteError> {
    let knots = |tag: &str, x: &[f64], y: &[f64]| -> Result<String, WriteError> {
        Ok(format!(
            "{indent}<{tag} name=\"function\">\n{indent}\t<x>{}</x>\n{indent}\t<y>{}</y>\n{indent}</{tag}>\n",
            nums(x, what)?,
            nums(y, what)?
        ))
    };
    Ok(match f {
        AxisFunction::Constant(c) => format!(
            "{indent}<Constant name=\"function\">\n{indent}\t<value>{}</value>\n{indent}</Constant>\n",
            num(*c, what)?
        ),
        AxisFunction::Linear { slope, intercept } => format!(
            "{indent}<LinearFunction name=\"function\">\n{indent}\t<coefficients>{}</coefficients>\n{indent}</LinearFunction>\n",
            nums(&[*slope, *intercept], what)?
        ),
        AxisFunction::SimmSpline(s) => knots("SimmSpline", s.x(), s.y())?,
        AxisFunction::NaturalCubicSpline(s) => knots("NaturalCubicSpline", s.x(), s.y())?,
        AxisFunction::PiecewiseLinear(s) => knots("PiecewiseLinearFunction", s.x(), s.y())?,
        AxisFunction::Multiplier { function: inner, scale } => format!(
            "{indent}<MultiplierFunction name=\"function\">\n{indent}\t<function>\n{}{indent}\t</function>\n{indent}\t<scale>{}</scale>\n{indent}</MultiplierFunction>\n",
            function(inner, what, &format!("{indent}\t\t"))?,
            num(*scale, what)?
        ),
    })
}

/// Two unit vectors completing `a` to an independent (orthonormal) triad.
fn complete(a: Vec3) -> (Vec3, Vec3) {
    let a = a.normalize();
    let helper = if a.x.abs() < 0.9 { Vec3::x() } else { Vec3::y() };
    let b = a.cross(&helper).normalize();
    (b, a.cross(&b))
}

/// One transform axis of a `SpatialTransform`.
struct Axis {
    axis: Vec3,
    coordinate: Option<usize>,
    function: AxisFunction,
}

fn fixed_axis(axis: Vec3) -> Axis {
    Axis { axis, coordinate: None, function: AxisFunction::Constant(0.0) }
}

fn driven(axis: Vec3, k: usize) -> Axis {
    Axis { axis, coordinate: Some(k), function: AxisFunction::identity() }
}

/// The OpenSim joint type, its `SpatialTransform` (custom joints) and coordinate names and
/// motion types.
type JointLayout = (&'static str, Option<[Axis; 6]>, Vec<(String, MotionType)>);

fn layout(s: &SegmentSpec) -> Result<JointLayout, WriteError> {
    use MotionType::{Rotational as R, Translational as T};
    let j = &s.joint;
    let names = |defaults: &[&str],
                 motions: &[MotionType]|
     -> Result<Vec<(String, MotionType)>, WriteError> {
        if !j.coordinates.is_empty() && j.coordinates.len() != defaults.len() {
            return Err(WriteError {
                what: format!("joint `{}`", j.name),
                reason: format!(
                    "{} coordinate names for {} coordinates",
                    j.coordinates.len(),
                    defaults.len()
                ),
            });
        }
        Ok(defaults
            .iter()
            .enumerate()
            .map(|(k, d)| {
                (j.coordinates.get(k).cloned().unwrap_or_else(|| d.to_string()), motions[k])
            })
            .collect())
    };
    let (x, y, z) = (Vec3::x(), Vec3::y(), Vec3::z());
    let zero3 = |a: Vec3, b: Vec3, c: Vec3| [fixed_axis(a), fixed_axis(b), fixed_axis(c)];
    Ok(match &j.kind {
        JointKind::Fixed => ("WeldJoint", None, Vec::new()),
        JointKind::Revolute { axis } => {
            let n = names(&[&j.name], &[R])?;
            let a = axis.normalize();
            if (a - z).norm() < 1e-15 {
                ("PinJoint", None, n)
            } else {
                let (b, c) = complete(a);
                let [t1, t2, t3] = zero3(x, y, z);
                ("CustomJoint", Some([driven(a, 0), fixed_axis(b), fixed_axis(c), t1, t2, t3]), n)
            }
        }
        JointKind::Prismatic { axis } => {
            let n = names(&[&j.name], &[T])?;
            let a = axis.normalize();
            if (a - x).norm() < 1e-15 {
                ("SliderJoint", None, n)
            } else {
                let (b, c) = complete(a);
                let [r1, r2, r3] = zero3(x, y, z);
                ("CustomJoint", Some([r1, r2, r3, driven(a, 0), fixed_axis(b), fixed_axis(c)]), n)
            }
        }
        JointKind::Universal { axis1, axis2 } => {
            let d1 = format!("{}_1", j.name);
            let d2 = format!("{}_2", j.name);
            let n = names(&[&d1, &d2], &[R, R])?;
            let (a1, a2) = (axis1.normalize(), axis2.normalize());
            let third = a1.cross(&a2);
            if third.norm() < 1e-9 {
                return Err(WriteError {
                    what: format!("joint `{}`", j.name),
                    reason: "the universal joint's axes are parallel".into(),
                });
            }
            let [t1, t2, t3] = zero3(x, y, z);
            (
                "CustomJoint",
                Some([driven(a1, 0), driven(a2, 1), fixed_axis(third.normalize()), t1, t2, t3]),
                n,
            )
        }
        JointKind::Planar => {
            let dx = format!("{}_tx", j.name);
            let dy = format!("{}_ty", j.name);
            let dr = format!("{}_rz", j.name);
            let n = names(&[&dx, &dy, &dr], &[T, T, R])?;
            // CustomJoint coordinates are ordered as they first appear (rotation first)
            let n = vec![n[2].clone(), n[0].clone(), n[1].clone()];
            (
                "CustomJoint",
                Some([
                    driven(z, 0),
                    fixed_axis(x),
                    fixed_axis(y),
                    driven(x, 1),
                    driven(y, 2),
                    fixed_axis(z),
                ]),
                n,
            )
        }
        JointKind::Spherical | JointKind::Free => {
            return Err(WriteError {
                what: format!("joint `{}`", j.name),
                reason: format!(
                    "a {} joint has quaternion coordinates, which OpenSim's joints do not have (hint: model it as a CustomJoint with three rotation axes)",
                    j.kind.name()
                ),
            });
        }
        JointKind::Custom(c) => {
            let mut axes = Vec::with_capacity(6);
            for t in c.rotations.iter().chain(&c.translations) {
                axes.push(Axis {
                    axis: t.axis,
                    coordinate: t.coordinate,
                    function: t.function.clone(),
                });
            }
            let n_coords = axes.iter().filter_map(|a| a.coordinate).max().map_or(0, |m| m + 1);
            let count = j.coordinates.len().max(n_coords);
            // OpenSim orders a CustomJoint's coordinates by first appearance: renumber so
            let mut order: Vec<usize> = Vec::new();
            for a in &axes {
                if let Some(k) = a.coordinate
                    && !order.contains(&k)
                {
                    order.push(k);
                }
            }
            if order.len() != count {
                return Err(WriteError {
                    what: format!("joint `{}`", j.name),
                    reason: format!("{count} coordinates but only {} drive an axis", order.len()),
                });
            }
            let name_of = |k: usize| {
                j.coordinates.get(k).cloned().unwrap_or_else(|| format!("{}_{}", j.name, k + 1))
            };
            let mut motions: Vec<Option<MotionType>> = vec![None; count];
            for (i, a) in axes.iter().enumerate() {
                if let Some(k) = a.coordinate {
                    let pure = matches!(a.function, AxisFunction::Linear { slope, .. } if slope == 1.0 || slope == -1.0);
                    if pure {
                        motions[k] = Some(if i < 3 { R } else { T });
                    } else if motions[k].is_none() {
                        motions[k] = Some(MotionType::Coupled);
                    }
                }
            }
            for a in &mut axes {
                a.coordinate = a.coordinate.and_then(|k| order.iter().position(|o| *o == k));
            }
            let n = order
                .iter()
                .map(|&k| (name_of(k), motions[k].unwrap_or(MotionType::Coupled)))
                .collect();
            let mut it = axes.into_iter();
            let six = [(); 6].map(|_| it.next().unwrap_or_else(|| fixed_axis(Vec3::x())));
            ("CustomJoint", Some(six), n)
        }
    })
}

/// A joint offset frame.
fn offset_frame(
    name: &str,
    parent_path: &str,
    pose: &Pose,
    what: &str,
) -> Result<String, WriteError> {
    Ok(format!(
        "\t\t\t\t\t\t<PhysicalOffsetFrame name=\"{}\">\n\t\t\t\t\t\t\t<socket_parent>{}</socket_parent>\n\t\t\t\t\t\t\t<translation>{}</translation>\n\t\t\t\t\t\t\t<orientation>{}</orientation>\n\t\t\t\t\t\t</PhysicalOffsetFrame>\n",
        esc(name),
        esc(parent_path),
        vec3(pose.trans, what)?,
        vec3(xyz_body_fixed_angles(&pose.rot), what)?
    ))
}

fn body_path(parent: Option<&str>) -> String {
    match parent {
        Some(b) => format!("/bodyset/{b}"),
        None => "/ground".into(),
    }
}

/// Writes `spec` as an OpenSim 4 model file.
pub fn write(spec: &ModelSpec, opts: &WriteOptions) -> Result<Written, WriteError> {
    let mut notes = Vec::new();
    let mut s = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n");
    if !opts.comment_lines.is_empty() {
        s.push_str("<!--\n");
        for l in opts.comment_lines {
            // `--` may not appear inside an XML comment
            let _ = writeln!(s, "  {}", l.replace("--", "- -"));
        }
        s.push_str("-->\n");
    }
    let _ = writeln!(s, "<OpenSimDocument Version=\"40000\">");
    let _ = writeln!(s, "\t<Model name=\"{}\">", esc(&spec.name));
    let _ = writeln!(s, "\t\t<gravity>{}</gravity>", vec3(spec.gravity, "gravity")?);
    let _ = writeln!(s, "\t\t<Ground name=\"ground\" />");
    let _ = writeln!(s, "\t\t<BodySet name=\"bodyset\">\n\t\t\t<objects>");
    for seg in &spec.segments {
        let what = format!("segment `{}`", seg.name);
        let i = &seg.inertia;
        let _ = writeln!(
            s,
            "\t\t\t\t<Body name=\"{}\">\n\t\t\t\t\t<mass>{}</mass>\n\t\t\t\t\t<mass_center>{}</mass_center>\n\t\t\t\t\t<inertia>{}</inertia>\n\t\t\t\t</Body>",
            esc(&seg.name),
            num(seg.mass, &what)?,
            vec3(seg.com, &what)?,
            nums(&[i[(0, 0)], i[(1, 1)], i[(2, 2)], i[(0, 1)], i[(0, 2)], i[(1, 2)]], &what)?
        );
    }
    let _ = writeln!(s, "\t\t\t</objects>\n\t\t</BodySet>");
    let _ = writeln!(s, "\t\t<JointSet name=\"jointset\">\n\t\t\t<objects>");
    let mut unlisted = Vec::new();
    for seg in &spec.segments {
        let j = &seg.joint;
        let what = format!("joint `{}`", j.name);
        let (kind, axes, coords) = layout(seg)?;
        let parent_name = seg.parent.as_deref().unwrap_or("ground");
        let pframe = format!("{parent_name}_offset");
        let mut cframe = format!("{}_offset", seg.name);
        if cframe == pframe {
            cframe.push_str("_child");
        }
        let _ = writeln!(s, "\t\t\t\t<{kind} name=\"{}\">", esc(&j.name));
        let _ =
            writeln!(s, "\t\t\t\t\t<socket_parent_frame>{}</socket_parent_frame>", esc(&pframe));
        let _ = writeln!(s, "\t\t\t\t\t<socket_child_frame>{}</socket_child_frame>", esc(&cframe));
        if !coords.is_empty() {
            let _ = writeln!(s, "\t\t\t\t\t<coordinates>");
            for (name, motion) in &coords {
                let c = opts.coordinates.iter().find(|c| &c.name == name);
                if c.is_none() {
                    unlisted.push(name.clone());
                }
                let wide =
                    if *motion == MotionType::Translational { 10.0 } else { std::f64::consts::PI };
                let (dv, ds, range, clamped, locked) = match c {
                    Some(c) => {
                        let r = [
                            if c.range[0].is_finite() { c.range[0] } else { -wide.max(1e3) },
                            if c.range[1].is_finite() { c.range[1] } else { wide.max(1e3) },
                        ];
                        (c.default_value, c.default_speed, r, c.clamped, c.locked)
                    }
                    None => (0.0, 0.0, [-wide, wide], false, false),
                };
                let cw = format!("coordinate `{name}`");
                // an OpenSim 3 motion type that differs from the one the transform implies
                // (e.g. Rajagopal's knee_angle_r_beta) is kept as OpenSim 3 wrote it
                let stated = match c {
                    Some(c) if c.motion != *motion => {
                        notes.push(format!(
                            "{cw}: motion type {} kept as an OpenSim 3 <motion_type> (its transform alone makes it {})",
                            c.motion.name(),
                            motion.name()
                        ));
                        format!("\t\t\t\t\t\t\t<motion_type>{}</motion_type>\n", c.motion.name())
                    }
                    _ => String::new(),
                };
                let _ = writeln!(
                    s,
                    "\t\t\t\t\t\t<Coordinate name=\"{}\">\n{stated}\t\t\t\t\t\t\t<default_value>{}</default_value>\n\t\t\t\t\t\t\t<default_speed_value>{}</default_speed_value>\n\t\t\t\t\t\t\t<range>{}</range>\n\t\t\t\t\t\t\t<clamped>{clamped}</clamped>\n\t\t\t\t\t\t\t<locked>{locked}</locked>\n\t\t\t\t\t\t</Coordinate>",
                    esc(name),
                    num(dv, &cw)?,
                    num(ds, &cw)?,
                    nums(&range, &cw)?
                );
            }
            let _ = writeln!(s, "\t\t\t\t\t</coordinates>");
        }
        let _ = writeln!(s, "\t\t\t\t\t<frames>");
        s.push_str(&offset_frame(
            &pframe,
            &body_path(seg.parent.as_deref()),
            &j.parent_to_joint,
            &what,
        )?);
        s.push_str(&offset_frame(&cframe, &body_path(Some(&seg.name)), &j.child_to_joint, &what)?);
        let _ = writeln!(s, "\t\t\t\t\t</frames>");
        if let Some(axes) = axes {
            let _ = writeln!(s, "\t\t\t\t\t<SpatialTransform>");
            let tags = [
                "rotation1",
                "rotation2",
                "rotation3",
                "translation1",
                "translation2",
                "translation3",
            ];
            for (a, tag) in axes.iter().zip(tags) {
                let _ = writeln!(s, "\t\t\t\t\t\t<TransformAxis name=\"{tag}\">");
                let cname = a.coordinate.and_then(|k| coords.get(k)).map(|(n, _)| esc(n));
                match cname {
                    Some(n) => {
                        let _ = writeln!(s, "\t\t\t\t\t\t\t<coordinates>{n}</coordinates>");
                    }
                    None => {
                        let _ = writeln!(s, "\t\t\t\t\t\t\t<coordinates></coordinates>");
                    }
                }
                let _ = writeln!(s, "\t\t\t\t\t\t\t<axis>{}</axis>", vec3(a.axis, &what)?);
                s.push_str(&function(&a.function, &what, "\t\t\t\t\t\t\t")?);
                let _ = writeln!(s, "\t\t\t\t\t\t</TransformAxis>");
            }
            let _ = writeln!(s, "\t\t\t\t\t</SpatialTransform>");
        }
        let _ = writeln!(s, "\t\t\t\t</{kind}>");
    }
    let _ = writeln!(s, "\t\t\t</objects>\n\t\t</JointSet>");
    let couplers: Vec<&CouplingSpec> =
        opts.couplings.iter().filter(|c| matches!(c.law, CouplingLaw::Function { .. })).collect();
    if opts.couplings.len() > couplers.len() {
        notes.push(format!(
            "{} linear coupling(s) not written (OpenSim's CoordinateCouplerConstraint takes one independent coordinate)",
            opts.couplings.len() - couplers.len()
        ));
    }
    if !couplers.is_empty() {
        let _ = writeln!(s, "\t\t<ConstraintSet name=\"constraintset\">\n\t\t\t<objects>");
        for c in couplers {
            if let CouplingLaw::Function { independent, function: f, scale } = &c.law {
                let what = format!("coupling `{}`", c.name);
                let _ =
                    writeln!(s, "\t\t\t\t<CoordinateCouplerConstraint name=\"{}\">", esc(&c.name));
                let _ = writeln!(s, "\t\t\t\t\t<isEnforced>true</isEnforced>");
                let _ = writeln!(s, "\t\t\t\t\t<coupled_coordinates_function>");
                s.push_str(&function(f, &what, "\t\t\t\t\t\t")?);
                let _ = writeln!(s, "\t\t\t\t\t</coupled_coordinates_function>");
                let _ = writeln!(
                    s,
                    "\t\t\t\t\t<independent_coordinate_names>{}</independent_coordinate_names>",
                    esc(independent)
                );
                let _ = writeln!(
                    s,
                    "\t\t\t\t\t<dependent_coordinate_name>{}</dependent_coordinate_name>",
                    esc(&c.dependent)
                );
                let _ =
                    writeln!(s, "\t\t\t\t\t<scale_factor>{}</scale_factor>", num(*scale, &what)?);
                let _ = writeln!(s, "\t\t\t\t</CoordinateCouplerConstraint>");
            }
        }
        let _ = writeln!(s, "\t\t\t</objects>\n\t\t</ConstraintSet>");
    }
    let _ = writeln!(s, "\t\t<MarkerSet name=\"markerset\">\n\t\t\t<objects>");
    let mut other = Vec::new();
    for f in &spec.frames {
        if f.kind != FrameKind::Marker {
            other.push(f.name.clone());
            continue;
        }
        let what = format!("marker `{}`", f.name);
        if f.pose.rot.m != Rot3::identity().m {
            notes.push(format!(
                "{what}: its orientation is not written (OpenSim markers are points)"
            ));
        }
        let _ = writeln!(
            s,
            "\t\t\t\t<Marker name=\"{}\">\n\t\t\t\t\t<socket_parent_frame>/bodyset/{}</socket_parent_frame>\n\t\t\t\t\t<location>{}</location>\n\t\t\t\t\t<fixed>{}</fixed>\n\t\t\t\t</Marker>",
            esc(&f.name),
            esc(&f.segment),
            vec3(f.pose.trans, &what)?,
            opts.fixed_markers.contains(&f.name)
        );
    }
    let _ = writeln!(s, "\t\t\t</objects>\n\t\t</MarkerSet>");
    let _ = writeln!(s, "\t</Model>\n</OpenSimDocument>");
    if !other.is_empty() {
        notes.push(format!(
            "{} frame(s) that are not markers were not written: {}",
            other.len(),
            other.join(", ")
        ));
    }
    if !unlisted.is_empty() {
        notes.push(format!(
            "coordinates without OpenSim settings (written with default 0 and a wide range): {}",
            unlisted.join(", ")
        ));
    }
    Ok(Written { text: s, notes })
}
