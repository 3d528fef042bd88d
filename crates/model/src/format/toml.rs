//! exodyn's TOML model format (`docs/model-format.md`).
//!
//! A file holds `name`, `gravity`, an array of `[[segment]]` tables (each with its `joint`),
//! an array of `[[frame]]` tables, and optionally a `[dh]` Denavit–Hartenberg chain
//! ([`super::dh`]). Lengths in m, masses in kg, inertias in kg m² about the centre of mass in
//! the segment frame, angles in rad.

use super::{LoadError, ModelFile, dh, line_col};
use crate::{
    AxisFunction, CouplingLaw, CouplingSpec, CustomJoint, FrameKind, FrameSpec, JointKind,
    JointSpec, Mat3, ModelSpec, NaturalCubicSpline, Pose, Rot3, SegmentSpec, TransformAxis, Vec3,
};
use serde::Deserialize;
use std::path::Path;
use toml::Spanned;

/// Default gravity of exodyn's own models: OpenSim's y-up convention (CONVENTIONS.md).
pub const DEFAULT_GRAVITY: [f64; 3] = [0.0, -9.80665, 0.0];

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileToml {
    name: Option<String>,
    gravity: Option<[f64; 3]>,
    #[serde(default)]
    segment: Vec<SegmentToml>,
    #[serde(default)]
    frame: Vec<FrameToml>,
    dh: Option<dh::DhToml>,
    #[serde(default)]
    constraint_set: Vec<super::constraint_toml::ConstraintSetToml>,
    #[serde(default)]
    coupling: Vec<CouplingToml>,
}

/// `[[coupling]]`: either linear (`coordinates` + `coefficients` [+ `constant`]:
/// `Σ a_k q_k = c`) or a function (`independent` + `function` [+ `scale`]:
/// `q_dep = scale · f(q_ind)`).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CouplingToml {
    name: Spanned<String>,
    dependent: String,
    #[serde(default)]
    coordinates: Vec<String>,
    #[serde(default)]
    coefficients: Vec<f64>,
    #[serde(default)]
    constant: f64,
    independent: Option<String>,
    function: Option<FunctionToml>,
    scale: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SegmentToml {
    name: Spanned<String>,
    parent: Option<String>,
    mass: f64,
    #[serde(default)]
    com: [f64; 3],
    #[serde(default)]
    inertia: Vec<f64>,
    joint: JointToml,
}

/// A pose written as translation `xyz` [m] and URDF roll–pitch–yaw `rpy` [rad]
/// (`R = Rz(yaw) Ry(pitch) Rx(roll)`).
#[derive(Deserialize, Default, Clone, Copy)]
#[serde(deny_unknown_fields)]
pub(crate) struct OriginToml {
    #[serde(default)]
    pub(crate) xyz: [f64; 3],
    #[serde(default)]
    pub(crate) rpy: [f64; 3],
}

