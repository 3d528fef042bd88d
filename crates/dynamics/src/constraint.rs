//! Holonomic constraints `φ(q) = 0` resolved against a compiled model, with their Jacobian
//! `J = ∂φ/∂q` (per DOF velocity, `φ̇ = J v`) and the acceleration bias `J̇ v`
//! (`φ̈ = J a + J̇ v`). Theory: `docs/theory/constraints.md`.
//!
//! Kinds (from [`exodyn_model::ConstraintSpec`]):
//! - a body point fixed to the ground along chosen world axes: `φ = p(q) − p₀`, rows of the
//!   point Jacobian, `J̇ v` the point's classical acceleration at `a = 0`;
//! - a segment's orientation held about chosen world axes: `φ = log(R R₀ᵀ)` (world axes),
//!   rows of the angular Jacobian, `J̇ v` the angular acceleration at `a = 0`;
//! - a foot on the ground (sagittal x–y plane): flat = heel point (x, y) + orientation (z);
//!   on its heel or toe = that point (x, y);
//! - a linear coupling of two 1-DOF coordinates `a q_i − b q_j = c` (`J̇ v = 0`);
//! - a loop closure between two bodies: `φ = p_a(q) − p_b(q)`.
//!
//! Constraint forces `λ` (one per row) act on the system as the generalised force `Jᵀ λ`: a
//! point row's λ is the force [N] the ground (or body b) applies at the point along that world
//! axis, an orientation row's λ the couple [N m] about that axis, a coupling row's λ the
//! generalised force pair `(a λ, −b λ)` [N m].

use crate::{DynamicsError, Workspace, fk};
use exodyn_model::{Axes, ConstraintSetSpec, ConstraintSpec, FootContact, Model, PointSpec};
use exodyn_spatial::{Rot3, Vec3};
use nalgebra::DMatrix;

/// One resolved constraint (ids and body-frame points of a compiled model).
#[derive(Debug, Clone, PartialEq)]
pub enum Constraint {
    /// A body point on the ground along world `axes`; `anchor` its ground position [m]
    /// (`None`: φ is reported as 0 until [`ConstraintSet::anchor_at`]).
    Point {
        /// Compiled segment index.
        segment: usize,
        /// Point in the segment's body frame [m].
        point: Vec3,
        /// World axes held.
        axes: Axes,
        /// Ground position [m].
        anchor: Option<Vec3>,
    },
    /// A segment's orientation held about world `axes`; `reference` the held rotation.
    Orientation {
        /// Compiled segment index.
        segment: usize,
        /// World axes held.
        axes: Axes,
        /// Held orientation of the body frame (`None`: until anchored).
        reference: Option<Rot3>,
    },
    /// `a q[qi] − b q[qj] = c`, with the DOF indices `vi`, `vj` of the two coordinates.
    Coupling {
        /// Index in q of coordinate i.
        qi: usize,
        /// Index in q of coordinate j.
        qj: usize,
        /// DOF index of coordinate i.
        vi: usize,
        /// DOF index of coordinate j.
        vj: usize,
        /// Coefficient a.
        a: f64,
        /// Coefficient b.
        b: f64,
        /// Constant c.
        c: f64,
    },
    /// Two body points coincide along world `axes`.
    Loop {
        /// Segment of point a.
        segment_a: usize,
        /// Point a in its body frame [m].
        point_a: Vec3,
        /// Segment of point b.
        segment_b: usize,
        /// Point b in its body frame [m].
        point_b: Vec3,
        /// World axes held.
        axes: Axes,
    },
}

impl Constraint {
    /// Number of scalar rows.
    pub fn rows(&self) -> usize {
        let n = |a: &Axes| a.iter().filter(|&&x| x).count();
        match self {
            Constraint::Point { axes, .. }
            | Constraint::Orientation { axes, .. }
            | Constraint::Loop { axes, .. } => n(axes),
            Constraint::Coupling { .. } => 1,
        }
    }
}

