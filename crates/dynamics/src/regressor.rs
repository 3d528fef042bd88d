//! The inertial-parameter regressor `Y(q, v, a)` with `τ = Y π` (Atkeson, An & Hollerbach 1986;
//! Featherstone 2008 §9.3 for the spatial form).

use crate::rnea::{check_inputs, general};
use crate::{DynamicsError, Workspace};
use exodyn_model::Model;
use exodyn_spatial::SpatialInertia;
use nalgebra::DMatrix;

/// The inertial parameters `π` of the model, 10 per segment in segment order:
/// `(m, m cx, m cy, m cz, Ixx, Ixy, Ixz, Iyy, Iyz, Izz)` in the segment's body frame, the
/// inertia about the body-frame origin (kg, kg m, kg m²). Writes into `out` (length `10 n`);
/// returns false (and writes nothing) if `out` has another length.
pub fn inertial_parameters(model: &Model, out: &mut [f64]) -> bool {
    if out.len() != 10 * model.n_segments() {
        return false;
    }
    for (chunk, s) in out.chunks_exact_mut(10).zip(model.segments()) {
        chunk.copy_from_slice(&s.inertia.to_parameters());
    }
    true
}

/// The regressor `Y(q, v, a)`, `nv × 10 n`, such that RNEA without external load equals
/// `Y π` for the parameters of [`inertial_parameters`].
///
/// Segment i's net wrench `f_i = I_i a_i + v_i ×* I_i v_i` (with `a_0 = −g`) is linear in `π_i`;
/// column block i of row k (a DOF of segment i or of an ancestor j) is
/// `S_kᵀ X_{j←i}^* ∂f_i/∂π_i`.
pub fn regressor<'w>(
    model: &Model,
    ws: &'w mut Workspace,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<&'w DMatrix<f64>, DynamicsError> {
    check_inputs(model, ws, q, v, a, None)?;
    // velocities and accelerations (gravity included) of every segment
    general(model, ws, q, v, a, None, model.gravity());
    ws.regressor.fill(0.0);
    for i in 0..model.n_segments() {
        let vel = ws.vel_local[i];
        let acc = ws.acc_local[i];
        for p in 0..10 {
            let mut e = [0.0; 10];
            e[p] = 1.0;
            let ip = SpatialInertia::from_parameters(&e);
            let mut f = ip.mul_motion(&acc) + vel.cross_force(&ip.mul_motion(&vel));
            let col = 10 * i + p;
            let mut j = i;
            loop {
                let joint = &model.joints()[j];
                for k in joint.v_offset..joint.v_offset + joint.nv {
                    ws.regressor[(k, col)] = ws.s[k].dot(&f);
                }
                match model.segments()[j].parent {
                    Some(par) => {
                        f = ws.pose_parent[j].act_force(&f);
                        j = par.0;
                    }
                    None => break,
                }
            }
        }
    }
    Ok(&ws.regressor)
}

/// `Y(q, v, a) d` for a few parameter directions without the whole regressor: each direction is
/// a list of (segment index, 10 inertial-parameter changes of that segment, in
/// [`SpatialInertia::to_parameters`] order); `out[g * nv + k]` receives the generalised force of
/// DOF k for direction g [N m or N per unit of the direction]. The same forward pass as
/// [`regressor`] (gravity included), then one backward pass per (direction, segment).
pub fn regressor_times(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    directions: &[Vec<(usize, [f64; 10])>],
    out: &mut [f64],
) -> Result<(), DynamicsError> {
    check_inputs(model, ws, q, v, a, None)?;
    let nv = model.nv();
    if out.len() != directions.len() * nv {
        return Err(DynamicsError::Dimension {
            what: "regressor_times output (directions × nv)",
            expected: directions.len() * nv,
            got: out.len(),
        });
    }
    general(model, ws, q, v, a, None, model.gravity());
    out.fill(0.0);
    for (g, dir) in directions.iter().enumerate() {
        for (i, d) in dir {
            let i = *i;
            if i >= model.n_segments() {
                return Err(DynamicsError::BadId { what: "segment", id: i });
            }
            let ip = SpatialInertia::from_parameters(d);
            let (vel, acc) = (ws.vel_local[i], ws.acc_local[i]);
            let mut f = ip.mul_motion(&acc) + vel.cross_force(&ip.mul_motion(&vel));
            let mut j = i;
            loop {
                let joint = &model.joints()[j];
                for k in joint.v_offset..joint.v_offset + joint.nv {
                    out[g * nv + k] += ws.s[k].dot(&f);
                }
                match model.segments()[j].parent {
                    Some(par) => {
                        f = ws.pose_parent[j].act_force(&f);
                        j = par.0;
                    }
                    None => break,
                }
            }
        }
    }
    Ok(())
}
