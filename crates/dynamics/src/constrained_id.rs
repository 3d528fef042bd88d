//! Constrained inverse dynamics: joint torques and constraint forces of a measured motion.
//!
//! The equations of motion with the constraint forces, `M a + h = Sᵀ τ_a + Jᵀ λ` (S selects
//! the actuated DOFs; a floating base is unactuated), are `nv` equations in `n_a + m`
//! unknowns `x = (τ_a, λ)`, `A x = b` with `A = [Sᵀ Jᵀ]` and `b = RNEA(q, v, a)`:
//! - `n_a + m = nv` (e.g. one foot flat on a floating 2-D model): determinate, solved exactly;
//! - `n_a + m > nv` (double support): indeterminate; [`Resolution::LeastNorm`] minimises
//!   `|x|²`, [`Resolution::Weighted`] minimises `Σ w_i x_i²`:
//!   `x = W⁻¹ Aᵀ (A W⁻¹ Aᵀ)⁻¹ b`; [`Resolution::Exact`] refuses
//!   ([`DynamicsError::Indeterminate`]);
//! - [`Resolution::Measured`]: λ given (measured ground reactions), `τ = b − Jᵀ λ` on the
//!   actuated DOFs, the rest is the residual on the unactuated ones (what OpenSim's ID reports
//!   as the pelvis residuals);
//! - `n_a + m < nv`: least squares, the residual `A x − b` reported.

#![allow(clippy::needless_range_loop)] // matrix index notation
use crate::dense_lu::{lu_apply, lu_factor};
use crate::{ConstraintSet, ConstraintWorkspace, DynamicsError, Workspace, rnea};
use exodyn_model::Model;

