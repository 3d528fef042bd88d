//! The mechanism file (TOML; docs/linkage-format.md): an editable, named [`MechanismSpec`],
//! checked and compiled to an indexed [`Mechanism`] by [`MechanismSpec::build`].

use std::collections::BTreeMap;
use std::path::Path;

use crate::error::LinkageError;
use crate::mechanism::{
    AngleOutput, Branch, Driver, GROUND, Joint, JointKind, Link, Mechanism, NamedPoint, PointLoad,
    SolverChoice,
};
use crate::vec2::Vec2;

/// Largest mechanism file read [bytes] (a mechanism of a few hundred links fits in far less).
pub const MAX_FILE_BYTES: u64 = 4 << 20;

/// A mechanism as written in the file. All lengths in metres, world frame, at the reference
/// (assembly) pose.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MechanismSpec {
    /// Name.
    pub name: String,
    /// Gravity [m/s²]; default (0, −9.80665).
    #[serde(default = "default_gravity")]
    pub gravity: [f64; 2],
    /// Position solver: "dyads" (default) or "newton".
    #[serde(default)]
    pub solver: SolverChoice,
    /// Named points at the reference pose [m]; order is the output order.
    pub points: Vec<PointSpec>,
    /// Moving links.
    #[serde(rename = "link")]
    pub links: Vec<LinkSpec>,
    /// Joints.
    #[serde(rename = "joint")]
    pub joints: Vec<JointSpec>,
    /// The driver.
    pub driver: DriverSpec,
    /// External loads.
    #[serde(rename = "load", default)]
    pub loads: Vec<LoadSpec>,
    /// Named joint angles for the outputs.
    #[serde(rename = "angle", default)]
    pub angles: Vec<AngleSpec>,
    /// Branch overrides of dyads, by middle joint.
    #[serde(rename = "dyad", default)]
    pub dyads: Vec<DyadSpec>,
    /// Link lengths [m] by `l_<P><Q>` (or `l_<P>_<Q>`): the distance between points P and Q of
    /// one link; the pose is assembled from them ([`crate::lengths::assemble`]).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub lengths: BTreeMap<String, f64>,
}

fn default_gravity() -> [f64; 2] {
    [0.0, -9.80665]
}

/// A named point: `{ name = "A", at = [x, y] }` [m].
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointSpec {
    /// Name.
    pub name: String,
    /// World position at the reference pose [m].
    pub at: [f64; 2],
}

/// A moving link.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkSpec {
    /// Name (not "ground").
    pub name: String,
    /// Names of the points it carries (at least two, or one with a prismatic joint).
    pub points: Vec<String>,
    /// Mass [kg]; default 0.
    #[serde(default)]
    pub mass: f64,
    /// Moment of inertia about the centre of mass [kg m²]; default 0.
    #[serde(default)]
    pub inertia: f64,
    /// Centre of mass at the reference pose [m]; default the centroid of the points.
    #[serde(default)]
    pub com: Option<[f64; 2]>,
}

/// A joint.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointSpec {
    /// Name; default the point's name.
    #[serde(default)]
    pub name: Option<String>,
    /// The point where the joint is.
    pub point: String,
    /// The two links, first and second ("ground" for the frame). Reactions are first on second.
    pub links: [String; 2],
    /// "revolute" (default) or "prismatic".
    #[serde(default)]
    pub kind: JointKindSpec,
    /// Slide direction of a prismatic joint in the first link's frame (reference pose).
    #[serde(default)]
    pub axis: Option<[f64; 2]>,
}

/// Joint kind in the file.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum JointKindSpec {
    /// Pin joint.
    #[default]
    Revolute,
    /// Slider.
    Prismatic,
}

/// The driver: constant crank speed at a revolute joint.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriverSpec {
    /// The driven revolute joint.
    pub joint: String,
    /// A point of the driven (second) link; the crank angle is the direction joint → point.
    pub toward: String,
    /// Crank speed [rad/s].
    pub omega: f64,
    /// Crank angle at t = 0 [rad]; default the reference pose's crank angle.
    #[serde(default)]
    pub phi0: Option<f64>,
    /// Constant drive torque [N m]: the crank is torque-driven (forward dynamics from `omega` at
    /// t = 0) instead of turning at constant `omega`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque: Option<f64>,
}

