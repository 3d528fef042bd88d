//! Joint kinematics: for joint coordinates `q_j` and velocities `v_j`, the joint transform
//! `X_J(q)` (child joint frame in parent joint frame), the motion-subspace columns `S(q)` in the
//! child frame, the joint velocity `v_J = S v_j` and the velocity-product acceleration
//! `c_J = S̊ v_j` (Featherstone 2008, §4.4, eq. 4.18–4.20; apparent derivative in the child
//! frame).

use exodyn_model::{CustomJoint, JointModel};
use exodyn_spatial::{Mat3, Motion, Pose, Rot3, Vec3};

/// Result of [`joint_kinematics`]: `(X_J, v_J, c_J)`; S is written to the slice given.
pub(crate) struct JointState {
    pub x: Pose,
    pub vj: Motion,
    pub cj: Motion,
}

#[inline]
fn quat_rot(q: &[f64]) -> Rot3 {
    Rot3::from_quaternion(q[0], q[1], q[2], q[3])
}

/// Joint transform and motion-subspace columns (written to `s`) together, for positions-only
/// forward kinematics: a custom joint's six functions are evaluated once, in closed form
/// ([`custom_position`]), instead of once for `X_J` and again for `S`.
#[inline]
pub(crate) fn joint_transform_subspace(model: &JointModel, q: &[f64], s: &mut [Motion]) -> Pose {
    match model {
        JointModel::Custom(c) => custom_position(c, q, s),
        _ => {
            let zero = [0.0f64; 6];
            joint_kinematics(model, q, &zero[..s.len().min(6)], s).x
        }
    }
}

/// Full joint kinematics; `v` holds the joint's DOF velocities, `s` receives S's columns.
#[inline]
pub(crate) fn joint_kinematics(
    model: &JointModel,
    q: &[f64],
    v: &[f64],
    s: &mut [Motion],
) -> JointState {
    let z = Vec3::zeros();
    match model {
        JointModel::Revolute { axis } => {
            let col = Motion::new(*axis, z);
            s[0] = col;
            JointState {
                x: Pose::from_rotation(Rot3::from_axis_angle(axis, q[0])),
                vj: col * v[0],
                cj: Motion::zero(),
            }
        }
        JointModel::Prismatic { axis } => {
            let col = Motion::new(z, *axis);
            s[0] = col;
            JointState {
                x: Pose::from_translation(axis * q[0]),
                vj: col * v[0],
                cj: Motion::zero(),
            }
        }
        JointModel::Spherical => {
            s[0] = Motion::new(Vec3::x(), z);
            s[1] = Motion::new(Vec3::y(), z);
            s[2] = Motion::new(Vec3::z(), z);
            JointState {
                x: Pose::from_rotation(quat_rot(q)),
                vj: Motion::new(Vec3::new(v[0], v[1], v[2]), z),
                cj: Motion::zero(),
            }
        }
        JointModel::Free => {
            s[0] = Motion::new(z, Vec3::x());
            s[1] = Motion::new(z, Vec3::y());
            s[2] = Motion::new(z, Vec3::z());
            s[3] = Motion::new(Vec3::x(), z);
            s[4] = Motion::new(Vec3::y(), z);
            s[5] = Motion::new(Vec3::z(), z);
            JointState {
                x: Pose::new(quat_rot(&q[3..7]), Vec3::new(q[0], q[1], q[2])),
                vj: Motion::new(Vec3::new(v[3], v[4], v[5]), Vec3::new(v[0], v[1], v[2])),
                cj: Motion::zero(),
            }
        }
        JointModel::Planar => {
            // X_J = Trans(x, y) Rz(θ); S = [(0; Rᵀ e_x), (0; Rᵀ e_y), (e_z; 0)]
            let (sn, cs) = exodyn_spatial::sin_cos(q[2]);
            let ex = Vec3::new(cs, -sn, 0.0);
            let ey = Vec3::new(sn, cs, 0.0);
            s[0] = Motion::new(z, ex);
            s[1] = Motion::new(z, ey);
            s[2] = Motion::new(Vec3::z(), z);
            let lin = ex * v[0] + ey * v[1];
            // c_J = (0; −θ̇ e_z × Rᵀ(ẋ, ẏ, 0))
            let cj = Motion::new(z, Vec3::new(v[2] * lin.y, -v[2] * lin.x, 0.0));
            JointState {
                x: Pose::new(
                    Rot3::from_axis_sin_cos(&Vec3::z(), sn, cs),
                    Vec3::new(q[0], q[1], 0.0),
                ),
                vj: Motion::new(Vec3::new(0.0, 0.0, v[2]), lin),
                cj,
            }
        }
        JointModel::Fixed => {
            JointState { x: Pose::identity(), vj: Motion::zero(), cj: Motion::zero() }
        }
        JointModel::Custom(c) => custom(c, q, Some(v), s),
    }
}