impl OriginToml {
    pub(crate) fn pose(&self) -> Pose {
        let [r, p, y] = self.rpy;
        Pose::new(Rot3::from_rpy(r, p, y), Vec3::from(self.xyz))
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JointToml {
    name: Spanned<String>,
    #[serde(rename = "type")]
    kind: Spanned<String>,
    axis: Option<[f64; 3]>,
    axis2: Option<[f64; 3]>,
    #[serde(default)]
    origin: OriginToml,
    #[serde(default)]
    child_origin: OriginToml,
    #[serde(default)]
    coordinates: Vec<String>,
    #[serde(default)]
    rotation: Vec<AxisToml>,
    #[serde(default)]
    translation: Vec<AxisToml>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AxisToml {
    axis: [f64; 3],
    coordinate: Option<String>,
    function: Option<FunctionToml>,
}

/// A function of one coordinate driving a custom-joint axis.
#[derive(Deserialize, Clone)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
enum FunctionToml {
    Constant { value: f64 },
    Linear { slope: f64, intercept: f64 },
    Spline { x: Vec<f64>, y: Vec<f64> },
    SimmSpline { x: Vec<f64>, y: Vec<f64> },
    PiecewiseLinear { x: Vec<f64>, y: Vec<f64> },
    Multiplier { scale: f64, function: Box<FunctionToml> },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FrameToml {
    name: Spanned<String>,
    segment: String,
    #[serde(default)]
    position: [f64; 3],
    #[serde(default)]
    rpy: [f64; 3],
    #[serde(default)]
    kind: Option<String>,
}

/// Context for semantic errors: the file and its text, to turn spans into lines.
pub(crate) struct Ctx<'a> {
    pub(crate) path: &'a Path,
    pub(crate) text: &'a str,
}

impl Ctx<'_> {
    pub(crate) fn err(&self, span: std::ops::Range<usize>, message: String) -> LoadError {
        let (line, column) = line_col(self.text, span.start);
        LoadError::Syntax { path: self.path.to_path_buf(), line, column, message }
    }
}

/// Parses exodyn's TOML model format. `path` is only used in messages.
pub fn parse(text: &str, path: &Path) -> Result<ModelFile, LoadError> {
    let ctx = Ctx { path, text };
    let file: FileToml = ::toml::from_str(text).map_err(|e| {
        let span = e.span().unwrap_or(0..0);
        ctx.err(span, e.message().to_string())
    })?;
    let gravity = Vec3::from(file.gravity.unwrap_or(DEFAULT_GRAVITY));
    let name = file.name.unwrap_or_else(|| {
        path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default()
    });
    let mut spec = ModelSpec::new(name, gravity);
    if let Some(chain) = &file.dh {
        dh::append_chain(&mut spec, chain, &ctx)?;
    }
    for s in &file.segment {
        spec.segments.push(segment(s, &ctx)?);
    }
    for f in &file.frame {
        spec.frames.push(frame(f, &ctx)?);
    }
    for c in &file.constraint_set {
        spec.constraint_sets.push(super::constraint_toml::constraint_set(c, &ctx)?);
    }
    let couplings = file.coupling.iter().map(|c| coupling(c, &ctx)).collect::<Result<_, _>>()?;
    Ok(ModelFile { spec, notes: Vec::new(), couplings })
}

/// An inertia tensor from 3 principal moments `[Ixx, Iyy, Izz]` or 6 components
/// `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]` (empty: a point mass).
pub(crate) fn inertia_matrix(v: &[f64]) -> Option<Mat3> {
    match *v {
        [] => Some(Mat3::zeros()),
        [xx, yy, zz] => Some(Mat3::from_diagonal(&Vec3::new(xx, yy, zz))),
        [xx, yy, zz, xy, xz, yz] => Some(Mat3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)),
        _ => None,
    }
}

fn segment(s: &SegmentToml, ctx: &Ctx) -> Result<SegmentSpec, LoadError> {
    let inertia = inertia_matrix(&s.inertia).ok_or_else(|| {
        ctx.err(
            s.name.span(),
            format!(
                "segment `{}`: inertia has {} values (hint: give [Ixx, Iyy, Izz] or [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] in kg m² about the centre of mass)",
                s.name.get_ref(),
                s.inertia.len()
            ),
        )
    })?;
    Ok(SegmentSpec {
        name: s.name.get_ref().clone(),
        parent: s.parent.clone().filter(|p| !p.is_empty()),
        joint: joint(&s.joint, ctx)?,
        mass: s.mass,
        com: Vec3::from(s.com),
        inertia,
    })
}

fn joint(j: &JointToml, ctx: &Ctx) -> Result<JointSpec, LoadError> {
    let jname = j.name.get_ref();
    let need_axis = |a: Option<[f64; 3]>, key: &str| {
        a.map(Vec3::from).ok_or_else(|| {
            ctx.err(
                j.kind.span(),
                format!("joint `{jname}`: a {} joint needs `{key} = [x, y, z]`", j.kind.get_ref()),
            )
        })
    };
    let kind = match j.kind.get_ref().as_str() {
        "revolute" | "continuous" | "pin" => {
            JointKind::Revolute { axis: need_axis(j.axis, "axis")? }
        }
        "prismatic" | "slider" => JointKind::Prismatic { axis: need_axis(j.axis, "axis")? },
        "universal" => JointKind::Universal {
            axis1: need_axis(j.axis, "axis")?,
            axis2: need_axis(j.axis2, "axis2")?,
        },
        "spherical" | "ball" => JointKind::Spherical,
        "planar" => JointKind::Planar,
        "free" | "floating" => JointKind::Free,
        "fixed" | "weld" => JointKind::Fixed,
        "custom" => JointKind::Custom(custom(j, ctx)?),
        other => {
            return Err(ctx.err(
                j.kind.span(),
                format!(
                    "joint `{jname}`: unknown joint type `{other}` (hint: revolute, continuous, prismatic, universal, spherical, planar, free, fixed or custom)"
                ),
            ));
        }
    };
    Ok(JointSpec {
        name: jname.clone(),
        kind,
        parent_to_joint: j.origin.pose(),
        child_to_joint: j.child_origin.pose(),
        coordinates: j.coordinates.clone(),
    })
}

fn custom(j: &JointToml, ctx: &Ctx) -> Result<CustomJoint, LoadError> {
    let jname = j.name.get_ref();
    if j.rotation.len() > 3 || j.translation.len() > 3 {
        return Err(ctx.err(
            j.name.span(),
            format!(
                "joint `{jname}`: a custom joint has at most 3 rotation and 3 translation axes"
            ),
        ));
    }
    if j.coordinates.is_empty() {
        return Err(ctx.err(
            j.name.span(),
            format!(
                "joint `{jname}`: a custom joint needs `coordinates = [...]` naming its coordinates"
            ),
        ));
    }
    let axis = |a: Option<&AxisToml>, default: Vec3| -> Result<TransformAxis, LoadError> {
        let Some(a) = a else { return Ok(TransformAxis::fixed(default)) };
        let coordinate = match &a.coordinate {
            None => None,
            Some(c) => Some(j.coordinates.iter().position(|n| n == c).ok_or_else(|| {
                ctx.err(
                    j.name.span(),
                    format!(
                        "joint `{jname}`: axis coordinate `{c}` is not one of its coordinates {:?}",
                        j.coordinates
                    ),
                )
            })?),
        };
        let function = match (&a.function, coordinate) {
            (Some(f), _) => {
                function(f).map_err(|m| ctx.err(j.name.span(), format!("joint `{jname}`: {m}")))?
            }
            (None, Some(_)) => AxisFunction::identity(),
            (None, None) => AxisFunction::Constant(0.0),
        };
        Ok(TransformAxis { axis: Vec3::from(a.axis), coordinate, function })
    };
    let units = [Vec3::x(), Vec3::y(), Vec3::z()];
    let r = |k: usize| axis(j.rotation.get(k), units[k]);
    let t = |k: usize| axis(j.translation.get(k), units[k]);
    Ok(CustomJoint { rotations: [r(0)?, r(1)?, r(2)?], translations: [t(0)?, t(1)?, t(2)?] })
}

fn coupling(c: &CouplingToml, ctx: &Ctx) -> Result<CouplingSpec, LoadError> {
    let name = c.name.get_ref().clone();
    let err = |m: String| ctx.err(c.name.span(), format!("coupling `{name}`: {m}"));
    let law = match (&c.independent, &c.function) {
        (Some(independent), Some(f)) => {
            if !c.coordinates.is_empty() || !c.coefficients.is_empty() {
                return Err(err("give either `coordinates` + `coefficients` (linear) or `independent` + `function`, not both".into()));
            }
            CouplingLaw::Function {
                independent: independent.clone(),
                function: function(f).map_err(err)?,
                scale: c.scale.unwrap_or(1.0),
            }
        }
        (None, None) => {
            if c.coordinates.len() != c.coefficients.len() || c.coordinates.len() < 2 {
                return Err(err(format!(
                    "a linear coupling needs as many `coefficients` as `coordinates` (at least 2); found {} and {}",
                    c.coordinates.len(),
                    c.coefficients.len()
                )));
            }
            if c.scale.is_some() {
                return Err(err("`scale` belongs to a function coupling".into()));
            }
            CouplingLaw::Linear {
                terms: c.coordinates.iter().cloned().zip(c.coefficients.iter().copied()).collect(),
                constant: c.constant,
            }
        }
        _ => return Err(err("a function coupling needs both `independent` and `function`".into())),
    };
    Ok(CouplingSpec { name, dependent: c.dependent.clone(), law })
}

fn function(f: &FunctionToml) -> Result<AxisFunction, String> {
    Ok(match f {
        FunctionToml::Constant { value } => AxisFunction::Constant(*value),
        FunctionToml::Linear { slope, intercept } => {
            AxisFunction::Linear { slope: *slope, intercept: *intercept }
        }
        FunctionToml::Spline { x, y } => AxisFunction::NaturalCubicSpline(
            NaturalCubicSpline::new(x.clone(), y.clone()).map_err(|e| e.to_string())?,
        ),
        FunctionToml::SimmSpline { x, y } => AxisFunction::SimmSpline(
            crate::SimmSpline::new(x.clone(), y.clone()).map_err(|e| e.to_string())?,
        ),
        FunctionToml::PiecewiseLinear { x, y } => AxisFunction::PiecewiseLinear(
            crate::PiecewiseLinear::new(x.clone(), y.clone()).map_err(|e| e.to_string())?,
        ),
        FunctionToml::Multiplier { scale, function: inner } => {
            AxisFunction::Multiplier { function: Box::new(function(inner)?), scale: *scale }
        }
    })
}

fn frame(f: &FrameToml, ctx: &Ctx) -> Result<FrameSpec, LoadError> {
    let kind = match f.kind.as_deref().unwrap_or("other") {
        "marker" => FrameKind::Marker,
        "contact" => FrameKind::Contact,
        "attachment" => FrameKind::Attachment,
        "other" => FrameKind::Other,
        k => {
            return Err(ctx.err(
                f.name.span(),
                format!(
                    "frame `{}`: unknown kind `{k}` (hint: marker, contact, attachment or other)",
                    f.name.get_ref()
                ),
            ));
        }
    };
    let [r, p, y] = f.rpy;
    Ok(FrameSpec {
        name: f.name.get_ref().clone(),
        segment: f.segment.clone(),
        pose: Pose::new(Rot3::from_rpy(r, p, y), Vec3::from(f.position)),
        kind,
    })
}

/// Writes a spec as exodyn TOML (the inverse of [`parse`] for every joint kind).
pub fn write(spec: &ModelSpec) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let v3 = |v: &Vec3| format!("[{:?}, {:?}, {:?}]", v.x, v.y, v.z);
    let origin = |p: &Pose| {
        let (r, pi, y) = rpy_of(&p.rot);
        format!("{{ xyz = {}, rpy = [{r:?}, {pi:?}, {y:?}] }}", v3(&p.trans))
    };
    let _ = writeln!(s, "name = {:?}", spec.name);
    let _ = writeln!(s, "gravity = {}", v3(&spec.gravity));
    for seg in &spec.segments {
        let i = &seg.inertia;
        let _ = writeln!(s, "\n[[segment]]\nname = {:?}", seg.name);
        if let Some(p) = &seg.parent {
            let _ = writeln!(s, "parent = {p:?}");
        }
        let _ = writeln!(s, "mass = {:?}\ncom = {}", seg.mass, v3(&seg.com));
        let _ = writeln!(
            s,
            "inertia = [{:?}, {:?}, {:?}, {:?}, {:?}, {:?}]",
            i[(0, 0)],
            i[(1, 1)],
            i[(2, 2)],
            i[(0, 1)],
            i[(0, 2)],
            i[(1, 2)]
        );
        let j = &seg.joint;
        let _ = writeln!(s, "[segment.joint]\nname = {:?}\ntype = {:?}", j.name, j.kind.name());
        match &j.kind {
            JointKind::Revolute { axis } | JointKind::Prismatic { axis } => {
                let _ = writeln!(s, "axis = {}", v3(axis));
            }
            JointKind::Universal { axis1, axis2 } => {
                let _ = writeln!(s, "axis = {}\naxis2 = {}", v3(axis1), v3(axis2));
            }
            _ => {}
        }
        let _ = writeln!(s, "origin = {}", origin(&j.parent_to_joint));
        let _ = writeln!(s, "child_origin = {}", origin(&j.child_to_joint));
        if !j.coordinates.is_empty() {
            let _ = writeln!(s, "coordinates = {:?}", j.coordinates);
        }
        if let JointKind::Custom(c) = &j.kind {
            for (table, axes) in [("rotation", &c.rotations), ("translation", &c.translations)] {
                for a in axes.iter() {
                    let _ = writeln!(s, "[[segment.joint.{table}]]\naxis = {}", v3(&a.axis));
                    if let Some(n) = a.coordinate.and_then(|k| j.coordinates.get(k)) {
                        let _ = writeln!(s, "coordinate = {n:?}");
                    }
                    let _ = writeln!(s, "function = {}", function_toml(&a.function));
                }
            }
        }
    }
    for f in &spec.frames {
        let (r, p, y) = rpy_of(&f.pose.rot);
        let kind = match f.kind {
            FrameKind::Marker => "marker",
            FrameKind::Contact => "contact",
            FrameKind::Attachment => "attachment",
            FrameKind::Other => "other",
        };
        let _ = writeln!(
            s,
            "\n[[frame]]\nname = {:?}\nsegment = {:?}\nposition = {}\nrpy = [{r:?}, {p:?}, {y:?}]\nkind = {kind:?}",
            f.name,
            f.segment,
            v3(&f.pose.trans)
        );
    }
    s
}

