//! Dynamics of a model whose coordinates are coupled (seed 001's ARGO cable, OpenSim's
//! `CoordinateCouplerConstraint`), over its independent coordinates.
//!
//! Each coupling makes one coordinate `q_d` a function of others: linear `Σ a_k q_k = c`, or
//! `q_d = s·f(q_i)`. With `y` the independent coordinates (every DOF not dependent, in DOF order),
//! `q = φ(y)`, `q̇ = G(y) ẏ` and `q̈ = G ÿ + γ` where `γ = Ġ ẏ` (theory: docs/theory/coupling.md,
//! Eqs. C1–C5):
//! - inverse dynamics: `τ_y = Gᵀ τ(q, q̇, q̈)` (C3), the generalised forces conjugate to `ẏ`
//!   (virtual power `τ_yᵀ ẏ = τᵀ q̇`); the full `τ` at each dependent DOF is the share the
//!   coupling's mechanism carries (for the ARGO, the cable's moment);
//! - forward dynamics: `(Gᵀ M G) ÿ = τ_y − Gᵀ (h + M γ)` (C4), with `h = C q̇ + g`; the
//!   coupling holds exactly at every state, since the dependent coordinates are computed.

use crate::{DynamicsError, Workspace, crba, rnea};
use exodyn_model::{AxisFunction, CouplingLaw, CouplingSpec, Model};
use exodyn_spatial::Force;
use nalgebra::{DMatrix, DVector};

/// A coupling resolved to DOF indices (for couplable joints the coordinate and DOF index agree
/// up to the joint's offsets).
#[derive(Debug, Clone)]
struct Resolved {
    /// Dependent coordinate: (q index, DOF index).
    dep: (usize, usize),
    law: ResolvedLaw,
}

#[derive(Debug, Clone)]
enum ResolvedLaw {
    /// `q_d = (c − Σ_{k≠d} a_k q_k) / a_d`: stored as `q_d = c' + Σ w_k q_k`.
    Linear { weights: Vec<(usize, usize, f64)>, offset: f64 },
    /// `q_d = s·f(q_i)`.
    Function { ind: (usize, usize), function: AxisFunction, scale: f64 },
}

/// A model's couplings resolved against it, with buffers for coupled dynamics. Build once per
/// model ([`CoupledModel::new`]); the methods allocate nothing.
#[derive(Debug, Clone)]
pub struct CoupledModel {
    couplings: Vec<Resolved>,
    names: Vec<String>,
    independent: Vec<usize>,
    dependent: Vec<usize>,
    is_dependent: Vec<bool>,
    g: DMatrix<f64>,
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    tau_y: Vec<f64>,
    share: Vec<f64>,
    m_y: DMatrix<f64>,
    mg: DMatrix<f64>,
    rhs: DVector<f64>,
    ydd: Vec<f64>,
    /// RK4 stages: independent rates (ẏ, ÿ) at each of the 4 stages, the stage state, torques.
    stage_yd: [Vec<f64>; 4],
    stage_ydd: [Vec<f64>; 4],
    stage_q: Vec<f64>,
    stage_v: Vec<f64>,
    stage_tau: Vec<f64>,
}

fn err(message: String) -> DynamicsError {
    DynamicsError::Coupling { message }
}

/// `(q index, DOF index)` of a coordinate of a joint whose coordinates and DOFs correspond
/// one to one (revolute, prismatic, universal, planar, custom).
fn indices(model: &Model, coupling: &str, name: &str) -> Result<(usize, usize), DynamicsError> {
    let qi = model.q_index(name).ok_or_else(|| {
        err(format!(
            "coupling `{coupling}` names coordinate `{name}`, which is not in model `{}` (coordinates: {})",
            model.name(),
            model.q_names().join(", ")
        ))
    })?;
    let joint =
        model.joints().iter().find(|j| qi >= j.q_offset && qi < j.q_offset + j.nq).ok_or_else(
            || err(format!("coupling `{coupling}`: coordinate `{name}` has no joint")),
        )?;
    if joint.nq != joint.nv {
        return Err(err(format!(
            "coupling `{coupling}`: coordinate `{name}` belongs to joint `{}`, whose coordinates are a quaternion; only coordinates of revolute, prismatic, universal, planar and custom joints can be coupled",
            joint.name
        )));
    }
    Ok((qi, joint.v_offset + (qi - joint.q_offset)))
}