/// A constant external load.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadSpec {
    /// Loaded link.
    pub link: String,
    /// Point of application (a point of that link).
    pub point: String,
    /// Force, world axes [N].
    #[serde(default)]
    pub force: [f64; 2],
    /// Couple [N m].
    #[serde(default)]
    pub torque: f64,
}

/// A named joint angle.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AngleSpec {
    /// Output name.
    pub name: String,
    /// Joint.
    pub joint: String,
    /// +1 or −1; default +1 (second link relative to first, counter-clockwise positive).
    #[serde(default = "one")]
    pub sign: f64,
    /// Offset [rad]; default 0 (zero at the reference pose).
    #[serde(default)]
    pub offset: f64,
}

fn one() -> f64 {
    1.0
}

/// A branch override.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DyadSpec {
    /// Middle joint of the dyad.
    pub mid: String,
    /// "left" or "right" of the directed line between the outer joints (in the order the solver
    /// reports them); default: the side of the reference pose.
    pub branch: Branch,
}

impl MechanismSpec {
    /// Parses TOML text; `file` names the source in errors.
    pub fn from_toml(text: &str, file: &str) -> Result<Self, LinkageError> {
        toml::from_str(text)
            .map_err(|e| LinkageError::Parse { file: file.to_string(), message: e.to_string() })
    }

    /// Reads and parses a mechanism file.
    pub fn read(path: &Path) -> Result<Self, LinkageError> {
        let io = |source| LinkageError::Io { path: path.to_path_buf(), source };
        let len = std::fs::metadata(path).map_err(io)?.len();
        if len > MAX_FILE_BYTES {
            return Err(LinkageError::Invalid {
                file: path.display().to_string(),
                field: "file".into(),
                message: format!(
                    "{len} bytes is more than the {MAX_FILE_BYTES} a mechanism may have"
                ),
            });
        }
        let text = std::fs::read_to_string(path).map_err(io)?;
        Self::from_toml(&text, &path.display().to_string())
    }

