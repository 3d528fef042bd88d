//! Constrained forward dynamics by the KKT system, with Baumgarte stabilisation of drift, and
//! the projection of a state onto the constraint manifold.
//!
//! ```text
//! [ M  Jᵀ ] [  a ]   [ τ − h                              ]
//! [ J  0  ] [ −λ ] = [ −J̇v − 2α (J v) − β² φ              ]
//! ```
//! (`M a + h = τ + Jᵀ λ`, `φ̈ + 2α φ̇ + β² φ = 0`; α = β = 0 is the exact index-1 system).

#![allow(clippy::needless_range_loop)] // matrix index notation
use crate::dense_lu::lu_solve;
use crate::{ConstraintSet, ConstraintWorkspace, DynamicsError, Workspace, bias_forces, crba};
use exodyn_model::Model;

/// Baumgarte gains: `φ̈ + 2 alpha φ̇ + beta² φ = 0` [1/s]. `alpha = beta = 0`: none.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Baumgarte {
    /// Velocity gain α [1/s].
    pub alpha: f64,
    /// Position gain β [1/s].
    pub beta: f64,
}

impl Baumgarte {
    /// No stabilisation.
    pub const NONE: Baumgarte = Baumgarte { alpha: 0.0, beta: 0.0 };
}

/// Accelerations `a` and constraint forces `λ` at `(q, v, τ)` under `set`; results in
/// [`ConstraintWorkspace::acceleration`] and [`ConstraintWorkspace::lambda`].
#[allow(clippy::too_many_arguments)] // model, two workspaces, the set, state, torque, gains
pub fn constrained_forward_dynamics(
    model: &Model,
    ws: &mut Workspace,
    cws: &mut ConstraintWorkspace,
    set: &ConstraintSet,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
    gains: Baumgarte,
) -> Result<(), DynamicsError> {
    crate::error::check_len("tau", tau, model.nv())?;
    set.evaluate(model, ws, cws, q, v)?;
    let (nv, m) = (cws.nv, cws.m);
    let h = bias_forces(model, ws, q, v)?;
    for k in 0..nv {
        cws.rhs[k] = tau[k] - h[k];
    }
    let mm = crba(model, ws, q)?;
    let n = nv + m;
    for i in 0..nv {
        for j in 0..nv {
            cws.kkt[(i, j)] = mm[(i, j)];
        }
    }
    for r in 0..m {
        let mut jv = 0.0;
        for k in 0..nv {
            let x = cws.jac[(r, k)];
            cws.kkt[(nv + r, k)] = x;
            cws.kkt[(k, nv + r)] = x;
            jv += x * v[k];
        }
        for c in 0..m {
            cws.kkt[(nv + r, nv + c)] = 0.0;
        }
        cws.rhs[nv + r] =
            -cws.jdv[r] - 2.0 * gains.alpha * jv - gains.beta * gains.beta * cws.phi[r];
    }
    cws.factored = false;
    if !lu_solve(&mut cws.kkt, n, &mut cws.piv, &mut cws.rhs[..n]) {
        return Err(DynamicsError::SingularConstraints { set: set.name.clone() });
    }
    cws.acc.copy_from_slice(&cws.rhs[..nv]);
    for r in 0..m {
        cws.lambda[r] = -cws.rhs[nv + r];
    }
    Ok(())
}

/// Projects `(q, v)` onto the constraint manifold: Gauss–Newton steps
/// `q ← q − Jᵀ (J Jᵀ)⁻¹ φ` until `|φ|∞ < tol` (at most `max_iter`), then the velocity
/// `v ← v − Jᵀ (J Jᵀ)⁻¹ J v`. For models whose q and v have the same layout (no quaternions).
#[allow(clippy::too_many_arguments)]
pub fn project_state(
    model: &Model,
    ws: &mut Workspace,
    cws: &mut ConstraintWorkspace,
    set: &ConstraintSet,
    q: &mut [f64],
    v: &mut [f64],
    tol: f64,
    max_iter: usize,
) -> Result<(), DynamicsError> {
    if model.nq() != model.nv() {
        return Err(DynamicsError::Constraint {
            set: set.name.clone(),
            message:
                "state projection needs q and v of the same layout (no spherical or free joints)"
                    .into(),
        });
    }
    let (nv, m) = (cws.nv, cws.m);
    // `position`: one Gauss–Newton step on q; else the velocity projection.
    let step = |cws: &mut ConstraintWorkspace, x: &mut [f64], position: bool, vv: &[f64]| {
        for r in 0..m {
            for c in 0..m {
                cws.kkt[(r, c)] = (0..nv).map(|k| cws.jac[(r, k)] * cws.jac[(c, k)]).sum();
            }
            cws.rhs[r] =
                if position { cws.phi[r] } else { (0..nv).map(|k| cws.jac[(r, k)] * vv[k]).sum() };
        }
        cws.factored = false;
        if !lu_solve(&mut cws.kkt, m, &mut cws.piv, &mut cws.rhs[..m]) {
            return Err(DynamicsError::SingularConstraints { set: set.name.clone() });
        }
        for k in 0..nv {
            x[k] -= (0..m).map(|r| cws.jac[(r, k)] * cws.rhs[r]).sum::<f64>();
        }
        Ok(())
    };
    for _ in 0..max_iter {
        set.evaluate(model, ws, cws, q, v)?;
        if cws.phi.iter().all(|p| p.abs() < tol) {
            break;
        }
        let vv = v.to_vec();
        step(cws, q, true, &vv)?;
    }
    set.evaluate(model, ws, cws, q, v)?;
    let vv = v.to_vec();
    step(cws, v, false, &vv)?;
    Ok(())
}