/// A resolved set of constraints on one model, with a label per row
/// (e.g. `foot_r heel x`, `foot_r rot z`, `coupling hip_l hip_r`).
#[derive(Debug, Clone, PartialEq)]
pub struct ConstraintSet {
    /// Set name.
    pub name: String,
    constraints: Vec<Constraint>,
    labels: Vec<String>,
}

const AXIS: [&str; 3] = ["x", "y", "z"];

fn resolve_point(
    model: &Model,
    set: &str,
    p: &PointSpec,
) -> Result<(usize, Vec3, String), DynamicsError> {
    match p {
        PointSpec::Frame(name) => {
            let id = model.frame_id(name).ok_or_else(|| DynamicsError::Constraint {
                set: set.into(),
                message: format!(
                    "no frame `{name}` in model `{}` (hint: name one of its frames)",
                    model.name()
                ),
            })?;
            let f = &model.frames()[id.0];
            Ok((f.segment.0, f.pose.trans, name.clone()))
        }
        PointSpec::OnSegment { segment, point } => {
            let (seg, pose) =
                model.segment_frame(segment).ok_or_else(|| DynamicsError::Constraint {
                    set: set.into(),
                    message: format!("no segment `{segment}` in model `{}`", model.name()),
                })?;
            Ok((seg.0, pose.transform_point(point), format!("{segment} point")))
        }
    }
}

fn one_dof(model: &Model, set: &str, name: &str) -> Result<(usize, usize), DynamicsError> {
    let qi = model.q_index(name).ok_or_else(|| DynamicsError::Constraint {
        set: set.into(),
        message: format!(
            "no coordinate `{name}` in model `{}` (hint: see `exodyn model show`)",
            model.name()
        ),
    })?;
    let j = model
        .joints()
        .iter()
        .find(|j| (j.q_offset..j.q_offset + j.nq).contains(&qi))
        .filter(|j| j.nq == j.nv)
        .ok_or_else(|| DynamicsError::Constraint {
            set: set.into(),
            message: format!("coordinate `{name}` is not of a revolute, prismatic or other q = v joint; a coupling needs one"),
        })?;
    Ok((qi, j.v_offset + (qi - j.q_offset)))
}

impl ConstraintSet {
    /// An empty set.
    pub fn new(name: impl Into<String>) -> Self {
        ConstraintSet { name: name.into(), constraints: Vec::new(), labels: Vec::new() }
    }

