//! Centre of mass, its velocity and its Jacobian.

use crate::{DynamicsError, Workspace, point_jacobian};
use exodyn_model::{Model, SegmentId};
use exodyn_spatial::Vec3;
use nalgebra::DMatrix;

/// Centre of mass of the whole model in world coordinates [m], `Σ m_i c_i / Σ m_i`
/// (after positions are computed). The origin for a massless model.
pub fn center_of_mass(model: &Model, ws: &Workspace) -> Vec3 {
    let mut mc = Vec3::zeros();
    let mut m = 0.0;
    for (seg, x) in model.segments().iter().zip(&ws.pose_world) {
        m += seg.inertia.mass;
        mc += x.rot.apply(&seg.inertia.h) + x.trans * seg.inertia.mass;
    }
    if m > 0.0 { mc / m } else { Vec3::zeros() }
}

/// Velocity of the centre of mass in world coordinates [m/s] (after [`crate::fk`]):
/// `Σ m_i ċ_i / Σ m_i`, with `ċ_i = R_i (v_i + ω_i × c_i)`.
pub fn com_velocity(model: &Model, ws: &Workspace) -> Vec3 {
    let mut mv = Vec3::zeros();
    let mut m = 0.0;
    for ((seg, x), v) in model.segments().iter().zip(&ws.pose_world).zip(&ws.vel_local) {
        let mi = seg.inertia.mass;
        m += mi;
        mv += x.rot.apply(&(v.lin * mi + v.ang.cross(&seg.inertia.h)));
    }
    if m > 0.0 { mv / m } else { Vec3::zeros() }
}

/// Jacobian of the centre of mass (3 × nv, world coordinates, m per unit DOF velocity):
/// `J_c = Σ m_i J_{c_i} / Σ m_i` (after positions are computed; uses the frame-Jacobian buffer).
pub fn com_jacobian<'w>(
    model: &Model,
    ws: &'w mut Workspace,
) -> Result<&'w DMatrix<f64>, DynamicsError> {
    let total = model.total_mass();
    let mut acc = std::mem::replace(&mut ws.com_jacobian, DMatrix::zeros(0, 0));
    acc.fill(0.0);
    if total > 0.0 {
        for (i, seg) in model.segments().iter().enumerate() {
            let m = seg.inertia.mass;
            if m == 0.0 {
                continue;
            }
            let c = seg.inertia.com();
            let j = point_jacobian(model, ws, SegmentId(i), &c)?;
            for r in 0..3 {
                for k in 0..j.ncols() {
                    acc[(r, k)] += m / total * j[(r + 3, k)];
                }
            }
        }
    }
    ws.com_jacobian = acc;
    Ok(&ws.com_jacobian)
}