/// How constrained inverse dynamics chooses among the solutions of an indeterminate system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Resolution<'a> {
    /// Only determinate (or overdetermined) systems; indeterminate ones are an error.
    Exact,
    /// Minimum `|x|²` over the actuated torques and constraint forces (mixed N m and N).
    LeastNorm,
    /// Minimum `Σ w_i x_i²`, one weight > 0 per unknown: the actuated DOFs in DOF order, then
    /// the constraint rows.
    Weighted(&'a [f64]),
    /// The constraint forces are known (one per row) [N or N m].
    Measured(&'a [f64]),
    /// Minimum `Σ w_i (x_i − x0_i)²`: as [`Resolution::Weighted`] about a target `x0` (e.g.
    /// measured ground reactions for the constraint rows, made consistent with the model's
    /// equations): `x = x0 + W⁻¹ Aᵀ (A W⁻¹ Aᵀ)⁻¹ (b − A x0)`.
    WeightedTarget {
        /// One weight > 0 per unknown (actuated DOFs, then constraint rows).
        weights: &'a [f64],
        /// The target `x0`, same layout.
        target: &'a [f64],
    },
}

/// Joint torques and constraint forces of the motion `(q, v, a)` under `set`; `actuated[k]`
/// says whether DOF k has an actuator. Results: [`ConstraintWorkspace::tau`] (0 on unactuated
/// DOFs), [`ConstraintWorkspace::lambda`], [`ConstraintWorkspace::residual`].
#[allow(clippy::too_many_arguments)] // model, two workspaces, set, state, actuation, choice
pub fn constrained_inverse_dynamics(
    model: &Model,
    ws: &mut Workspace,
    cws: &mut ConstraintWorkspace,
    set: &ConstraintSet,
    state: (&[f64], &[f64], &[f64]),
    actuated: &[bool],
    resolution: Resolution,
) -> Result<(), DynamicsError> {
    let (q, v, a) = state;
    let nv = cws.nv;
    if actuated.len() != nv {
        return Err(DynamicsError::Dimension {
            what: "actuated",
            expected: nv,
            got: actuated.len(),
        });
    }
    let b = rnea(model, ws, q, v, a, None)?;
    cws.b.copy_from_slice(b);
    set.evaluate(model, ws, cws, q, v)?;
    solve(cws, set, actuated, resolution, false)
}

/// The constrained inverse dynamics of the generalised forces `b` (in place of `M a + h`) with
/// the Jacobian of the last [`ConstraintSet::evaluate`] (or constrained dynamics call) at the
/// same state: the linear map from `b` to `(τ, λ)`. With `b = Y ∂π` (the regressor times a
/// parameter change) it gives the exact sensitivities of the torques to inertial parameters.
pub fn constrained_inverse_dynamics_of(
    cws: &mut ConstraintWorkspace,
    set: &ConstraintSet,
    b: &[f64],
    actuated: &[bool],
    resolution: Resolution,
) -> Result<(), DynamicsError> {
    let nv = cws.nv;
    if actuated.len() != nv || b.len() != nv {
        return Err(DynamicsError::Dimension {
            what: "b / actuated",
            expected: nv,
            got: b.len().min(actuated.len()),
        });
    }
    cws.b.copy_from_slice(b);
    solve(cws, set, actuated, resolution, false)
}

/// As [`constrained_inverse_dynamics_of`], reusing the factorisation of the last solve of this
/// workspace (same set, state, actuation and resolution weights; targets are ignored, as for a
/// sensitivity): one back-substitution per call.
pub fn constrained_inverse_dynamics_repeat(
    cws: &mut ConstraintWorkspace,
    set: &ConstraintSet,
    b: &[f64],
    actuated: &[bool],
    resolution: Resolution,
) -> Result<(), DynamicsError> {
    let nv = cws.nv;
    if actuated.len() != nv || b.len() != nv {
        return Err(DynamicsError::Dimension {
            what: "b / actuated",
            expected: nv,
            got: b.len().min(actuated.len()),
        });
    }
    if !cws.factored {
        return Err(DynamicsError::Constraint {
            set: set.name.clone(),
            message: "no factorisation to reuse (solve once first)".into(),
        });
    }
    cws.b.copy_from_slice(b);
    solve(cws, set, actuated, resolution, true)
}

fn solve(
    cws: &mut ConstraintWorkspace,
    set: &ConstraintSet,
    actuated: &[bool],
    resolution: Resolution,
    reuse: bool,
) -> Result<(), DynamicsError> {
    let (nv, m) = (cws.nv, cws.m);
    cws.cols.clear();
    cws.cols.extend((0..nv).filter(|&k| actuated[k]));
    let na = cws.cols.len();
    let unknowns = na + m;
    cws.tau.fill(0.0);
    cws.residual.fill(0.0);
    // A[(r, c)]: column c < na is the unit vector of DOF cols[c]; else J row (c − na).
    let a_rc = |cws: &ConstraintWorkspace, r: usize, c: usize| -> f64 {
        if c < na { f64::from(u8::from(cws.cols[c] == r)) } else { cws.jac[(c - na, r)] }
    };
    if let Resolution::Measured(lambda) = resolution {
        if lambda.len() != m {
            return Err(DynamicsError::Dimension {
                what: "measured constraint forces",
                expected: m,
                got: lambda.len(),
            });
        }
        cws.lambda.copy_from_slice(lambda);
        for k in 0..nv {
            let f = cws.b[k] - (0..m).map(|r| cws.jac[(r, k)] * lambda[r]).sum::<f64>();
            if actuated[k] { cws.tau[k] = f } else { cws.residual[k] = f }
        }
        return Ok(());
    }
    let mut weights_ok = true;
    let weight = |c: usize| -> f64 {
        match resolution {
            Resolution::Weighted(w) | Resolution::WeightedTarget { weights: w, .. } => w[c],
            _ => 1.0,
        }
    };
    let target = |c: usize| -> f64 {
        match resolution {
            Resolution::WeightedTarget { target, .. } => target[c],
            _ => 0.0,
        }
    };
    if let Resolution::WeightedTarget { target, .. } = resolution
        && target.len() != unknowns
    {
        return Err(DynamicsError::Dimension {
            what: "target (actuated DOFs + constraint rows)",
            expected: unknowns,
            got: target.len(),
        });
    }
    if let Resolution::Weighted(w) | Resolution::WeightedTarget { weights: w, .. } = resolution {
        if w.len() != unknowns {
            return Err(DynamicsError::Dimension {
                what: "weights (actuated DOFs + constraint rows)",
                expected: unknowns,
                got: w.len(),
            });
        }
        weights_ok = w.iter().all(|x| *x > 0.0 && x.is_finite());
    }
    if !weights_ok {
        return Err(DynamicsError::Constraint {
            set: set.name.clone(),
            message: "every weight must be finite and > 0".into(),
        });
    }
    if unknowns > nv {
        if matches!(resolution, Resolution::Exact) {
            return Err(DynamicsError::Indeterminate {
                set: set.name.clone(),
                unknowns,
                equations: nv,
            });
        }
        // (A W⁻¹ Aᵀ) y = b, x = W⁻¹ Aᵀ y
        for r in 0..nv {
            if !reuse {
                for s in 0..nv {
                    cws.kkt[(r, s)] =
                        (0..unknowns).map(|c| a_rc(cws, r, c) * a_rc(cws, s, c) / weight(c)).sum();
                }
            }
            cws.rhs[r] = cws.b[r] - (0..unknowns).map(|c| a_rc(cws, r, c) * target(c)).sum::<f64>();
        }
        factor(cws, nv, reuse, set)?;
        let (kkt, piv, rhs) = (&cws.kkt, &cws.piv, &mut cws.rhs);
        lu_apply(kkt, nv, piv, &mut rhs[..nv]);
        for c in 0..unknowns {
            let xc =
                target(c) + (0..nv).map(|r| a_rc(cws, r, c) * cws.rhs[r]).sum::<f64>() / weight(c);
            store(cws, na, c, xc);
        }
    } else {
        if unknowns == nv {
            // exact: solve A x = b directly (better conditioned than the normal equations)
            for r in 0..nv {
                if !reuse {
                    for c in 0..nv {
                        cws.kkt[(r, c)] = a_rc(cws, r, c);
                    }
                }
                cws.rhs[r] = cws.b[r];
            }
        } else {
            // overdetermined: normal equations AᵀA x = Aᵀ b
            for c in 0..unknowns {
                if !reuse {
                    for d in 0..unknowns {
                        cws.kkt[(c, d)] = (0..nv).map(|r| a_rc(cws, r, c) * a_rc(cws, r, d)).sum();
                    }
                }
                cws.rhs[c] = (0..nv).map(|r| a_rc(cws, r, c) * cws.b[r]).sum();
            }
        }
        if unknowns > 0 {
            factor(cws, unknowns, reuse, set)?;
            let (kkt, piv, rhs) = (&cws.kkt, &cws.piv, &mut cws.rhs);
            lu_apply(kkt, unknowns, piv, &mut rhs[..unknowns]);
        }
        for c in 0..unknowns {
            let xc = cws.rhs[c];
            store(cws, na, c, xc);
        }
        for r in 0..nv {
            let ax = (0..unknowns).map(|c| a_rc(cws, r, c) * cws.rhs[c]).sum::<f64>();
            cws.residual[r] = cws.b[r] - ax;
        }
    }
    Ok(())
}

/// Factorises `cws.kkt` (n × n) unless reusing the last factorisation.
fn factor(
    cws: &mut ConstraintWorkspace,
    n: usize,
    reuse: bool,
    set: &ConstraintSet,
) -> Result<(), DynamicsError> {
    if reuse {
        return Ok(());
    }
    cws.factored = false;
    if !lu_factor(&mut cws.kkt, n, &mut cws.piv) {
        return Err(DynamicsError::SingularConstraints { set: set.name.clone() });
    }
    cws.factored = true;
    Ok(())
}

fn store(cws: &mut ConstraintWorkspace, na: usize, c: usize, x: f64) {
    if c < na {
        let k = cws.cols[c];
        cws.tau[k] = x;
    } else {
        cws.lambda[c - na] = x;
    }
}
