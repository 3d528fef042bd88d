//! Configuration update `q ⊕ v dt` and fixed-step integrators (RK4, semi-implicit Euler) of
//! `M(q) v̇ + h(q, v) = τ(t, q, v)`, with accelerations from [`crate::aba()`].

use crate::error::check_len;
use crate::{DynamicsError, Workspace, aba};
use exodyn_model::{JointModel, Model};
use exodyn_spatial::{Motion, Pose, Rot3, Vec3};

/// `q_out = q ⊕ v dt`: moves along the joint manifolds for a time `dt` [s] at constant `v`.
/// Vector-space joints add `v dt`; a spherical joint's quaternion is right-multiplied by
/// `exp(ω dt)` (ω in the child frame); a free joint's pose by `exp(ξ dt)` of its body twist.
pub fn integrate_configuration(
    model: &Model,
    q: &[f64],
    v: &[f64],
    dt: f64,
    q_out: &mut [f64],
) -> Result<(), DynamicsError> {
    check_len("q", q, model.nq())?;
    check_len("v", v, model.nv())?;
    check_len("q_out", q_out, model.nq())?;
    for j in model.joints() {
        let (qo, vo) = (j.q_offset, j.v_offset);
        match j.model {
            JointModel::Spherical => {
                let r = Rot3::from_quaternion(q[qo], q[qo + 1], q[qo + 2], q[qo + 3]);
                let w = Vec3::new(v[vo], v[vo + 1], v[vo + 2]) * dt;
                let qn = r.compose(&Rot3::exp(&w)).to_quaternion();
                q_out[qo..qo + 4].copy_from_slice(&align(&q[qo..qo + 4], qn));
            }
            JointModel::Free => {
                let x = Pose::new(
                    Rot3::from_quaternion(q[qo + 3], q[qo + 4], q[qo + 5], q[qo + 6]),
                    Vec3::new(q[qo], q[qo + 1], q[qo + 2]),
                );
                let xi = Motion::new(
                    Vec3::new(v[vo + 3], v[vo + 4], v[vo + 5]),
                    Vec3::new(v[vo], v[vo + 1], v[vo + 2]),
                ) * dt;
                let xn = x * Pose::exp(&xi);
                q_out[qo..qo + 3].copy_from_slice(xn.trans.as_slice());
                let qn = xn.rot.to_quaternion();
                q_out[qo + 3..qo + 7].copy_from_slice(&align(&q[qo + 3..qo + 7], qn));
            }
            _ => {
                for k in 0..j.nq {
                    q_out[qo + k] = q[qo + k] + v[vo + k] * dt;
                }
            }
        }
    }
    Ok(())
}

/// Keeps the sign of the quaternion continuous with the previous one (q and −q are the same
/// rotation).
fn align(prev: &[f64], q: [f64; 4]) -> [f64; 4] {
    let dot: f64 = prev.iter().zip(&q).map(|(a, b)| a * b).sum();
    if dot < 0.0 { [-q[0], -q[1], -q[2], -q[3]] } else { q }
}

/// `q̇ = G(q) v`: the time derivative of the configuration vector. Vector-space joints: `q̇ = v`;
/// quaternions: `q̇ = ½ q ⊗ (0, ω)`; free-joint translation: `ṫ = R v_lin`.
pub fn configuration_derivative(
    model: &Model,
    q: &[f64],
    v: &[f64],
    qdot: &mut [f64],
) -> Result<(), DynamicsError> {
    check_len("q", q, model.nq())?;
    check_len("v", v, model.nv())?;
    check_len("qdot", qdot, model.nq())?;
    let quat_dot = |qq: &[f64], w: &[f64], out: &mut [f64]| {
        let (qw, qx, qy, qz) = (qq[0], qq[1], qq[2], qq[3]);
        let (wx, wy, wz) = (w[0], w[1], w[2]);
        out[0] = 0.5 * (-qx * wx - qy * wy - qz * wz);
        out[1] = 0.5 * (qw * wx + qy * wz - qz * wy);
        out[2] = 0.5 * (qw * wy + qz * wx - qx * wz);
        out[3] = 0.5 * (qw * wz + qx * wy - qy * wx);
    };
    for j in model.joints() {
        let (qo, vo) = (j.q_offset, j.v_offset);
        match j.model {
            JointModel::Spherical => {
                quat_dot(&q[qo..qo + 4], &v[vo..vo + 3], &mut qdot[qo..qo + 4])
            }
            JointModel::Free => {
                let r = Rot3::from_quaternion(q[qo + 3], q[qo + 4], q[qo + 5], q[qo + 6]);
                let t = r.apply(&Vec3::new(v[vo], v[vo + 1], v[vo + 2]));
                qdot[qo..qo + 3].copy_from_slice(t.as_slice());
                quat_dot(&q[qo + 3..qo + 7], &v[vo + 3..vo + 6], &mut qdot[qo + 3..qo + 7]);
            }
            _ => qdot[qo..qo + j.nq].copy_from_slice(&v[vo..vo + j.nv]),
        }
    }
    Ok(())
}