impl CoupledModel {
    /// Resolves `couplings` against `model`. Errors name the coupling and the coordinate: an
    /// unknown coordinate, a quaternion coordinate, a zero coefficient on the dependent
    /// coordinate, a coordinate that two couplings make dependent, or a coupling that depends on
    /// another's dependent coordinate (chains are not resolved).
    pub fn new(model: &Model, couplings: &[CouplingSpec]) -> Result<CoupledModel, DynamicsError> {
        let nv = model.nv();
        let mut resolved = Vec::with_capacity(couplings.len());
        let mut is_dependent = vec![false; nv];
        for c in couplings {
            let dep = indices(model, &c.name, &c.dependent)?;
            if is_dependent[dep.1] {
                return Err(err(format!(
                    "coordinate `{}` is the dependent coordinate of two couplings (the second is `{}`)",
                    c.dependent, c.name
                )));
            }
            is_dependent[dep.1] = true;
            let law = match &c.law {
                CouplingLaw::Linear { terms, constant } => {
                    let a_dep = terms
                        .iter()
                        .find(|(n, _)| *n == c.dependent)
                        .map(|(_, a)| *a)
                        .filter(|a| a.is_finite() && *a != 0.0)
                        .ok_or_else(|| {
                            err(format!(
                                "coupling `{}`: the dependent coordinate `{}` needs a non-zero coefficient among its terms",
                                c.name, c.dependent
                            ))
                        })?;
                    let mut weights = Vec::with_capacity(terms.len());
                    for (n, a) in terms.iter().filter(|(n, _)| *n != c.dependent) {
                        let (qi, vi) = indices(model, &c.name, n)?;
                        if !a.is_finite() {
                            return Err(err(format!(
                                "coupling `{}`: coefficient of `{n}` is {a}",
                                c.name
                            )));
                        }
                        weights.push((qi, vi, -a / a_dep));
                    }
                    ResolvedLaw::Linear { weights, offset: constant / a_dep }
                }
                CouplingLaw::Function { independent, function, scale } => ResolvedLaw::Function {
                    ind: indices(model, &c.name, independent)?,
                    function: function.clone(),
                    scale: *scale,
                },
            };
            resolved.push(Resolved { dep, law });
        }
        for (c, r) in couplings.iter().zip(&resolved) {
            let uses = |vi: usize| is_dependent[vi];
            let chained = match &r.law {
                ResolvedLaw::Linear { weights, .. } => weights.iter().any(|w| uses(w.1)),
                ResolvedLaw::Function { ind, .. } => uses(ind.1),
            };
            if chained {
                return Err(err(format!(
                    "coupling `{}` depends on a coordinate another coupling makes dependent; write it in terms of independent coordinates",
                    c.name
                )));
            }
        }
        let independent: Vec<usize> = (0..nv).filter(|&i| !is_dependent[i]).collect();
        let dependent: Vec<usize> = (0..nv).filter(|&i| is_dependent[i]).collect();
        let ny = independent.len();
        let mut g = DMatrix::zeros(nv, ny);
        for (col, &i) in independent.iter().enumerate() {
            g[(i, col)] = 1.0;
        }
        Ok(CoupledModel {
            couplings: resolved,
            names: couplings.iter().map(|c| c.name.clone()).collect(),
            independent,
            dependent,
            is_dependent,
            g,
            q: vec![0.0; model.nq()],
            v: vec![0.0; nv],
            a: vec![0.0; nv],
            tau_y: vec![0.0; ny],
            share: Vec::with_capacity(nv),
            m_y: DMatrix::zeros(ny, ny),
            mg: DMatrix::zeros(nv, ny),
            rhs: DVector::zeros(ny),
            ydd: vec![0.0; ny],
            stage_yd: std::array::from_fn(|_| vec![0.0; ny]),
            stage_ydd: std::array::from_fn(|_| vec![0.0; ny]),
            stage_q: vec![0.0; model.nq()],
            stage_v: vec![0.0; nv],
            stage_tau: vec![0.0; ny],
        })
    }

