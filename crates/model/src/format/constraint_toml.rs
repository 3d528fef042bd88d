//! `[[constraint_set]]` tables of exodyn's TOML model format: named sets of holonomic
//! constraints ([`crate::ConstraintSetSpec`]).
//!
//! ```toml
//! [[constraint_set]]
//! name = "single_support_r"
//! [[constraint_set.constraint]]
//! type = "foot"            # point, orientation, foot, coupling, loop
//! segment = "foot_r"
//! heel = "heel_r"          # a frame name, or { segment = "foot_r", point = [0, 0, 0] }
//! toe = "toe_r"
//! contact = "flat"         # flat, heel, toe
//! ```

use super::LoadError;
use super::toml::Ctx;
use crate::constraint_spec::parse_axes;
use crate::{ConstraintSetSpec, ConstraintSpec, FootContact, PointSpec, Vec3};
use serde::Deserialize;
use toml::Spanned;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ConstraintSetToml {
    name: Spanned<String>,
    #[serde(default)]
    constraint: Vec<ConstraintToml>,
}

#[derive(Deserialize, Clone)]
#[serde(untagged)]
enum PointToml {
    Frame(String),
    OnSegment { segment: String, point: [f64; 3] },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ConstraintToml {
    #[serde(rename = "type")]
    kind: Spanned<String>,
    segment: Option<String>,
    point: Option<PointToml>,
    axes: Option<Vec<String>>,
    anchor: Option<[f64; 3]>,
    angle_z: Option<f64>,
    heel: Option<PointToml>,
    toe: Option<PointToml>,
    contact: Option<String>,
    qi: Option<String>,
    qj: Option<String>,
    a: Option<PointOrNumber>,
    b: Option<PointOrNumber>,
    c: Option<f64>,
}

#[derive(Deserialize, Clone)]
#[serde(untagged)]
enum PointOrNumber {
    Number(f64),
    Point(PointToml),
}

fn point(p: &PointToml) -> PointSpec {
    match p {
        PointToml::Frame(f) => PointSpec::Frame(f.clone()),
        PointToml::OnSegment { segment, point } => {
            PointSpec::OnSegment { segment: segment.clone(), point: Vec3::from(*point) }
        }
    }
}

pub(crate) fn constraint_set(
    s: &ConstraintSetToml,
    ctx: &Ctx,
) -> Result<ConstraintSetSpec, LoadError> {
    let set = s.name.get_ref();
    let mut out = ConstraintSetSpec::new(set.clone());
    for c in &s.constraint {
        let kind = c.kind.get_ref().as_str();
        let err = |m: String| {
            ctx.err(c.kind.span(), format!("constraint set `{set}`, `{kind}` constraint: {m}"))
        };
        let need = |field: &str| err(format!("missing field `{field}`"));
        let axes = |default: [bool; 3]| -> Result<[bool; 3], LoadError> {
            match &c.axes {
                Some(names) => parse_axes(names).map_err(err),
                None => Ok(default),
            }
        };
        let spec = match kind {
            "point" => ConstraintSpec::Point {
                point: point(c.point.as_ref().ok_or_else(|| need("point"))?),
                axes: axes([true, true, true])?,
                anchor: c.anchor.map(Vec3::from),
            },
            "orientation" => ConstraintSpec::Orientation {
                segment: c.segment.clone().ok_or_else(|| need("segment"))?,
                axes: axes([true, true, true])?,
                angle_z: c.angle_z,
            },
            "foot" => ConstraintSpec::Foot {
                segment: c.segment.clone().ok_or_else(|| need("segment"))?,
                heel: point(c.heel.as_ref().ok_or_else(|| need("heel"))?),
                toe: point(c.toe.as_ref().ok_or_else(|| need("toe"))?),
                contact: match c.contact.as_deref().ok_or_else(|| need("contact"))? {
                    "flat" => FootContact::Flat,
                    "heel" => FootContact::Heel,
                    "toe" => FootContact::Toe,
                    o => {
                        return Err(err(format!(
                            "unknown contact `{o}` (hint: flat, heel or toe)"
                        )));
                    }
                },
            },
            "coupling" => {
                let num = |x: &Option<PointOrNumber>, f: &str, d: f64| match x {
                    None => Ok(d),
                    Some(PointOrNumber::Number(v)) => Ok(*v),
                    Some(PointOrNumber::Point(_)) => Err(err(format!("`{f}` must be a number"))),
                };
                ConstraintSpec::Coupling {
                    qi: c.qi.clone().ok_or_else(|| need("qi"))?,
                    qj: c.qj.clone().ok_or_else(|| need("qj"))?,
                    a: num(&c.a, "a", 1.0)?,
                    b: num(&c.b, "b", 1.0)?,
                    c: c.c.unwrap_or(0.0),
                }
            }
            "loop" => {
                let pt = |x: &Option<PointOrNumber>, f: &str| match x {
                    Some(PointOrNumber::Point(p)) => Ok(point(p)),
                    _ => Err(err(format!("`{f}` must be a frame name or {{ segment, point }}"))),
                };
                ConstraintSpec::Loop {
                    a: pt(&c.a, "a")?,
                    b: pt(&c.b, "b")?,
                    axes: axes([true, true, true])?,
                }
            }
            o => {
                return Err(err(format!(
                    "unknown constraint type `{o}` (hint: point, orientation, foot, coupling or loop)"
                )));
            }
        };
        out.constraints.push(spec);
    }
    Ok(out)
}
