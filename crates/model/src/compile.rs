//! `ModelSpec` → `Model`: validation, fixed-joint merging, topological sort, DOF indexing.

use crate::{
    AxisFunction, CustomJoint, Frame, Joint, JointKind, JointModel, Mat3, MergedSegment, Model,
    ModelError, ModelSpec, Pose, Segment, SegmentId, SegmentSpec, SpatialInertia, TransformAxis,
    Vec3,
};
use std::collections::{HashMap, HashSet};

/// Relative tolerance on inertia checks (symmetry, definiteness, triangle inequality).
const INERTIA_TOL: f64 = 1e-9;
/// Tolerance for "this axis is z" and "this rotation is about z" in the planar test.
const PLANAR_TOL: f64 = 1e-12;

pub(crate) fn compile(spec: &ModelSpec) -> Result<Model, ModelError> {
    if spec.segments.is_empty() {
        return Err(ModelError::Empty);
    }
    finite_vec("model", "gravity", &spec.gravity)?;
    check_unique(spec)?;
    let index: HashMap<&str, usize> =
        spec.segments.iter().enumerate().map(|(i, s)| (s.name.as_str(), i)).collect();
    for s in &spec.segments {
        if let Some(p) = &s.parent
            && !index.contains_key(p.as_str())
        {
            return Err(ModelError::UnknownParent { segment: s.name.clone(), parent: p.clone() });
        }
        check_segment(s)?;
    }
    let order = topological_order(spec, &index)?;

    // Where each spec segment's frame ends up: (compiled id, pose of its frame in that body).
    let mut placed: Vec<Option<(usize, Pose)>> = vec![None; spec.segments.len()];
    let mut segments: Vec<Segment> = Vec::new();
    let mut joints: Vec<Joint> = Vec::new();
    let mut merged = Vec::new();
    let (mut nq, mut nv) = (0usize, 0usize);
    let mut q_names = Vec::new();
    let mut dof_names = Vec::new();
    let mut dof_joint = Vec::new();

    for &si in &order {
        let s = &spec.segments[si];
        let parent = match &s.parent {
            // ok: parents were checked to exist and precede their children in `order`
            Some(p) => index.get(p.as_str()).and_then(|&pi| placed[pi]),
            None => None,
        };
        let j = &s.joint;
        if let (JointKind::Fixed, Some((target, parent_pose))) = (&j.kind, parent) {
            // welded to a segment: merge into it
            let pose = parent_pose * j.parent_to_joint * j.child_to_joint.inverse();
            placed[si] = Some((target, pose));
            merged.push(MergedSegment { name: s.name.clone(), segment: SegmentId(target), pose });
        } else {
            let id = segments.len();
            let body_to_segment = j.child_to_joint.inverse();
            let placement = match parent {
                Some((_, parent_pose)) => parent_pose * j.parent_to_joint,
                None => j.parent_to_joint,
            };
            let model = joint_model(&j.name, &j.kind)?;
            let (jq, jv) = joint_dims(&model, &j.name, &j.kind, &j.coordinates)?;
            let (qn, vn) = default_names(&j.name, &model, jv, &j.coordinates);
            for n in vn {
                dof_names.push(n);
                dof_joint.push(crate::JointId(id));
            }
            q_names.extend(qn);
            joints.push(Joint {
                name: j.name.clone(),
                model,
                placement,
                q_offset: nq,
                v_offset: nv,
                nq: jq,
                nv: jv,
            });
            nq += jq;
            nv += jv;
            segments.push(Segment {
                name: s.name.clone(),
                parent: parent.map(|(t, _)| SegmentId(t)),
                inertia: SpatialInertia::zero(),
                body_to_segment,
            });
            placed[si] = Some((id, body_to_segment));
        }
        // accumulate this spec segment's inertia into its compiled body
        if let Some((target, pose)) = placed[si] {
            let inertia = SpatialInertia::from_com(s.mass, &s.com, &s.inertia).transformed(&pose);
            if let Some(seg) = segments.get_mut(target) {
                seg.inertia += inertia;
            }
        }
    }

    let mut frames = Vec::with_capacity(spec.frames.len());
    for f in &spec.frames {
        finite_vec(&format!("frame `{}`", f.name), "position", &f.pose.trans)?;
        let Some((target, pose)) = index.get(f.segment.as_str()).and_then(|&i| placed[i]) else {
            return Err(ModelError::UnknownFrameSegment {
                frame: f.name.clone(),
                segment: f.segment.clone(),
            });
        };
        frames.push(Frame {
            name: f.name.clone(),
            segment: SegmentId(target),
            pose: pose * f.pose,
            kind: f.kind,
        });
    }

    let mut seen = HashSet::new();
    for n in &dof_names {
        if !seen.insert(n.as_str()) {
            return Err(ModelError::DuplicateName { kind: "DOF", name: n.clone() });
        }
    }
    let planar = joints.iter().all(is_planar_joint);
    Ok(Model {
        name: spec.name.clone(),
        gravity: spec.gravity,
        segments,
        joints,
        frames,
        merged,
        nq,
        nv,
        q_names,
        dof_names,
        dof_joint,
        planar,
    })
}

