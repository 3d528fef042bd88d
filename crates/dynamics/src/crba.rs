//! Composite-rigid-body algorithm for the joint-space mass matrix (Featherstone 2008, §6.2,
//! Table 6.2).

use crate::{DynamicsError, Workspace, fk_positions};
use exodyn_model::Model;
use nalgebra::DMatrix;

/// The joint-space inertia (mass) matrix `M(q)` [kg m², kg m or kg per entry], symmetric
/// positive definite, `nv × nv`, in DOF order.
///
/// Composite inertias `I^c_p += X_{p←i}^* I^c_i X_{i←p}` (backward), then for each DOF k of
/// joint i: `F = I^c_i S_k`, `M_kl = S_lᵀ F` for the DOFs l of i and of every ancestor, `F`
/// carried up the tree by `X_{p←i}^*`.
pub fn crba<'w>(
    model: &Model,
    ws: &'w mut Workspace,
    q: &[f64],
) -> Result<&'w DMatrix<f64>, DynamicsError> {
    fk_positions(model, ws, q)?;
    let n = model.n_segments();
    for (ic, seg) in ws.ic.iter_mut().zip(model.segments()) {
        *ic = seg.inertia;
    }
    // composite inertias, leaves to root
    for i in (0..n).rev() {
        if let Some(p) = model.segments()[i].parent {
            let t = ws.ic[i].transformed(&ws.pose_parent[i]);
            ws.ic[p.0] += t;
        }
    }
    ws.mass_matrix.fill(0.0);
    for i in (0..n).rev() {
        let ji = &model.joints()[i];
        for k in ji.v_offset..ji.v_offset + ji.nv {
            // F = I^c_i S_k, in the body frame of i
            let mut f = ws.ic[i].mul_motion(&ws.s[k]);
            for l in ji.v_offset..ji.v_offset + ji.nv {
                ws.mass_matrix[(k, l)] = ws.s[l].dot(&f);
            }
            // carry F up to each ancestor j: M_kl = M_lk = S_lᵀ F
            let mut j = i;
            while let Some(p) = model.segments()[j].parent {
                f = ws.pose_parent[j].act_force(&f);
                j = p.0;
                let jj = &model.joints()[j];
                for l in jj.v_offset..jj.v_offset + jj.nv {
                    let m = ws.s[l].dot(&f);
                    ws.mass_matrix[(k, l)] = m;
                    ws.mass_matrix[(l, k)] = m;
                }
            }
        }
    }
    Ok(&ws.mass_matrix)
}
