//! Segment velocities and accelerations from sampled poses by compact central differences
//! (theory Eqs. D3–D5), all on the same three-frame stencil:
//! `a_k = (x_{k+1} − 2x_k + x_{k−1}) / Δt²`; over each interval the spatial angular velocity
//! `ω_{k+½} = log(R_{k+1} R_kᵀ) / Δt` (exact for a constant rate between frames);
//! `ω_k = (ω_{k−½} + ω_{k+½}) / 2`, `α_k = (ω_{k+½} − ω_{k−½}) / Δt`. Errors are O(Δt²).
//! Using one stencil for every quantity keeps them consistent where the motion changes fast
//! (heel strike); see [`crate::load_matching`] for the matching step on the external loads.
//! The first and last frames are extrapolated and less accurate: drop them when comparing.
//! Filter before differentiating (exodyn-signal): differences amplify noise.

use nalgebra::{Matrix3, Rotation3, Vector3};

use crate::KineticsError;

/// Per-frame segment kinematics in the lab frame.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SegmentKinematics {
    /// Centre of mass acceleration [m/s²].
    pub com_acceleration: Vec<Vector3<f64>>,
    /// Angular velocity [rad/s].
    pub angular_velocity: Vec<Vector3<f64>>,
    /// Angular acceleration [rad/s²].
    pub angular_acceleration: Vec<Vector3<f64>>,
}

/// Spatial angular velocity over one interval: `log(R₁ R₀ᵀ) / Δt`.
fn interval_rate(r0: &Matrix3<f64>, r1: &Matrix3<f64>, dt: f64) -> Vector3<f64> {
    Rotation3::from_matrix_unchecked(r1 * r0.transpose()).scaled_axis() / dt
}

/// Differentiates `com` positions [m] and `rotation`s (segment-to-lab) sampled every `dt` [s].
/// Needs at least four frames.
pub fn differentiate(
    com: &[Vector3<f64>],
    rotation: &[Matrix3<f64>],
    dt: f64,
) -> Result<SegmentKinematics, KineticsError> {
    let n = com.len();
    if rotation.len() != n {
        return Err(KineticsError::Mismatch {
            what: format!("{n} positions but {} rotations", rotation.len()),
        });
    }
    if n < 4 {
        return Err(KineticsError::TooFewFrames { found: n, needed: 4 });
    }
    if !(dt.is_finite() && dt > 0.0) {
        return Err(KineticsError::InvalidInput {
            what: format!("time step {dt} s"),
            hint: "give a positive sampling interval".into(),
        });
    }
    let mut out = SegmentKinematics {
        com_acceleration: Vec::with_capacity(n),
        angular_velocity: Vec::with_capacity(n),
        angular_acceleration: Vec::with_capacity(n),
    };
    for k in 0..n {
        // a_k = (x_{k+1} − 2x_k + x_{k−1}) / Δt²; ends: the neighbour's value extrapolated linearly.
        let j = k.clamp(1, n - 2);
        let a = |j: usize| (com[j + 1] - com[j] * 2.0 + com[j - 1]) / (dt * dt);
        out.com_acceleration.push(if k == j {
            a(k)
        } else if k == 0 {
            a(1) * 2.0 - a(2)
        } else {
            a(n - 2) * 2.0 - a(n - 3)
        });
        // ω_{k±½} from the two intervals around k (one-sided at the ends).
        let before = interval_rate(&rotation[j - 1], &rotation[j], dt);
        let after = interval_rate(&rotation[j], &rotation[j + 1], dt);
        let alpha = (after - before) / dt;
        let omega = if k == 0 {
            before - alpha * (0.5 * dt)
        } else if k == n - 1 {
            after + alpha * (0.5 * dt)
        } else {
            (before + after) * 0.5
        };
        out.angular_velocity.push(omega);
        out.angular_acceleration.push(alpha);
    }
    Ok(out)
}