    /// Resolves a named set against `model`: every segment, frame and coordinate must exist.
    pub fn from_spec(model: &Model, spec: &ConstraintSetSpec) -> Result<Self, DynamicsError> {
        let mut set = ConstraintSet::new(spec.name.clone());
        let name = spec.name.as_str();
        let seg = |s: &str| {
            model.segment_frame(s).map(|(i, pose)| (i.0, pose)).ok_or_else(|| {
                DynamicsError::Constraint {
                    set: name.into(),
                    message: format!("no segment `{s}` in model `{}`", model.name()),
                }
            })
        };
        for c in &spec.constraints {
            match c {
                ConstraintSpec::Point { point, axes, anchor } => {
                    let (segment, p, label) = resolve_point(model, name, point)?;
                    set.push(
                        Constraint::Point { segment, point: p, axes: *axes, anchor: *anchor },
                        &label,
                    );
                }
                ConstraintSpec::Orientation { segment, axes, angle_z } => {
                    let (s, pose) = seg(segment)?;
                    // A reference given as an angle is the segment frame's; the body frame's
                    // held rotation is that times the body→segment rotation inverse.
                    let reference = angle_z.map(|t| Rot3::rot_z(t) * pose.rot.inverse());
                    set.push(
                        Constraint::Orientation { segment: s, axes: *axes, reference },
                        &format!("{segment} rot"),
                    );
                }
                ConstraintSpec::Foot { segment, heel, toe, contact } => {
                    let xy = [true, true, false];
                    let (s, _) = seg(segment)?;
                    let pick = match contact {
                        FootContact::Flat | FootContact::Heel => heel,
                        FootContact::Toe => toe,
                    };
                    let (ps, p, label) = resolve_point(model, name, pick)?;
                    if ps != s {
                        return Err(DynamicsError::Constraint {
                            set: name.into(),
                            message: format!(
                                "foot `{segment}`: point `{label}` is on another segment"
                            ),
                        });
                    }
                    let which = if matches!(contact, FootContact::Toe) { "toe" } else { "heel" };
                    set.push(
                        Constraint::Point { segment: s, point: p, axes: xy, anchor: None },
                        &format!("{segment} {which}"),
                    );
                    if matches!(contact, FootContact::Flat) {
                        set.push(
                            Constraint::Orientation {
                                segment: s,
                                axes: [false, false, true],
                                reference: None,
                            },
                            &format!("{segment} rot"),
                        );
                    }
                }
                ConstraintSpec::Coupling { qi, qj, a, b, c } => {
                    let (i, vi) = one_dof(model, name, qi)?;
                    let (j, vj) = one_dof(model, name, qj)?;
                    if !(a.is_finite() && b.is_finite() && c.is_finite())
                        || (*a == 0.0 && *b == 0.0)
                    {
                        return Err(DynamicsError::Constraint {
                            set: name.into(),
                            message: format!(
                                "coupling {qi}–{qj}: a, b, c must be finite and a, b not both 0"
                            ),
                        });
                    }
                    set.push(
                        Constraint::Coupling { qi: i, qj: j, vi, vj, a: *a, b: *b, c: *c },
                        &format!("coupling {qi} {qj}"),
                    );
                }
                ConstraintSpec::Loop { a, b, axes } => {
                    let (sa, pa, la) = resolve_point(model, name, a)?;
                    let (sb, pb, lb) = resolve_point(model, name, b)?;
                    set.push(
                        Constraint::Loop {
                            segment_a: sa,
                            point_a: pa,
                            segment_b: sb,
                            point_b: pb,
                            axes: *axes,
                        },
                        &format!("loop {la}–{lb}"),
                    );
                }
            }
        }
        Ok(set)
    }

    /// Adds a resolved constraint; `label` names its rows (the axis is appended).
    pub fn push(&mut self, c: Constraint, label: &str) {
        match &c {
            Constraint::Point { axes, .. }
            | Constraint::Orientation { axes, .. }
            | Constraint::Loop { axes, .. } => {
                for (k, _) in axes.iter().enumerate().filter(|(_, a)| **a) {
                    self.labels.push(format!("{label} {}", AXIS[k]));
                }
            }
            Constraint::Coupling { .. } => self.labels.push(label.to_string()),
        }
        self.constraints.push(c);
    }

    /// The constraints.
    pub fn constraints(&self) -> &[Constraint] {
        &self.constraints
    }

    /// Total number of scalar rows `m`.
    pub fn rows(&self) -> usize {
        self.labels.len()
    }

    /// One label per row.
    pub fn labels(&self) -> &[String] {
        &self.labels
    }

