//! Kinetic and potential energy.

use crate::Workspace;
use exodyn_model::Model;

/// Kinetic energy [J], `T = ½ Σ v_iᵀ I_i v_i = ½ q̇ᵀ M q̇` (after [`crate::fk`]).
pub fn kinetic_energy(model: &Model, ws: &Workspace) -> f64 {
    model.segments().iter().zip(&ws.vel_local).map(|(s, v)| s.inertia.kinetic_energy(v)).sum()
}

/// Potential energy of gravity [J], `V = −Σ m_i gᵀ c_i` with the centres of mass in world
/// coordinates (zero at the world origin; after positions are computed).
pub fn potential_energy(model: &Model, ws: &Workspace) -> f64 {
    let g = model.gravity();
    model
        .segments()
        .iter()
        .zip(&ws.pose_world)
        .map(|(s, x)| -g.dot(&(x.rot.apply(&s.inertia.h) + x.trans * s.inertia.mass)))
        .sum()
}