/// Custom joint transform and motion subspace in closed form (positions only; same result as
/// [`custom`] without the velocity terms). With the translations `p = Σ_{k=1..3} f_k t_k` along
/// parent-frame axes and the rotations `R = R_1 R_2 R_3`, `R_k = R(r_k, f_{k+3})`:
///
/// `X_J = (R, p)`, translation column `k`: `(0; Rᵀ t_k f_k')`, rotation column `k`:
/// `((R_{k+1} ⋯ R_3)ᵀ r_k f_k'; 0)` (child frame; axes sharing a coordinate add up).
/// Axes without a coordinate whose value is 0 are skipped (no rotation evaluated).
fn custom_position(c: &CustomJoint, q: &[f64], s: &mut [Motion]) -> Pose {
    let z = Vec3::zeros();
    for col in s.iter_mut() {
        *col = Motion::zero();
    }
    let value = |ax: &exodyn_model::TransformAxis| {
        let qc = ax.coordinate.map_or(0.0, |i| q.get(i).copied().unwrap_or(0.0));
        let (f, d1, _) = ax.function.eval(qc);
        (f, d1)
    };
    let mut p = z;
    let mut dt = [0.0f64; 3];
    for (k, ax) in c.translations.iter().enumerate() {
        let (f, d1) = value(ax);
        p += ax.axis * f;
        dt[k] = d1;
    }
    // Rotations, and Q = R_{k+1} ⋯ R_3 built from the last one back.
    let mut rot = [Mat3::identity(); 3];
    let mut dr = [0.0f64; 3];
    let mut moving = [false; 3];
    for (k, ax) in c.rotations.iter().enumerate() {
        let (f, d1) = value(ax);
        dr[k] = d1;
        moving[k] = f != 0.0;
        if moving[k] {
            rot[k] = Rot3::from_axis_angle(&ax.axis, f).m;
        }
    }
    let mut tail = Mat3::identity(); // R_{k+1} ⋯ R_3
    let mut tail_identity = true;
    for k in (0..3).rev() {
        let ax = &c.rotations[k];
        if let Some(col) = ax.coordinate.and_then(|i| s.get_mut(i)) {
            let a = if tail_identity { ax.axis } else { tail.tr_mul(&ax.axis) };
            col.ang += a * dr[k];
        }
        if moving[k] {
            tail = if tail_identity { rot[k] } else { rot[k] * tail };
            tail_identity = false;
        }
    }
    for (k, ax) in c.translations.iter().enumerate() {
        if let Some(col) = ax.coordinate.and_then(|i| s.get_mut(i)) {
            let a = if tail_identity { ax.axis } else { tail.tr_mul(&ax.axis) };
            col.lin += a * dt[k];
        }
    }
    Pose::new(Rot3::from_matrix_unchecked(tail), p)
}

