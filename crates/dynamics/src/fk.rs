//! Forward kinematics: segment and frame poses, spatial velocities and accelerations.

use crate::error::check_len;
use crate::joint::{joint_kinematics, joint_transform_subspace};
use crate::{DynamicsError, Workspace};
use exodyn_model::{FrameId, Model, SegmentId};
use exodyn_spatial::{Motion, Pose};

/// Positions only: fills `pose_parent`, `pose_world` and the motion subspaces.
///
/// `parent_X_i = placement_i · X_J(q_i)`, `world_X_i = world_X_parent · parent_X_i`.
pub fn fk_positions(model: &Model, ws: &mut Workspace, q: &[f64]) -> Result<(), DynamicsError> {
    ws.check(model)?;
    check_len("q", q, model.nq())?;
    for (i, (j, seg)) in model.joints().iter().zip(model.segments()).enumerate() {
        let qj = &q[j.q_offset..j.q_offset + j.nq];
        let xj = joint_transform_subspace(&j.model, qj, &mut ws.s[j.v_offset..j.v_offset + j.nv]);
        let x = crate::workspace::place(ws.pure_translation[i], &j.placement, &xj);
        ws.pose_parent[i] = x;
        ws.pose_world[i] = match seg.parent {
            Some(p) => ws.pose_world[p.0] * x,
            None => x,
        };
    }
    Ok(())
}

/// Full forward kinematics at `(q, v, a)`: poses, and body-frame spatial velocities
/// `v_i = X_{i←p} v_p + S_i v_i` and accelerations (without gravity)
/// `a_i = X_{i←p} a_p + S_i a_i + c_J + v_i × v_J` (Featherstone eq. 5.7–5.8).
pub fn fk(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<(), DynamicsError> {
    ws.check(model)?;
    check_len("q", q, model.nq())?;
    check_len("v", v, model.nv())?;
    check_len("a", a, model.nv())?;
    for (i, (j, seg)) in model.joints().iter().zip(model.segments()).enumerate() {
        let qj = &q[j.q_offset..j.q_offset + j.nq];
        let vj = &v[j.v_offset..j.v_offset + j.nv];
        let s = &mut ws.s[j.v_offset..j.v_offset + j.nv];
        let st = joint_kinematics(&j.model, qj, vj, s);
        let x = crate::workspace::place(ws.pure_translation[i], &j.placement, &st.x);
        ws.pose_parent[i] = x;
        let (pw, vp, ap) = match seg.parent {
            Some(p) => (ws.pose_world[p.0], ws.vel_local[p.0], ws.acc_local[p.0]),
            None => (Pose::identity(), Motion::zero(), Motion::zero()),
        };
        ws.pose_world[i] = pw * x;
        let vel = x.inv_act_motion(&vp) + st.vj;
        let mut acc = x.inv_act_motion(&ap) + st.cj + vel.cross_motion(&st.vj);
        for (k, col) in s.iter().enumerate() {
            acc += *col * a[j.v_offset + k];
        }
        ws.vel_local[i] = vel;
        ws.acc_local[i] = acc;
    }
    Ok(())
}

/// `world_X_body` of a segment (after [`fk_positions`] or [`fk`]).
pub fn segment_pose(ws: &Workspace, segment: SegmentId) -> Result<Pose, DynamicsError> {
    ws.pose_world
        .get(segment.0)
        .copied()
        .ok_or(DynamicsError::BadId { what: "segment", id: segment.0 })
}

fn frame_of(model: &Model, frame: FrameId) -> Result<&exodyn_model::Frame, DynamicsError> {
    model.frames().get(frame.0).ok_or(DynamicsError::BadId { what: "frame", id: frame.0 })
}

/// `world_X_frame` of a named frame (after [`fk_positions`] or [`fk`]); position in m.
pub fn frame_pose(model: &Model, ws: &Workspace, frame: FrameId) -> Result<Pose, DynamicsError> {
    let f = frame_of(model, frame)?;
    Ok(ws.pose_world[f.segment.0] * f.pose)
}

/// Velocity of a frame (after [`fk`]): angular velocity [rad/s] and the linear velocity of its
/// origin [m/s], both in world coordinates ("local world aligned").
pub fn frame_velocity(
    model: &Model,
    ws: &Workspace,
    frame: FrameId,
) -> Result<Motion, DynamicsError> {
    let f = frame_of(model, frame)?;
    let i = f.segment.0;
    let v = ws.vel_local[i];
    let r = &ws.pose_world[i].rot;
    let p = f.pose.trans;
    Ok(Motion::new(r.apply(&v.ang), r.apply(&v.point_velocity(&p))))
}

/// Acceleration of a frame (after [`fk`]): angular acceleration [rad/s²] and the classical
/// (not spatial) linear acceleration of its origin [m/s²], world coordinates:
/// `a_p = a_o + ω̇ × p + ω × (v_o + ω × p)` (body terms, then rotated to the world).
pub fn frame_acceleration(
    model: &Model,
    ws: &Workspace,
    frame: FrameId,
) -> Result<Motion, DynamicsError> {
    let f = frame_of(model, frame)?;
    let i = f.segment.0;
    let v = ws.vel_local[i];
    let a = ws.acc_local[i];
    let r = &ws.pose_world[i].rot;
    let p = f.pose.trans;
    let lin = a.point_velocity(&p) + v.ang.cross(&v.point_velocity(&p));
    Ok(Motion::new(r.apply(&a.ang), r.apply(&lin)))
}