    /// TOML text of this spec.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default() // ok: plain data always serialises
    }

    /// Checks names and values and compiles the indexed mechanism.
    pub fn build(&self) -> Result<Mechanism, LinkageError> {
        let file = self.name.clone();
        let bad = |field: String, message: String| LinkageError::Invalid {
            file: file.clone(),
            field,
            message,
        };
        let finite2 = |v: [f64; 2]| v[0].is_finite() && v[1].is_finite();
        // points
        let mut point_ix: BTreeMap<&str, usize> = BTreeMap::new();
        for (i, p) in self.points.iter().enumerate() {
            if !finite2(p.at) {
                return Err(bad(format!("point \"{}\" at", p.name), "must be finite".into()));
            }
            if point_ix.insert(p.name.as_str(), i).is_some() {
                return Err(bad(format!("point \"{}\"", p.name), "is defined twice".into()));
            }
        }
        let find_point = |name: &str, field: String| {
            point_ix
                .get(name)
                .copied()
                .ok_or_else(|| bad(field, format!("no point \"{name}\"; define it in `points`")))
        };
        let at = |i: usize| {
            let p = self.points[i].at; // ok: i comes from point_ix
            Vec2::new(p[0], p[1])
        };
        // links
        let mut links = vec![Link {
            name: "ground".into(),
            mass: 0.0,
            inertia: 0.0,
            com_ref: Vec2::ZERO,
            points: Vec::new(),
        }];
        let mut link_ix: BTreeMap<&str, usize> = BTreeMap::new();
        link_ix.insert("ground", GROUND);
        for l in &self.links {
            let field = format!("link \"{}\"", l.name);
            if link_ix.insert(l.name.as_str(), links.len()).is_some() {
                return Err(bad(field, "name is used twice (or is \"ground\")".into()));
            }
            if !(l.mass.is_finite() && l.mass >= 0.0 && l.inertia.is_finite() && l.inertia >= 0.0) {
                return Err(bad(field, "mass and inertia must be finite and ≥ 0".into()));
            }
            if l.points.is_empty() {
                return Err(bad(field, "carries no points".into()));
            }
            let mut ids = Vec::with_capacity(l.points.len());
            for name in &l.points {
                let id = find_point(name, format!("{field} points"))?;
                if ids.contains(&id) {
                    return Err(bad(format!("{field} points"), format!("\"{name}\" twice")));
                }
                ids.push(id);
            }
            let centroid =
                ids.iter().fold(Vec2::ZERO, |s, &i| s + at(i)) * (1.0 / ids.len() as f64);
            let com = match l.com {
                Some(c) if finite2(c) => Vec2::new(c[0], c[1]),
                Some(_) => return Err(bad(format!("{field} com"), "must be finite".into())),
                None => centroid,
            };
            links.push(Link {
                name: l.name.clone(),
                mass: l.mass,
                inertia: l.inertia,
                com_ref: com,
                points: ids.iter().map(|&i| (i, at(i) - com)).collect(),
            });
        }
        let find_link = |name: &str, field: String| {
            link_ix.get(name).copied().ok_or_else(|| {
                bad(
                    field,
                    format!("no link \"{name}\"; links are \"ground\" and the [[link]] names"),
                )
            })
        };
        let local = |links: &[Link], b: usize, p: usize| -> Option<Vec2> {
            if b == GROUND {
                return Some(at(p));
            }
            links.get(b)?.points.iter().find(|(id, _)| *id == p).map(|(_, s)| *s)
        };
        // joints
        let mut joints: Vec<Joint> = Vec::with_capacity(self.joints.len());
        for js in &self.joints {
            let name = js.name.clone().unwrap_or_else(|| js.point.clone());
            let field = format!("joint \"{name}\"");
            if joints.iter().any(|j| j.name == name) {
                return Err(bad(field, "name is used twice; give `name` explicitly".into()));
            }
            let p = find_point(&js.point, format!("{field} point"))?;
            let a = find_link(&js.links[0], format!("{field} links"))?;
            let b = find_link(&js.links[1], format!("{field} links"))?;
            if a == b {
                return Err(bad(format!("{field} links"), "joins a link to itself".into()));
            }
            let not_on = |l: usize| {
                bad(
                    format!("{field} point"),
                    format!("point \"{}\" is not carried by link \"{}\"", js.point, links[l].name),
                )
            };
            let s_a = local(&links, a, p).ok_or_else(|| not_on(a))?;
            let s_b = local(&links, b, p).ok_or_else(|| not_on(b))?;
            let kind = match js.kind {
                JointKindSpec::Revolute => {
                    if js.axis.is_some() {
                        return Err(bad(
                            format!("{field} axis"),
                            "only for prismatic joints".into(),
                        ));
                    }
                    JointKind::Revolute
                }
                JointKindSpec::Prismatic => {
                    let ax = js.axis.ok_or_else(|| {
                        bad(
                            format!("{field} axis"),
                            "a prismatic joint needs `axis = [x, y]`".into(),
                        )
                    })?;
                    let v = Vec2::new(ax[0], ax[1]);
                    let n = v.norm();
                    if !(n.is_finite() && n > 0.0) {
                        return Err(bad(
                            format!("{field} axis"),
                            "must be a non-zero vector".into(),
                        ));
                    }
                    JointKind::Prismatic { axis: v * (1.0 / n) }
                }
            };
            joints.push(Joint { name, kind, a, b, s_a, s_b, point: p });
        }
        // named points follow the first link that carries them (ground when none)
        let mut points = Vec::with_capacity(self.points.len());
        for (i, p) in self.points.iter().enumerate() {
            let (link, loc) = links
                .iter()
                .enumerate()
                .skip(1)
                .find_map(|(b, l)| l.points.iter().find(|(id, _)| *id == i).map(|(_, s)| (b, *s)))
                .unwrap_or((GROUND, at(i)));
            points.push(NamedPoint { name: p.name.clone(), link, local: loc, reference: at(i) });
        }
        // a point carried by two links must be a joint between them (else they drift apart)
        for (b, l) in links.iter().enumerate().skip(1) {
            for &(pid, _) in &l.points {
                let owner = points[pid].link; // ok: pid < points.len()
                if owner != b && !joined_at(&joints, owner, b, pid) {
                    return Err(bad(
                        format!("link \"{}\" points", l.name),
                        format!(
                            "point \"{}\" is also on link \"{}\" but no joint joins the two there",
                            self.points[pid].name, links[owner].name
                        ),
                    ));
                }
            }
        }
        // driver
        let dfield = "driver".to_string();
        let dj = joints.iter().position(|j| j.name == self.driver.joint).ok_or_else(|| {
            bad(format!("{dfield} joint"), format!("no joint \"{}\"", self.driver.joint))
        })?;
        let djoint = &joints[dj]; // ok: dj from position
        if djoint.kind != JointKind::Revolute {
            return Err(bad(format!("{dfield} joint"), "the driven joint must be revolute".into()));
        }
        if !self.driver.omega.is_finite()
            || (self.driver.omega == 0.0 && self.driver.torque.is_none())
        {
            return Err(bad(
                format!("{dfield} omega"),
                "must be finite and non-zero [rad/s]".into(),
            ));
        }
        let tp = find_point(&self.driver.toward, format!("{dfield} toward"))?;
        let s_t = local(&links, djoint.b, tp).ok_or_else(|| {
            bad(
                format!("{dfield} toward"),
                format!(
                    "point \"{}\" is not on the driven link \"{}\"",
                    self.driver.toward, links[djoint.b].name
                ),
            )
        })?;
        let arm = s_t - djoint.s_b;
        if arm.norm() <= 0.0 {
            return Err(bad(format!("{dfield} toward"), "coincides with the driven joint".into()));
        }
        let phi_ref = arm.angle();
        let phi0 = self.driver.phi0.unwrap_or(phi_ref);
        if !phi0.is_finite() {
            return Err(bad(format!("{dfield} phi0"), "must be finite".into()));
        }
        if self.driver.torque.is_some_and(|t| !t.is_finite()) {
            return Err(bad(format!("{dfield} torque"), "must be finite [N m]".into()));
        }
        let driver = Driver {
            joint: dj,
            phi_ref,
            phi0,
            omega: self.driver.omega,
            torque: self.driver.torque,
        };
        // loads
        let mut loads = Vec::with_capacity(self.loads.len());
        for (k, ls) in self.loads.iter().enumerate() {
            let field = format!("load {} (link \"{}\")", k + 1, ls.link);
            let b = find_link(&ls.link, format!("{field} link"))?;
            let p = find_point(&ls.point, format!("{field} point"))?;
            let s = local(&links, b, p).ok_or_else(|| {
                bad(format!("{field} point"), format!("\"{}\" is not on this link", ls.point))
            })?;
            if !finite2(ls.force) || !ls.torque.is_finite() {
                return Err(bad(field, "force and torque must be finite".into()));
            }
            loads.push(PointLoad {
                link: b,
                local: s,
                point: ls.point.clone(),
                force: Vec2::new(ls.force[0], ls.force[1]),
                torque: ls.torque,
            });
        }
        // named angles
        let mut angles = Vec::with_capacity(self.angles.len());
        for a in &self.angles {
            let field = format!("angle \"{}\"", a.name);
            let j = joints.iter().position(|j| j.name == a.joint).ok_or_else(|| {
                bad(format!("{field} joint"), format!("no joint \"{}\"", a.joint))
            })?;
            if !(a.sign == 1.0 || a.sign == -1.0) || !a.offset.is_finite() {
                return Err(bad(field, "sign must be 1 or -1 and offset finite".into()));
            }
            if angles.iter().any(|o: &AngleOutput| o.name == a.name) {
                return Err(bad(field, "name is used twice".into()));
            }
            angles.push(AngleOutput {
                name: a.name.clone(),
                joint: j,
                sign: a.sign,
                offset: a.offset,
            });
        }
        let mut branches = Vec::with_capacity(self.dyads.len());
        for d in &self.dyads {
            let j = joints.iter().position(|j| j.name == d.mid).ok_or_else(|| {
                bad(format!("dyad \"{}\" mid", d.mid), format!("no joint \"{}\"", d.mid))
            })?;
            branches.push((j, d.branch));
        }
        if !finite2(self.gravity) {
            return Err(bad("gravity".into(), "must be finite".into()));
        }
        let mech = Mechanism {
            name: self.name.clone(),
            gravity: Vec2::new(self.gravity[0], self.gravity[1]),
            links,
            points,
            joints,
            driver,
            loads,
            angles,
            branches,
            solver: self.solver,
        };
        let mobility = mech.mobility();
        if mobility != 1 {
            let hint = if mobility > 1 {
                "add links or joints (or fix a link to the ground)"
            } else {
                "remove a redundant joint or add a link"
            };
            return Err(LinkageError::Mobility {
                mechanism: mech.name.clone(),
                mobility,
                hint: hint.into(),
            });
        }
        Ok(mech)
    }
}

fn joined_at(joints: &[Joint], a: usize, b: usize, p: usize) -> bool {
    joints.iter().any(|j| j.point == p && ((j.a == a && j.b == b) || (j.a == b && j.b == a)))
}