    /// The couplings' names, in the order given.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// DOF indices of the independent coordinates (every DOF no coupling makes dependent), in
    /// DOF order: the order of `τ_y` and `ÿ`.
    pub fn independent_dofs(&self) -> &[usize] {
        &self.independent
    }

    /// DOF indices of the dependent coordinates, in DOF order.
    pub fn dependent_dofs(&self) -> &[usize] {
        &self.dependent
    }

    /// True when DOF `i` is dependent.
    pub fn is_dependent(&self, dof: usize) -> bool {
        self.is_dependent.get(dof).copied().unwrap_or(false)
    }

    /// Overwrites the dependent coordinates of `q` (length nq) from its independent ones.
    pub fn complete_positions(&self, q: &mut [f64]) {
        complete_pos(&self.couplings, q);
    }

    /// Overwrites the dependent entries of `v` (length nv) with `G ẏ` at `q`.
    pub fn complete_velocities(&self, q: &[f64], v: &mut [f64]) {
        complete_vel(&self.couplings, q, v);
    }

    /// Overwrites the dependent entries of `a` (length nv) with `G ÿ + Ġ ẏ` at `(q, v)`.
    pub fn complete_accelerations(&self, q: &[f64], v: &[f64], a: &mut [f64]) {
        complete_acc(&self.couplings, q, v, a);
    }

    /// `G(q) = ∂q/∂y` (nv × ny): identity rows at the independent DOFs, the law's partial
    /// derivatives at the dependent ones.
    pub fn jacobian(&mut self, q: &[f64]) -> &DMatrix<f64> {
        fill_jacobian(&self.couplings, &self.independent, q, &mut self.g);
        &self.g
    }

    /// Coupled inverse dynamics. `q`, `v`, `a` are full-length (nq, nv, nv); their dependent
    /// entries are ignored and recomputed from the independent ones. Returns
    /// `(τ_y, share)`: `τ_y = Gᵀ τ` [N m or N] per independent DOF (in
    /// [`CoupledModel::independent_dofs`] order), and `share`, the full `τ` at each dependent DOF
    /// (in [`CoupledModel::dependent_dofs`] order): what the coupling's mechanism transmits.
    pub fn inverse_dynamics(
        &mut self,
        model: &Model,
        ws: &mut Workspace,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        f_ext_world: Option<&[Force]>,
    ) -> Result<(&[f64], &[f64]), DynamicsError> {
        self.complete_state(model, q, v, Some(a))?;
        let tau = rnea(model, ws, &self.q, &self.v, &self.a, f_ext_world)?;
        fill_jacobian(&self.couplings, &self.independent, &self.q, &mut self.g);
        for (col, t) in self.tau_y.iter_mut().enumerate() {
            *t = (0..tau.len()).map(|r| self.g[(r, col)] * tau[r]).sum();
        }
        self.share.clear();
        self.share.extend(self.dependent.iter().map(|&d| tau[d]));
        Ok((&self.tau_y, &self.share))
    }

    /// Coupled forward dynamics: the independent accelerations `ÿ` [rad/s² or m/s², in
    /// [`CoupledModel::independent_dofs`] order] under the generalised forces `tau_y` (length ny,
    /// conjugate to `ẏ`) at `(q, v)` (full length; dependent entries recomputed), from
    /// `(Gᵀ M G) ÿ = τ_y − Gᵀ (h + M γ)`. Errors when the reduced mass matrix is singular.
    pub fn forward_dynamics(
        &mut self,
        model: &Model,
        ws: &mut Workspace,
        q: &[f64],
        v: &[f64],
        tau_y: &[f64],
        f_ext_world: Option<&[Force]>,
    ) -> Result<&[f64], DynamicsError> {
        let ny = self.independent.len();
        crate::error::check_len("tau", tau_y, ny)?;
        // γ = Ġ ẏ: the dependent accelerations when ÿ = 0; then h + M γ = rnea(q, v, γ)
        self.complete_state(model, q, v, None)?;
        let h = rnea(model, ws, &self.q, &self.v, &self.a, f_ext_world)?;
        fill_jacobian(&self.couplings, &self.independent, &self.q, &mut self.g);
        for (col, t) in tau_y.iter().enumerate() {
            self.rhs[col] = t - (0..h.len()).map(|r| self.g[(r, col)] * h[r]).sum::<f64>();
        }
        let m = crba(model, ws, &self.q)?;
        self.mg.gemm(1.0, m, &self.g, 0.0);
        self.m_y.gemm_tr(1.0, &self.g, &self.mg, 0.0);
        // Cholesky in place on m_y (symmetric positive definite when every DOF moves a mass)
        if !cholesky_solve(&mut self.m_y, &mut self.rhs) {
            return Err(err(
                "the coupled model's reduced mass matrix GᵀMG is singular (hint: give every moving segment a mass)".into(),
            ));
        }
        self.ydd.copy_from_slice(self.rhs.as_slice());
        Ok(&self.ydd)
    }