fn check_unique(spec: &ModelSpec) -> Result<(), ModelError> {
    let mut seen = HashSet::new();
    for s in &spec.segments {
        if !seen.insert(s.name.as_str()) {
            return Err(ModelError::DuplicateName { kind: "segment", name: s.name.clone() });
        }
    }
    let mut seen = HashSet::new();
    for s in &spec.segments {
        if !seen.insert(s.joint.name.as_str()) {
            return Err(ModelError::DuplicateName { kind: "joint", name: s.joint.name.clone() });
        }
    }
    let mut seen = HashSet::new();
    for f in &spec.frames {
        if !seen.insert(f.name.as_str()) {
            return Err(ModelError::DuplicateName { kind: "frame", name: f.name.clone() });
        }
    }
    Ok(())
}

/// Depth-first order from the world, children in spec order; segments never reached are on a
/// cycle (every segment has at most one parent, so unreachable means cyclic).
fn topological_order(
    spec: &ModelSpec,
    index: &HashMap<&str, usize>,
) -> Result<Vec<usize>, ModelError> {
    let n = spec.segments.len();
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut roots = Vec::new();
    for (i, s) in spec.segments.iter().enumerate() {
        match s.parent.as_deref().and_then(|p| index.get(p)) {
            Some(&p) => children[p].push(i),
            None => roots.push(i),
        }
    }
    let mut order = Vec::with_capacity(n);
    let mut stack: Vec<usize> = roots.into_iter().rev().collect();
    while let Some(i) = stack.pop() {
        order.push(i);
        stack.extend(children[i].iter().rev());
    }
    if order.len() < n {
        let reached: HashSet<usize> = order.iter().copied().collect();
        let segments = (0..n)
            .filter(|i| !reached.contains(i))
            .map(|i| spec.segments[i].name.clone())
            .collect();
        return Err(ModelError::Cycle { segments });
    }
    Ok(order)
}

fn finite_vec(item: &str, field: &str, v: &Vec3) -> Result<(), ModelError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(ModelError::NonFinite { item: item.into(), field: field.into() })
    }
}

fn check_pose(item: &str, field: &str, p: &Pose) -> Result<(), ModelError> {
    finite_vec(item, field, &p.trans)?;
    let r = &p.rot.m;
    if !r.iter().all(|x| x.is_finite()) {
        return Err(ModelError::NonFinite { item: item.into(), field: field.into() });
    }
    if (r.transpose() * r - Mat3::identity()).norm() > 1e-9 || r.determinant() < 0.0 {
        return Err(ModelError::InvalidJoint {
            joint: item.into(),
            reason: format!("{field} rotation is not a proper rotation matrix"),
        });
    }
    Ok(())
}