/// Custom joint as a chain of six elementary sub-joints (three prismatic along the translation
/// axes of the parent frame, then three revolute about the rotation axes), sub-joint k moving by
/// `θ_k = f_k(q_c)`, so `θ̇_k = f_k' q̇_c` and the velocity-product term gains `f_k'' q̇_c²`:
/// `v_k = X_{k←k−1} v_{k−1} + s_k θ̇_k`, `c_k = X_{k←k−1} c_{k−1} + s_k f_k'' q̇_c² + v_k × s_k θ̇_k`.
fn custom(c: &CustomJoint, q: &[f64], v: Option<&[f64]>, s: &mut [Motion]) -> JointState {
    let z = Vec3::zeros();
    // sub-frame poses relative to the parent joint frame, and each axis's derivative f'
    let mut sub_pose = [Pose::identity(); 6];
    let mut elem = [Motion::zero(); 6];
    let mut deriv = [(0.0f64, 0.0f64); 6];
    let mut pose = Pose::identity();
    let mut vel = Motion::zero();
    let mut cacc = Motion::zero();
    let axes = c.translations.iter().chain(c.rotations.iter());
    for (k, ax) in axes.enumerate() {
        let qc = ax.coordinate.map_or(0.0, |i| q.get(i).copied().unwrap_or(0.0));
        let (f, d1, d2) = ax.function.eval(qc);
        let (step, e) = if k < 3 {
            (Pose::from_translation(ax.axis * f), Motion::new(z, ax.axis))
        } else {
            (Pose::from_rotation(Rot3::from_axis_angle(&ax.axis, f)), Motion::new(ax.axis, z))
        };
        pose = pose * step;
        sub_pose[k] = pose;
        elem[k] = e;
        if let (Some(v), Some(i)) = (v, ax.coordinate) {
            let qd = v.get(i).copied().unwrap_or(0.0);
            let thd = d1 * qd;
            vel = step.inv_act_motion(&vel) + e * thd;
            cacc = step.inv_act_motion(&cacc) + e * (d2 * qd * qd) + vel.cross_motion(&(e * thd));
            deriv[k] = (d1, d2);
        } else {
            vel = step.inv_act_motion(&vel);
            cacc = step.inv_act_motion(&cacc);
            if ax.coordinate.is_some() {
                deriv[k] = (d1, d2);
            }
        }
    }
    for col in s.iter_mut() {
        *col = Motion::zero();
    }
    let last = pose;
    let axes = c.translations.iter().chain(c.rotations.iter());
    for (k, ax) in axes.enumerate() {
        if let Some(i) = ax.coordinate
            && let Some(col) = s.get_mut(i)
        {
            // X_{6←k} s_k f_k'
            let m = last.inv_act_motion(&sub_pose[k].act_motion(&elem[k]));
            *col += m * deriv[k].0;
        }
    }
    JointState { x: last, vj: vel, cj: cacc }
}

#[cfg(test)]
mod tests {
    use super::*;
    use exodyn_model::{AxisFunction, NaturalCubicSpline, TransformAxis};

    fn unit(x: f64, y: f64, z: f64) -> Vec3 {
        Vec3::new(x, y, z).normalize()
    }

    /// A custom joint with non-orthogonal axes, a spline, a constant non-zero axis, a fixed
    /// (zero) axis and two axes sharing coordinate 0 (as OpenSim's knee).
    fn joint() -> CustomJoint {
        let spline = NaturalCubicSpline::new(
            vec![-2.0, -1.0, 0.0, 1.0, 2.0],
            vec![0.01, -0.02, 0.0, 0.03, 0.01],
        )
        .unwrap(); // ok: test
        CustomJoint {
            rotations: [
                TransformAxis {
                    axis: unit(0.2, 0.1, 1.0),
                    coordinate: Some(0),
                    function: AxisFunction::Linear { slope: 0.9, intercept: 0.05 },
                },
                TransformAxis::fixed(Vec3::x()),
                TransformAxis {
                    axis: unit(1.0, -0.3, 0.2),
                    coordinate: Some(1),
                    function: AxisFunction::Multiplier {
                        function: Box::new(AxisFunction::identity()),
                        scale: 1.1,
                    },
                },
            ],
            translations: [
                TransformAxis {
                    axis: unit(1.0, 0.0, 0.1),
                    coordinate: Some(0),
                    function: AxisFunction::NaturalCubicSpline(spline),
                },
                TransformAxis {
                    axis: Vec3::y(),
                    coordinate: None,
                    function: AxisFunction::Constant(0.4),
                },
                TransformAxis::coordinate(unit(0.1, 0.2, 1.0), 2),
            ],
        }
    }

    #[test]
    fn closed_form_custom_joint_equals_the_sub_joint_chain() {
        let c = joint();
        for k in 0..20 {
            let t = k as f64 * 0.37;
            let q = [1.7 * t.sin(), 0.8 * (1.3 * t).cos() - 0.2, 0.05 * t - 0.3];
            let (mut s_chain, mut s_fast) = ([Motion::zero(); 3], [Motion::zero(); 3]);
            let chain = custom(&c, &q, Some(&[0.0; 3]), &mut s_chain);
            let fast = custom_position(&c, &q, &mut s_fast);
            assert!((chain.x.rot.m - fast.rot.m).norm() < 1e-14, "{:?} vs {fast:?}", chain.x);
            assert!((chain.x.trans - fast.trans).norm() < 1e-14);
            for (a, b) in s_chain.iter().zip(&s_fast) {
                assert!(
                    (a.ang - b.ang).norm() < 1e-14 && (a.lin - b.lin).norm() < 1e-14,
                    "{a:?} vs {b:?}"
                );
            }
        }
    }
}