    /// One classical Runge–Kutta 4 step of length `dt` [s] from time `t` of the coupled
    /// dynamics over the independent coordinates, in place on the full `q` and `v` (their
    /// dependent entries are recomputed, so the couplings hold exactly at every step). The
    /// callback `tau_y(t, q, v, out)` gives the independent generalised forces at each stage.
    /// Models with quaternion coordinates (spherical or free joints) are refused: their
    /// configuration rate is not `v`.
    #[allow(clippy::too_many_arguments)] // model, workspace, time, step, state and torque law are all distinct
    pub fn rk4_step<F>(
        &mut self,
        model: &Model,
        ws: &mut Workspace,
        t: f64,
        dt: f64,
        q: &mut [f64],
        v: &mut [f64],
        mut tau_y: F,
    ) -> Result<(), DynamicsError>
    where
        F: FnMut(f64, &[f64], &[f64], &mut [f64]),
    {
        if model.nq() != model.nv() {
            return Err(err(format!(
                "model `{}` has quaternion coordinates (nq {} ≠ nv {}); coupled RK4 integrates coordinates as v",
                model.name(),
                model.nq(),
                model.nv()
            )));
        }
        crate::error::check_len("q", q, model.nq())?;
        crate::error::check_len("v", v, model.nv())?;
        complete_pos(&self.couplings, q);
        complete_vel(&self.couplings, q, v);
        let ny = self.independent.len();
        const C: [f64; 4] = [0.0, 0.5, 0.5, 1.0];
        for (k, &ck) in C.iter().enumerate() {
            self.stage_q.copy_from_slice(q);
            self.stage_v.copy_from_slice(v);
            if k > 0 {
                for (j, &d) in self.independent.iter().enumerate() {
                    self.stage_q[d] += ck * dt * self.stage_yd[k - 1][j];
                    self.stage_v[d] += ck * dt * self.stage_ydd[k - 1][j];
                }
            }
            complete_pos(&self.couplings, &mut self.stage_q);
            complete_vel(&self.couplings, &self.stage_q, &mut self.stage_v);
            let mut tau = std::mem::take(&mut self.stage_tau);
            tau_y(t + ck * dt, &self.stage_q, &self.stage_v, &mut tau);
            let (sq, sv) = (std::mem::take(&mut self.stage_q), std::mem::take(&mut self.stage_v));
            let r = self.forward_dynamics(model, ws, &sq, &sv, &tau, None).map(|_| ());
            self.stage_q = sq;
            self.stage_v = sv;
            self.stage_tau = tau;
            r?;
            for j in 0..ny {
                self.stage_yd[k][j] = self.stage_v[self.independent[j]];
                self.stage_ydd[k][j] = self.ydd[j];
            }
        }
        for (j, &d) in self.independent.iter().enumerate() {
            let w = |x: &[Vec<f64>; 4]| (x[0][j] + 2.0 * x[1][j] + 2.0 * x[2][j] + x[3][j]) / 6.0;
            q[d] += dt * w(&self.stage_yd);
            v[d] += dt * w(&self.stage_ydd);
        }
        complete_pos(&self.couplings, q);
        complete_vel(&self.couplings, q, v);
        Ok(())
    }

