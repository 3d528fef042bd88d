//! Lab-frame kinematics of every link: origin and centre-of-mass positions, velocities and
//! accelerations, angular velocity and acceleration (what `exodyn dyn kinematics` writes).

use crate::{DynamicsError, Workspace};
use exodyn_model::Model;
use exodyn_spatial::Vec3;

/// One link's state in the world frame, after [`crate::fk`] (accelerations without gravity).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkState {
    /// Body-frame origin (the joint's child frame origin) [m].
    pub origin: Vec3,
    /// Velocity of the origin [m/s].
    pub origin_vel: Vec3,
    /// Acceleration of the origin [m/s²] (the classical one: d/dt of `origin_vel`).
    pub origin_acc: Vec3,
    /// Centre of mass [m] (the origin for a massless link).
    pub com: Vec3,
    /// Velocity of the centre of mass [m/s].
    pub com_vel: Vec3,
    /// Acceleration of the centre of mass [m/s²].
    pub com_acc: Vec3,
    /// Angular velocity [rad/s].
    pub omega: Vec3,
    /// Angular acceleration [rad/s²].
    pub alpha: Vec3,
}

impl LinkState {
    /// All zeros (to size an output buffer).
    pub fn zero() -> Self {
        let z = Vec3::zeros();
        LinkState {
            origin: z,
            origin_vel: z,
            origin_acc: z,
            com: z,
            com_vel: z,
            com_acc: z,
            omega: z,
            alpha: z,
        }
    }
}

/// Runs [`crate::fk`] at `(q, v, a)` and writes every segment's [`LinkState`] into `out`
/// (length `model.n_segments()`), world coordinates. A body point `p` (body coordinates) has
/// velocity `R (v + ω × p)` and acceleration `R (a + α × p + ω × (v + ω × p))` from the body's
/// spatial velocity `(ω, v)` and acceleration `(α, a)`. Allocates nothing.
pub fn link_kinematics(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    out: &mut [LinkState],
) -> Result<(), DynamicsError> {
    if out.len() != model.n_segments() {
        return Err(DynamicsError::Dimension {
            what: "link states",
            expected: model.n_segments(),
            got: out.len(),
        });
    }
    crate::fk(model, ws, q, v, a)?;
    for (i, (seg, o)) in model.segments().iter().zip(out.iter_mut()).enumerate() {
        let x = ws.pose_world[i];
        let vel = ws.vel_local[i];
        let acc = ws.acc_local[i];
        let point = |p: &Vec3| {
            let vp = vel.point_velocity(p);
            let ap = acc.point_velocity(p) + vel.ang.cross(&vp);
            (x.transform_point(p), x.rot.apply(&vp), x.rot.apply(&ap))
        };
        let c = if seg.inertia.mass > 0.0 { seg.inertia.com() } else { Vec3::zeros() };
        let (origin, origin_vel, origin_acc) = point(&Vec3::zeros());
        let (com, com_vel, com_acc) = point(&c);
        *o = LinkState {
            origin,
            origin_vel,
            origin_acc,
            com,
            com_vel,
            com_acc,
            omega: x.rot.apply(&vel.ang),
            alpha: x.rot.apply(&acc.ang),
        };
    }
    Ok(())
}