fn check_segment(s: &SegmentSpec) -> Result<(), ModelError> {
    let item = format!("segment `{}`", s.name);
    if !s.mass.is_finite() {
        return Err(ModelError::NonFinite { item, field: "mass".into() });
    }
    if s.mass < 0.0 {
        return Err(ModelError::NegativeMass { segment: s.name.clone(), mass: s.mass });
    }
    finite_vec(&item, "com", &s.com)?;
    if !s.inertia.iter().all(|x| x.is_finite()) {
        return Err(ModelError::NonFinite { item, field: "inertia".into() });
    }
    let i = &s.inertia;
    let scale = i.abs().max().max(f64::MIN_POSITIVE);
    if (i - i.transpose()).abs().max() > INERTIA_TOL * scale {
        return Err(ModelError::InertiaNotSymmetric { segment: s.name.clone() });
    }
    let sym = (i + i.transpose()) * 0.5;
    let mut e: Vec<f64> = sym.symmetric_eigenvalues().iter().copied().collect();
    e.sort_by(f64::total_cmp);
    let principal = [e[0], e[1], e[2]];
    if principal[0] < -INERTIA_TOL * scale {
        return Err(ModelError::InertiaNotPositiveDefinite { segment: s.name.clone(), principal });
    }
    if principal[0] + principal[1] < principal[2] - INERTIA_TOL * scale {
        return Err(ModelError::InertiaTriangleInequality { segment: s.name.clone(), principal });
    }
    let jitem = format!("joint `{}`", s.joint.name);
    check_pose(&jitem, "parent_to_joint", &s.joint.parent_to_joint)?;
    check_pose(&jitem, "child_to_joint", &s.joint.child_to_joint)?;
    Ok(())
}

fn unit_axis(joint: &str, axis: &Vec3) -> Result<Vec3, ModelError> {
    finite_vec(&format!("joint `{joint}`"), "axis", axis)?;
    let n = axis.norm();
    if n < 1e-12 {
        return Err(ModelError::ZeroAxis { joint: joint.into() });
    }
    Ok(axis / n)
}

fn joint_model(name: &str, kind: &JointKind) -> Result<JointModel, ModelError> {
    Ok(match kind {
        JointKind::Revolute { axis } => JointModel::Revolute { axis: unit_axis(name, axis)? },
        JointKind::Prismatic { axis } => JointModel::Prismatic { axis: unit_axis(name, axis)? },
        JointKind::Spherical => JointModel::Spherical,
        JointKind::Planar => JointModel::Planar,
        JointKind::Free => JointModel::Free,
        JointKind::Fixed => JointModel::Fixed,
        JointKind::Universal { axis1, axis2 } => {
            let a1 = unit_axis(name, axis1)?;
            let a2 = unit_axis(name, axis2)?;
            let a3 = a1.cross(&a2);
            let a3 = if a3.norm() > 1e-9 { a3.normalize() } else { a1 };
            JointModel::Custom(Box::new(CustomJoint {
                rotations: [
                    TransformAxis::coordinate(a1, 0),
                    TransformAxis::coordinate(a2, 1),
                    TransformAxis::fixed(a3),
                ],
                translations: [
                    TransformAxis::fixed(Vec3::x()),
                    TransformAxis::fixed(Vec3::y()),
                    TransformAxis::fixed(Vec3::z()),
                ],
            }))
        }
        JointKind::Custom(c) => {
            let mut c = c.clone();
            for t in c.rotations.iter_mut().chain(c.translations.iter_mut()) {
                if !t.function.is_finite() {
                    return Err(ModelError::NonFinite {
                        item: format!("joint `{name}`"),
                        field: "function".into(),
                    });
                }
                let zero_constant = matches!(t.function, AxisFunction::Constant(v) if v == 0.0);
                if t.axis.norm() < 1e-12 && zero_constant {
                    t.axis = Vec3::z(); // an unused axis may be left zero
                } else {
                    t.axis = unit_axis(name, &t.axis)?;
                }
            }
            JointModel::Custom(Box::new(c))
        }
    })
}