    /// Copies `(q, v, a)` into the buffers (`a = None`: zero independent accelerations) and
    /// completes them.
    fn complete_state(
        &mut self,
        model: &Model,
        q: &[f64],
        v: &[f64],
        a: Option<&[f64]>,
    ) -> Result<(), DynamicsError> {
        crate::error::check_len("q", q, model.nq())?;
        crate::error::check_len("v", v, model.nv())?;
        if let Some(a) = a {
            crate::error::check_len("a", a, model.nv())?;
        }
        if self.q.len() != model.nq() || self.v.len() != model.nv() {
            return Err(err(format!(
                "these couplings were resolved for another model (nq {}, nv {}), not `{}`",
                self.q.len(),
                self.v.len(),
                model.name()
            )));
        }
        self.q.copy_from_slice(q);
        complete_pos(&self.couplings, &mut self.q);
        self.v.copy_from_slice(v);
        complete_vel(&self.couplings, &self.q, &mut self.v);
        match a {
            Some(a) => self.a.copy_from_slice(a),
            None => self.a.fill(0.0),
        }
        complete_acc(&self.couplings, &self.q, &self.v, &mut self.a);
        Ok(())
    }
}

fn complete_pos(couplings: &[Resolved], q: &mut [f64]) {
    for c in couplings {
        q[c.dep.0] = match &c.law {
            ResolvedLaw::Linear { weights, offset } => {
                offset + weights.iter().map(|&(qi, _, w)| w * q[qi]).sum::<f64>()
            }
            ResolvedLaw::Function { ind, function, scale } => scale * function.eval(q[ind.0]).0,
        };
    }
}

fn complete_vel(couplings: &[Resolved], q: &[f64], v: &mut [f64]) {
    for c in couplings {
        v[c.dep.1] = match &c.law {
            ResolvedLaw::Linear { weights, .. } => {
                weights.iter().map(|&(_, vi, w)| w * v[vi]).sum::<f64>()
            }
            ResolvedLaw::Function { ind, function, scale } => {
                scale * function.eval(q[ind.0]).1 * v[ind.1]
            }
        };
    }
}

fn fill_jacobian(couplings: &[Resolved], independent: &[usize], q: &[f64], g: &mut DMatrix<f64>) {
    for c in couplings {
        let row = c.dep.1;
        for col in 0..independent.len() {
            g[(row, col)] = 0.0;
        }
        match &c.law {
            ResolvedLaw::Linear { weights, .. } => {
                for &(_, vi, w) in weights {
                    if let Ok(col) = independent.binary_search(&vi) {
                        g[(row, col)] += w;
                    }
                }
            }
            ResolvedLaw::Function { ind, function, scale } => {
                if let Ok(col) = independent.binary_search(&ind.1) {
                    g[(row, col)] = scale * function.eval(q[ind.0]).1;
                }
            }
        }
    }
}

/// Solves `A x = b` for symmetric positive definite `A` by Cholesky in place (`A` overwritten by
/// its factor, `b` by `x`); false when `A` is not positive definite.
fn cholesky_solve(a: &mut DMatrix<f64>, b: &mut DVector<f64>) -> bool {
    let n = a.nrows();
    for j in 0..n {
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= a[(j, k)] * a[(j, k)];
        }
        if d.is_nan() || d <= 1e-14 * (1.0 + a[(j, j)].abs()) {
            return false;
        }
        let d = d.sqrt();
        a[(j, j)] = d;
        for i in j + 1..n {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= a[(i, k)] * a[(j, k)];
            }
            a[(i, j)] = s / d;
        }
    }
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= a[(i, k)] * b[k];
        }
        b[i] = s / a[(i, i)];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= a[(k, i)] * b[k];
        }
        b[i] = s / a[(i, i)];
    }
    true
}

fn complete_acc(couplings: &[Resolved], q: &[f64], v: &[f64], a: &mut [f64]) {
    for c in couplings {
        a[c.dep.1] = match &c.law {
            ResolvedLaw::Linear { weights, .. } => {
                weights.iter().map(|&(_, vi, w)| w * a[vi]).sum::<f64>()
            }
            ResolvedLaw::Function { ind, function, scale } => {
                let (_, d1, d2) = function.eval(q[ind.0]);
                scale * (d1 * a[ind.1] + d2 * v[ind.1] * v[ind.1])
            }
        };
    }
}
