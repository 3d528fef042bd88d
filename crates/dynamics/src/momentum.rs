//! Spatial momentum of the whole model.

use crate::Workspace;
use exodyn_model::Model;
use exodyn_spatial::Force;

/// Spatial momentum `h = Σ X_{0←i}^* I_i v_i` in world coordinates (after [`crate::fk`]):
/// angular momentum about the world origin [kg m²/s] and linear momentum [kg m/s].
/// Its rate equals the sum of external wrenches (gravity included).
pub fn momentum(model: &Model, ws: &Workspace) -> Force {
    let mut h = Force::zero();
    for ((s, x), v) in model.segments().iter().zip(&ws.pose_world).zip(&ws.vel_local) {
        h += x.act_force(&s.inertia.mul_motion(v));
    }
    h
}
