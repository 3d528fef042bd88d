//! Bias forces: `C(q, v) v + g(q)` and its two parts, by RNEA with zero acceleration.

use crate::rnea::{check_inputs, general};
use crate::{DynamicsError, Workspace, rnea};
use exodyn_model::Model;
use exodyn_spatial::Vec3;

/// Bias forces `h(q, v) = C(q, v) v + g(q)` [N m or N per DOF]: RNEA with `a = 0`, no external
/// load (so `M a + h = τ`).
pub fn bias_forces<'w>(
    model: &Model,
    ws: &'w mut Workspace,
    q: &[f64],
    v: &[f64],
) -> Result<&'w [f64], DynamicsError> {
    let zeros = std::mem::take(&mut ws.zeros);
    let r = rnea(model, ws, q, v, &zeros, None).map(|_| ());
    ws.zeros = zeros;
    r?;
    Ok(&ws.tau)
}

/// Gravity forces `g(q) = ∂V/∂q` [N m or N per DOF]: RNEA with `v = a = 0`.
pub fn gravity_forces<'w>(
    model: &Model,
    ws: &'w mut Workspace,
    q: &[f64],
) -> Result<&'w [f64], DynamicsError> {
    let zeros = std::mem::take(&mut ws.zeros);
    let r = rnea(model, ws, q, &zeros, &zeros, None).map(|_| ());
    ws.zeros = zeros;
    r?;
    Ok(&ws.tau)
}

/// Coriolis and centrifugal forces `C(q, v) v` [N m or N per DOF]: RNEA with `a = 0` and
/// gravity switched off.
pub fn coriolis_forces<'w>(
    model: &Model,
    ws: &'w mut Workspace,
    q: &[f64],
    v: &[f64],
) -> Result<&'w [f64], DynamicsError> {
    let zeros = std::mem::take(&mut ws.zeros);
    let r = check_inputs(model, ws, q, v, &zeros, None);
    if r.is_ok() {
        general(model, ws, q, v, &zeros, None, Vec3::zeros());
    }
    ws.zeros = zeros;
    r?;
    Ok(&ws.tau)
}
