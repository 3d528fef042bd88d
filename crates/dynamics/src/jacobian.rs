//! Frame Jacobians and the acceleration bias `J̇ v`.

use crate::{DynamicsError, Workspace, fk, frame_acceleration};
use exodyn_model::{FrameId, Model, SegmentId};
use exodyn_spatial::{Motion, Vec3};
use nalgebra::DMatrix;

/// Jacobian (6 × nv) of a point fixed on a segment, "local world aligned": rows 0–2 the angular
/// velocity [rad/s], rows 3–5 the linear velocity of the point [m/s], both in world coordinates,
/// per unit DOF velocity. Requires positions from [`crate::fk_positions`] (or any algorithm that
/// computes them) at the same `q`.
///
/// Column of DOF k of an ancestor joint (or the segment's own): `X_{0←j} S_k` shifted to the
/// point `p`: `(ω, v_o + ω × p)` with `ω, v_o` the world-coordinate motion.
pub fn point_jacobian<'w>(
    model: &Model,
    ws: &'w mut Workspace,
    segment: SegmentId,
    point_local: &Vec3,
) -> Result<&'w DMatrix<f64>, DynamicsError> {
    if segment.0 >= model.n_segments() {
        return Err(DynamicsError::BadId { what: "segment", id: segment.0 });
    }
    let p = ws.pose_world[segment.0].transform_point(point_local);
    ws.jacobian.fill(0.0);
    let mut j = Some(segment);
    while let Some(sj) = j {
        let joint = &model.joints()[sj.0];
        let x = ws.pose_world[sj.0];
        for k in joint.v_offset..joint.v_offset + joint.nv {
            let m = x.act_motion(&ws.s[k]);
            let lin = m.lin + m.ang.cross(&p);
            for r in 0..3 {
                ws.jacobian[(r, k)] = m.ang[r];
                ws.jacobian[(r + 3, k)] = lin[r];
            }
        }
        j = model.segments()[sj.0].parent;
    }
    Ok(&ws.jacobian)
}

/// Every DOF's unit motion in world coordinates about the world origin, `out[k] = X_{0←i} S_k`
/// (`i` the DOF's segment; Pinocchio's "joint Jacobians"): angular part [rad/s] and the linear
/// velocity of the point at the world origin [m/s] per unit DOF velocity. The column of DOF k in
/// [`point_jacobian`] at a world point `p` that k moves is `(ω_k, v_k + ω_k × p)`, so one call
/// serves the Jacobians of every point. Requires positions from [`crate::fk_positions`] (or any
/// algorithm that computes them) at the same `q`; `out` has nv entries.
pub fn dof_motions_world(
    model: &Model,
    ws: &Workspace,
    out: &mut [Motion],
) -> Result<(), DynamicsError> {
    ws.check(model)?;
    if out.len() != model.nv() {
        return Err(DynamicsError::Dimension {
            what: "dof_motions_world output",
            expected: model.nv(),
            got: out.len(),
        });
    }
    for (j, x) in model.joints().iter().zip(&ws.pose_world) {
        let range = j.v_offset..j.v_offset + j.nv;
        for (o, s) in out[range.clone()].iter_mut().zip(&ws.s[range]) {
            *o = x.act_motion(s);
        }
    }
    Ok(())
}

/// Jacobian (6 × nv) of a named frame's origin, as [`point_jacobian`].
pub fn frame_jacobian<'w>(
    model: &Model,
    ws: &'w mut Workspace,
    frame: FrameId,
) -> Result<&'w DMatrix<f64>, DynamicsError> {
    let f =
        model.frames().get(frame.0).ok_or(DynamicsError::BadId { what: "frame", id: frame.0 })?;
    let (seg, p) = (f.segment, f.pose.trans);
    point_jacobian(model, ws, seg, &p)
}

/// `J̇(q, v) v` of a named frame: its angular acceleration and the classical acceleration of its
/// origin, world coordinates, when `a = 0` (so the frame's acceleration is `J a + J̇ v`).
/// Runs [`fk`] with `a = 0` (overwrites the workspace's kinematics).
pub fn frame_jdot_v(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    v: &[f64],
    frame: FrameId,
) -> Result<Motion, DynamicsError> {
    let zeros = std::mem::take(&mut ws.zeros);
    let r = fk(model, ws, q, v, &zeros);
    ws.zeros = zeros;
    r?;
    frame_acceleration(model, ws, frame)
}