fn joint_dims(
    model: &JointModel,
    name: &str,
    kind: &JointKind,
    coords: &[String],
) -> Result<(usize, usize), ModelError> {
    let (nq, nv) = match model {
        JointModel::Revolute { .. } | JointModel::Prismatic { .. } => (1, 1),
        JointModel::Spherical => (4, 3),
        JointModel::Planar => (3, 3),
        JointModel::Free => (7, 6),
        JointModel::Fixed => (0, 0),
        JointModel::Custom(c) => {
            let used = c
                .rotations
                .iter()
                .chain(&c.translations)
                .filter_map(|t| t.coordinate)
                .max()
                .map_or(0, |m| m + 1);
            if matches!(kind, JointKind::Universal { .. }) {
                (2, 2)
            } else {
                let n = if coords.is_empty() { used } else { coords.len() };
                if let Some(bad) = c
                    .rotations
                    .iter()
                    .chain(&c.translations)
                    .filter_map(|t| t.coordinate)
                    .find(|&k| k >= n)
                {
                    return Err(ModelError::BadCoordinate {
                        joint: name.into(),
                        index: bad,
                        count: n,
                    });
                }
                return Ok((n, n));
            }
        }
    };
    if !coords.is_empty() && coords.len() != nv {
        return Err(ModelError::CoordinateCount {
            joint: name.into(),
            kind: kind.name(),
            given: coords.len(),
            expected: nv,
        });
    }
    Ok((nq, nv))
}

/// (configuration names, DOF names) of a joint, see the crate-level table.
fn default_names(
    name: &str,
    model: &JointModel,
    nv: usize,
    coords: &[String],
) -> (Vec<String>, Vec<String>) {
    let suffixed = |s: &[&str]| s.iter().map(|x| format!("{name}_{x}")).collect::<Vec<_>>();
    let dofs: Vec<String> = if !coords.is_empty() {
        coords.to_vec()
    } else {
        match model {
            JointModel::Revolute { .. } | JointModel::Prismatic { .. } => vec![name.to_string()],
            JointModel::Spherical => suffixed(&["rx", "ry", "rz"]),
            JointModel::Planar => suffixed(&["tx", "ty", "rz"]),
            JointModel::Free => suffixed(&["tx", "ty", "tz", "rx", "ry", "rz"]),
            JointModel::Fixed => vec![],
            JointModel::Custom(_) => (1..=nv).map(|k| format!("{name}_{k}")).collect(),
        }
    };
    let qs = match model {
        JointModel::Spherical => suffixed(&["qw", "qx", "qy", "qz"]),
        JointModel::Free => {
            let mut v: Vec<String> = dofs.iter().take(3).cloned().collect();
            v.extend(suffixed(&["qw", "qx", "qy", "qz"]));
            v
        }
        _ => dofs.clone(),
    };
    (qs, dofs)
}

fn rotates_about_z(p: &Pose) -> bool {
    let r = &p.rot.m;
    (r[(2, 2)] - 1.0).abs() < PLANAR_TOL
        && r[(0, 2)].abs() < PLANAR_TOL
        && r[(1, 2)].abs() < PLANAR_TOL
}

fn is_planar_joint(j: &Joint) -> bool {
    rotates_about_z(&j.placement)
        && match &j.model {
            JointModel::Revolute { axis } => axis.x.abs() < PLANAR_TOL && axis.y.abs() < PLANAR_TOL,
            JointModel::Prismatic { axis } => axis.z.abs() < PLANAR_TOL,
            JointModel::Planar | JointModel::Fixed => true,
            _ => false,
        }
}
