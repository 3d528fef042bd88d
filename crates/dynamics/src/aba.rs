//! Articulated-body algorithm for forward dynamics (Featherstone 2008, §7.3, Table 7.1).

use crate::error::check_len;
use crate::joint::joint_kinematics;
use crate::rnea::check_inputs;
use crate::{DynamicsError, Workspace};
use exodyn_model::Model;
use exodyn_spatial::{Force, Mat6, Motion, Pose, Vec3, Vec6};

/// Forward dynamics: the accelerations `a = M(q)⁻¹ (τ − h(q, v) + Σ J_iᵀ f_ext_i)` [rad/s² or
/// m/s² per DOF] produced by the generalised forces `tau` at `(q, v)` with external wrenches
/// `f_ext_world` (as in [`crate::rnea()`]).
///
/// Pass 1: velocities, `c_i = c_J + v_i × v_J`, `I^A_i = I_i`, `p^A_i = v_i ×* I_i v_i − f_ext`.
/// Pass 2 (leaves to root): `U = I^A S`, `D = Sᵀ U`, `u = τ − Sᵀ p^A`,
/// `I^a = I^A − U D⁻¹ Uᵀ`, `p^a = p^A + I^a c + U D⁻¹ u`, accumulated into the parent.
/// Pass 3: `a' = X_{i←p} a_p + c_i`, `q̈ = D⁻¹ (u − Uᵀ a')`, `a_i = a' + S q̈`, with `a_0 = −g`.
pub fn aba<'w>(
    model: &Model,
    ws: &'w mut Workspace,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    f_ext_world: Option<&[Force]>,
) -> Result<&'w [f64], DynamicsError> {
    check_len("tau", tau, model.nv())?;
    check_inputs(model, ws, q, v, tau, f_ext_world)?;
    let n = model.n_segments();
    // pass 1
    for (i, (j, seg)) in model.joints().iter().zip(model.segments()).enumerate() {
        let qj = &q[j.q_offset..j.q_offset + j.nq];
        let vj = &v[j.v_offset..j.v_offset + j.nv];
        let st = joint_kinematics(&j.model, qj, vj, &mut ws.s[j.v_offset..j.v_offset + j.nv]);
        let x = j.placement * st.x;
        ws.pose_parent[i] = x;
        let (pw, vp) = match seg.parent {
            Some(p) => (ws.pose_world[p.0], ws.vel_local[p.0]),
            None => (Pose::identity(), Motion::zero()),
        };
        ws.pose_world[i] = pw * x;
        let vel = x.inv_act_motion(&vp) + st.vj;
        ws.vel_local[i] = vel;
        ws.c[i] = st.cj + vel.cross_motion(&st.vj);
        ws.ia[i] = seg.inertia.to_matrix();
        let mut pa = vel.cross_force(&seg.inertia.mul_motion(&vel));
        if let Some(fe) = f_ext_world {
            pa -= ws.pose_world[i].inv_act_force(&fe[i]);
        }
        ws.pa[i] = pa.to_vec6();
    }
    // pass 2
    for i in (0..n).rev() {
        let j = &model.joints()[i];
        let nvj = j.nv;
        let o = j.v_offset;
        let ia = ws.ia[i];
        let mut d = Mat6::identity();
        for k in 0..nvj {
            // U = I^A S (S columns as 6-vectors on (ω; v))
            ws.u_cols[o + k] = ia * ws.s[o + k].to_vec6();
            ws.u[o + k] = tau[o + k] - ws.s[o + k].to_vec6().dot(&ws.pa[i]);
        }
        for k in 0..nvj {
            for l in 0..nvj {
                d[(k, l)] = ws.s[o + k].to_vec6().dot(&ws.u_cols[o + l]);
            }
        }
        let d_inv = if nvj == 0 {
            Mat6::identity()
        } else {
            match d.try_inverse() {
                Some(m) if m.iter().all(|x| x.is_finite()) => m,
                _ => return Err(DynamicsError::SingularJointInertia { joint: j.name.clone() }),
            }
        };
        ws.d_inv[i] = d_inv;
        if let Some(p) = model.segments()[i].parent {
            // I^a = I^A − U D⁻¹ Uᵀ ;  p^a = p^A + I^a c + U D⁻¹ u
            let mut ia_a = ia;
            let mut pa_a = ws.pa[i];
            for k in 0..nvj {
                let mut w = Vec6::zeros(); // (U D⁻¹)_k
                let mut du = 0.0;
                for l in 0..nvj {
                    w += ws.u_cols[o + l] * d_inv[(l, k)];
                    du += d_inv[(k, l)] * ws.u[o + l];
                }
                ia_a -= w * ws.u_cols[o + k].transpose();
                pa_a += ws.u_cols[o + k] * du;
            }
            pa_a += ia_a * ws.c[i].to_vec6();
            let x = &ws.pose_parent[i];
            // X_{p←i}^* I^a X_{i←p}
            let xf = x.force_matrix();
            let xm_inv = x.inverse().motion_matrix();
            ws.ia[p.0] += xf * ia_a * xm_inv;
            let pf = x.act_force(&Force::from_vec6(&pa_a));
            ws.pa[p.0] += pf.to_vec6();
        }
    }
    // pass 3
    let a0 = Motion::new(Vec3::zeros(), -model.gravity());
    for i in 0..n {
        let j = &model.joints()[i];
        let o = j.v_offset;
        let ap = match model.segments()[i].parent {
            Some(p) => ws.acc_local[p.0],
            None => a0,
        };
        let mut acc = ws.pose_parent[i].inv_act_motion(&ap) + ws.c[i];
        let acc6 = acc.to_vec6();
        let d_inv = ws.d_inv[i];
        for k in 0..j.nv {
            let mut qdd = 0.0;
            for l in 0..j.nv {
                qdd += d_inv[(k, l)] * (ws.u[o + l] - ws.u_cols[o + l].dot(&acc6));
            }
            ws.qdd[o + k] = qdd;
        }
        for k in 0..j.nv {
            acc += ws.s[o + k] * ws.qdd[o + k];
        }
        ws.acc_local[i] = acc;
    }
    Ok(&ws.qdd)
}