    /// Sets every unset ground anchor and reference orientation to its value at `q`, so that
    /// `φ(q) = 0` there (for simulation from a consistent initial state).
    pub fn anchor_at(
        &mut self,
        model: &Model,
        ws: &mut Workspace,
        q: &[f64],
    ) -> Result<(), DynamicsError> {
        crate::fk_positions(model, ws, q)?;
        for c in &mut self.constraints {
            match c {
                Constraint::Point { segment, point, anchor, .. } if anchor.is_none() => {
                    *anchor = Some(ws.pose_world[*segment].transform_point(point));
                }
                Constraint::Orientation { segment, reference, .. } if reference.is_none() => {
                    *reference = Some(ws.pose_world[*segment].rot);
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// Evaluates `φ(q)`, `J(q)` and `J̇ v` into `cws` (runs [`fk`] with `a = 0`, which
    /// overwrites the workspace's kinematics).
    pub fn evaluate(
        &self,
        model: &Model,
        ws: &mut Workspace,
        cws: &mut ConstraintWorkspace,
        q: &[f64],
        v: &[f64],
    ) -> Result<(), DynamicsError> {
        cws.check(model, self)?;
        let zeros = std::mem::take(&mut ws.zeros);
        let r = fk(model, ws, q, v, &zeros);
        ws.zeros = zeros;
        r?;
        cws.jac.fill(0.0);
        let mut row = 0;
        for c in &self.constraints {
            match c {
                Constraint::Point { segment, point, axes, anchor } => {
                    let (p, acc) = point_world(ws, *segment, point);
                    let phi = anchor.map_or(Vec3::zeros(), |a| p - a);
                    for k in (0..3).filter(|&k| axes[k]) {
                        cws.phi[row] = phi[k];
                        cws.jdv[row] = acc[k];
                        linear_row(model, ws, *segment, &p, k, 1.0, &mut cws.jac, row);
                        row += 1;
                    }
                }
                Constraint::Orientation { segment, axes, reference } => {
                    let x = ws.pose_world[*segment];
                    let phi = reference.map_or(Vec3::zeros(), |r0| (x.rot * r0.inverse()).log());
                    let alpha = x.rot.apply(&ws.acc_local[*segment].ang);
                    for k in (0..3).filter(|&k| axes[k]) {
                        cws.phi[row] = phi[k];
                        cws.jdv[row] = alpha[k];
                        angular_row(model, ws, *segment, k, &mut cws.jac, row);
                        row += 1;
                    }
                }
                Constraint::Coupling { qi, qj, vi, vj, a, b, c } => {
                    cws.phi[row] = a * q[*qi] - b * q[*qj] - c;
                    cws.jdv[row] = 0.0;
                    cws.jac[(row, *vi)] += a;
                    cws.jac[(row, *vj)] -= b;
                    row += 1;
                }
                Constraint::Loop { segment_a, point_a, segment_b, point_b, axes } => {
                    let (pa, aa) = point_world(ws, *segment_a, point_a);
                    let (pb, ab) = point_world(ws, *segment_b, point_b);
                    for k in (0..3).filter(|&k| axes[k]) {
                        cws.phi[row] = pa[k] - pb[k];
                        cws.jdv[row] = aa[k] - ab[k];
                        linear_row(model, ws, *segment_a, &pa, k, 1.0, &mut cws.jac, row);
                        linear_row(model, ws, *segment_b, &pb, k, -1.0, &mut cws.jac, row);
                        row += 1;
                    }
                }
            }
        }
        Ok(())
    }
}

/// World position of a body point and its classical acceleration (after `fk`).
fn point_world(ws: &Workspace, segment: usize, p: &Vec3) -> (Vec3, Vec3) {
    let x = ws.pose_world[segment];
    let (v, a) = (ws.vel_local[segment], ws.acc_local[segment]);
    let lin = a.point_velocity(p) + v.ang.cross(&v.point_velocity(p));
    (x.transform_point(p), x.rot.apply(&lin))
}

/// Adds `sign ×` the world-axis-`k` row of the linear Jacobian of world point `p` on `segment`.
#[allow(clippy::too_many_arguments)]
fn linear_row(
    model: &Model,
    ws: &Workspace,
    segment: usize,
    p: &Vec3,
    k: usize,
    sign: f64,
    jac: &mut DMatrix<f64>,
    row: usize,
) {
    let mut j = Some(segment);
    while let Some(sj) = j {
        let joint = &model.joints()[sj];
        let x = ws.pose_world[sj];
        for d in joint.v_offset..joint.v_offset + joint.nv {
            let m = x.act_motion(&ws.s[d]);
            let lin = m.lin + m.ang.cross(p);
            jac[(row, d)] += sign * lin[k];
        }
        j = model.segments()[sj].parent.map(|p| p.0);
    }
}

/// The world-axis-`k` row of the angular Jacobian of `segment`.
fn angular_row(
    model: &Model,
    ws: &Workspace,
    segment: usize,
    k: usize,
    jac: &mut DMatrix<f64>,
    row: usize,
) {
    let mut j = Some(segment);
    while let Some(sj) = j {
        let joint = &model.joints()[sj];
        let x = ws.pose_world[sj];
        for d in joint.v_offset..joint.v_offset + joint.nv {
            jac[(row, d)] += x.act_motion(&ws.s[d]).ang[k];
        }
        j = model.segments()[sj].parent.map(|p| p.0);
    }
}

/// Buffers of the constrained algorithms for one model and one constraint set (`m` rows).
#[derive(Debug, Clone)]
pub struct ConstraintWorkspace {
    pub(crate) nv: usize,
    pub(crate) m: usize,
    pub(crate) phi: Vec<f64>,
    pub(crate) jdv: Vec<f64>,
    pub(crate) jac: DMatrix<f64>,
    pub(crate) kkt: DMatrix<f64>,
    pub(crate) piv: Vec<usize>,
    pub(crate) rhs: Vec<f64>,
    pub(crate) acc: Vec<f64>,
    pub(crate) lambda: Vec<f64>,
    pub(crate) tau: Vec<f64>,
    pub(crate) residual: Vec<f64>,
    pub(crate) b: Vec<f64>,
    pub(crate) cols: Vec<usize>,
    /// `kkt` holds the LU factorisation of the last constrained inverse dynamics.
    pub(crate) factored: bool,
}

impl ConstraintWorkspace {
    /// Allocates the buffers for `model` and `set`.
    pub fn new(model: &Model, set: &ConstraintSet) -> Self {
        let (nv, m) = (model.nv(), set.rows());
        let n = nv + m;
        ConstraintWorkspace {
            nv,
            m,
            phi: vec![0.0; m],
            jdv: vec![0.0; m],
            jac: DMatrix::zeros(m, nv),
            kkt: DMatrix::zeros(n.max(1), n.max(1)),
            piv: vec![0; n],
            rhs: vec![0.0; n],
            acc: vec![0.0; nv],
            lambda: vec![0.0; m],
            tau: vec![0.0; nv],
            residual: vec![0.0; nv],
            b: vec![0.0; nv],
            cols: Vec::with_capacity(nv + m),
            factored: false,
        }
    }

    fn check(&self, model: &Model, set: &ConstraintSet) -> Result<(), DynamicsError> {
        if self.nv != model.nv() || self.m != set.rows() {
            return Err(DynamicsError::Dimension {
                what: "constraint workspace (made for another model or set)",
                expected: model.nv() + set.rows(),
                got: self.nv + self.m,
            });
        }
        Ok(())
    }

    /// `φ(q)` of the last [`ConstraintSet::evaluate`] [m or rad].
    pub fn phi(&self) -> &[f64] {
        &self.phi
    }

    /// `J̇ v` of the last evaluation [m/s² or rad/s²].
    pub fn jdot_v(&self) -> &[f64] {
        &self.jdv
    }

    /// `J` (m × nv) of the last evaluation.
    pub fn jacobian(&self) -> &DMatrix<f64> {
        &self.jac
    }

    /// Accelerations of the last constrained forward dynamics [rad/s² or m/s²].
    pub fn acceleration(&self) -> &[f64] {
        &self.acc
    }

    /// Constraint forces λ of the last constrained forward or inverse dynamics, one per row
    /// [N or N m].
    pub fn lambda(&self) -> &[f64] {
        &self.lambda
    }

    /// Generalised forces of the last constrained inverse dynamics (0 on unactuated DOFs).
    pub fn tau(&self) -> &[f64] {
        &self.tau
    }

    /// What the unactuated DOFs would need (the residual forces) after the last constrained
    /// inverse dynamics: 0 when the equations were solved exactly [N or N m].
    pub fn residual(&self) -> &[f64] {
        &self.residual
    }
}