/// Fixed-step integrators with their stage buffers (allocated once by [`Integrator::new`]).
///
/// The torque callback `tau(t, q, v, tau_out)` gives the generalised forces at each stage.
#[derive(Debug, Clone)]
pub struct Integrator {
    qdot: [Vec<f64>; 4],
    vdot: [Vec<f64>; 4],
    q_stage: Vec<f64>,
    v_stage: Vec<f64>,
    tau: Vec<f64>,
}

impl Integrator {
    /// Buffers for `model`.
    pub fn new(model: &Model) -> Self {
        let (nq, nv) = (model.nq(), model.nv());
        Integrator {
            qdot: std::array::from_fn(|_| vec![0.0; nq]),
            vdot: std::array::from_fn(|_| vec![0.0; nv]),
            q_stage: vec![0.0; nq],
            v_stage: vec![0.0; nv],
            tau: vec![0.0; nv],
        }
    }

    /// One classical Runge–Kutta 4 step of length `dt` [s] from time `t` on
    /// `(q̇, v̇) = (G(q) v, ABA(q, v, τ))`, in place. Quaternions are integrated as 4-vectors
    /// (4th order) and renormalised after the step (a projection that keeps the order).
    #[allow(clippy::too_many_arguments)] // model, workspace, time, step, state and torque law are all distinct
    pub fn rk4_step<F>(
        &mut self,
        model: &Model,
        ws: &mut Workspace,
        t: f64,
        dt: f64,
        q: &mut [f64],
        v: &mut [f64],
        mut tau: F,
    ) -> Result<(), DynamicsError>
    where
        F: FnMut(f64, &[f64], &[f64], &mut [f64]),
    {
        check_len("q", q, model.nq())?;
        check_len("v", v, model.nv())?;
        let weights = [0.0, 0.5, 0.5, 1.0];
        #[allow(clippy::needless_range_loop)] // stage s reads stage s − 1
        for s in 0..4 {
            // stage state: y + c_s dt k_{s−1}
            if s == 0 {
                self.q_stage.copy_from_slice(q);
                self.v_stage.copy_from_slice(v);
            } else {
                let c = weights[s] * dt;
                for (k, x) in self.q_stage.iter_mut().enumerate() {
                    *x = q[k] + c * self.qdot[s - 1][k];
                }
                for (k, x) in self.v_stage.iter_mut().enumerate() {
                    *x = v[k] + c * self.vdot[s - 1][k];
                }
            }
            tau(t + weights[s] * dt, &self.q_stage, &self.v_stage, &mut self.tau);
            configuration_derivative(model, &self.q_stage, &self.v_stage, &mut self.qdot[s])?;
            let acc = aba(model, ws, &self.q_stage, &self.v_stage, &self.tau, None)?;
            self.vdot[s].copy_from_slice(acc);
        }
        for (k, x) in q.iter_mut().enumerate() {
            *x += dt / 6.0
                * (self.qdot[0][k]
                    + 2.0 * self.qdot[1][k]
                    + 2.0 * self.qdot[2][k]
                    + self.qdot[3][k]);
        }
        for (k, x) in v.iter_mut().enumerate() {
            *x += dt / 6.0
                * (self.vdot[0][k]
                    + 2.0 * self.vdot[1][k]
                    + 2.0 * self.vdot[2][k]
                    + self.vdot[3][k]);
        }
        model.normalize_q(q);
        Ok(())
    }

    /// One semi-implicit (symplectic) Euler step: `v ← v + dt ABA(q, v, τ)`, then
    /// `q ← q ⊕ v dt` on the manifold.
    #[allow(clippy::too_many_arguments)] // as rk4_step
    pub fn semi_implicit_euler_step<F>(
        &mut self,
        model: &Model,
        ws: &mut Workspace,
        t: f64,
        dt: f64,
        q: &mut [f64],
        v: &mut [f64],
        mut tau: F,
    ) -> Result<(), DynamicsError>
    where
        F: FnMut(f64, &[f64], &[f64], &mut [f64]),
    {
        check_len("q", q, model.nq())?;
        check_len("v", v, model.nv())?;
        tau(t, q, v, &mut self.tau);
        let acc = aba(model, ws, q, v, &self.tau, None)?;
        for (x, a) in v.iter_mut().zip(acc) {
            *x += dt * a;
        }
        self.q_stage.copy_from_slice(q);
        integrate_configuration(model, &self.q_stage, v, dt, q)?;
        Ok(())
    }
}