fn function_toml(f: &AxisFunction) -> String {
    match f {
        AxisFunction::Constant(c) => format!("{{ type = \"constant\", value = {c:?} }}"),
        AxisFunction::Linear { slope, intercept } => {
            format!("{{ type = \"linear\", slope = {slope:?}, intercept = {intercept:?} }}")
        }
        AxisFunction::NaturalCubicSpline(sp) => {
            format!("{{ type = \"spline\", x = {:?}, y = {:?} }}", sp.x(), sp.y())
        }
        AxisFunction::SimmSpline(sp) => {
            format!("{{ type = \"simm_spline\", x = {:?}, y = {:?} }}", sp.x(), sp.y())
        }
        AxisFunction::PiecewiseLinear(sp) => {
            format!("{{ type = \"piecewise_linear\", x = {:?}, y = {:?} }}", sp.x(), sp.y())
        }
        AxisFunction::Multiplier { function, scale } => format!(
            "{{ type = \"multiplier\", scale = {scale:?}, function = {} }}",
            function_toml(function)
        ),
    }
}

/// URDF roll, pitch, yaw of a rotation (`R = Rz(yaw) Ry(pitch) Rx(roll)`), pitch in [−π/2, π/2].
pub(crate) fn rpy_of(r: &Rot3) -> (f64, f64, f64) {
    let m = &r.m;
    let pitch = (-m[(2, 0)]).clamp(-1.0, 1.0).asin();
    if m[(2, 0)].abs() < 1.0 - 1e-12 {
        (m[(2, 1)].atan2(m[(2, 2)]), pitch, m[(1, 0)].atan2(m[(0, 0)]))
    } else {
        // Gimbal lock: only roll − yaw (or roll + yaw) is defined; put it all in roll.
        ((-m[(1, 2)]).atan2(m[(1, 1)]), pitch, 0.0)
    }
}
