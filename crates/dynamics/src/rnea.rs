//! Recursive Newton–Euler inverse dynamics (Featherstone 2008, §5.3, Table 5.1).

use crate::error::check_len;
use crate::joint::joint_kinematics;
use crate::{DynamicsError, Workspace};
use exodyn_model::Model;
use exodyn_spatial::{Force, Motion, Pose, Vec3};

/// Inverse dynamics `τ = M(q) a + C(q, v) v + g(q) − Σ J_iᵀ f_ext_i`: the generalised forces
/// [N m or N, per DOF] that produce the accelerations `a` at `(q, v)` with external wrenches
/// `f_ext_world` (one per segment, world coordinates, moment about the world origin; `None`:
/// no external load).
///
/// Forward pass (gravity as a base acceleration `a_0 = −g`):
/// `v_i = X_{i←p} v_p + S_i q̇_i`, `a_i = X_{i←p} a_p + S_i q̈_i + c_J + v_i × S_i q̇_i`,
/// `f_i = I_i a_i + v_i ×* I_i v_i − X_{i←0}^* f_ext_i`; backward pass: `τ_i = S_iᵀ f_i`,
/// `f_p += X_{p←i}^* f_i`. Planar models take the 3-component path (same result).
pub fn rnea<'w>(
    model: &Model,
    ws: &'w mut Workspace,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    f_ext_world: Option<&[Force]>,
) -> Result<&'w [f64], DynamicsError> {
    check_inputs(model, ws, q, v, a, f_ext_world)?;
    if let Some(mut pl) = ws.planar.take() {
        pl.rnea(model, ws, q, v, a, f_ext_world);
        ws.planar = Some(pl);
        return Ok(&ws.tau);
    }
    general(model, ws, q, v, a, f_ext_world, model.gravity());
    Ok(&ws.tau)
}

/// [`rnea`] always on the general 3D path (for tests and benchmarks of the planar fast path).
pub fn rnea_general<'w>(
    model: &Model,
    ws: &'w mut Workspace,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    f_ext_world: Option<&[Force]>,
) -> Result<&'w [f64], DynamicsError> {
    check_inputs(model, ws, q, v, a, f_ext_world)?;
    general(model, ws, q, v, a, f_ext_world, model.gravity());
    Ok(&ws.tau)
}

pub(crate) fn check_inputs(
    model: &Model,
    ws: &Workspace,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    f_ext_world: Option<&[Force]>,
) -> Result<(), DynamicsError> {
    ws.check(model)?;
    check_len("q", q, model.nq())?;
    check_len("v", v, model.nv())?;
    check_len("a", a, model.nv())?;
    if let Some(f) = f_ext_world
        && f.len() != model.n_segments()
    {
        return Err(DynamicsError::Dimension {
            what: "f_ext",
            expected: model.n_segments(),
            got: f.len(),
        });
    }
    Ok(())
}

/// The general path; writes `ws.tau` (and poses, velocities, accelerations including gravity).
pub(crate) fn general(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    f_ext_world: Option<&[Force]>,
    gravity: Vec3,
) {
    let a0 = Motion::new(Vec3::zeros(), -gravity);
    // forward pass: v_i, a_i, f_i
    for (i, (j, seg)) in model.joints().iter().zip(model.segments()).enumerate() {
        let qj = &q[j.q_offset..j.q_offset + j.nq];
        let vj = &v[j.v_offset..j.v_offset + j.nv];
        let s = &mut ws.s[j.v_offset..j.v_offset + j.nv];
        let st = joint_kinematics(&j.model, qj, vj, s);
        let x = j.placement * st.x;
        ws.pose_parent[i] = x;
        let (pw, vp, ap) = match seg.parent {
            Some(p) => (ws.pose_world[p.0], ws.vel_local[p.0], ws.acc_local[p.0]),
            None => (Pose::identity(), Motion::zero(), a0),
        };
        let vel = x.inv_act_motion(&vp) + st.vj;
        let mut acc = x.inv_act_motion(&ap) + st.cj + vel.cross_motion(&st.vj);
        for (k, col) in s.iter().enumerate() {
            acc += *col * a[j.v_offset + k];
        }
        let inertia = &seg.inertia;
        let mut f = inertia.mul_motion(&acc) + vel.cross_force(&inertia.mul_motion(&vel));
        if let Some(fe) = f_ext_world {
            let pwi = pw * x;
            f -= pwi.inv_act_force(&fe[i]);
            ws.pose_world[i] = pwi;
        } else {
            ws.pose_world[i] = pw * x;
        }
        ws.vel_local[i] = vel;
        ws.acc_local[i] = acc;
        ws.force[i] = f;
    }
    // backward pass: τ_i = S_iᵀ f_i, f_p += X_{p←i}^* f_i
    for i in (0..model.n_segments()).rev() {
        let j = &model.joints()[i];
        let f = ws.force[i];
        for k in 0..j.nv {
            ws.tau[j.v_offset + k] = ws.s[j.v_offset + k].dot(&f);
        }
        if let Some(p) = model.segments()[i].parent {
            let fp = ws.pose_parent[i].act_force(&f);
            ws.force[p.0] += fp;
        }
    }
}
