//! Hip joint centres of CGM 1.0 by the Davis regression (Davis et al. 1991, Eq. 1–3, with
//! Plug-in Gait's constants; docs/theory/cgm1.md Eq. C1), in the pelvis frame (origin the
//! midpoint of the ASIS markers, x anterior, y left, z superior).
//!
//! With `L` the mean leg length, `C = 0.115 L − 0.0153`, `θ = 0.5 rad`, `β = 0.314 rad`, the
//! ASIS–trochanter distance `d` (measured, or `0.1288 L − 0.04856`), the marker radius `r` and
//! half the inter-ASIS distance `a`:
//!
//! `x = C cos θ sin β − (d + r) cos β`,
//! `y = ±(a − C sin θ)` (+ left, − right),
//! `z = −C cos θ cos β − (d + r) sin β`.

use nalgebra::Vector3;

use super::{Cgm1Subject, LEFT};

/// Davis's angles [rad] and Plug-in Gait's rounding of them (28.6° and 18°).
const THETA: f64 = 0.5;
const BETA: f64 = 0.314;

/// The ASIS–trochanter distance of `side` [m]: measured, else regressed on its leg length.
pub fn asis_trochanter(subject: &Cgm1Subject, side: usize) -> f64 {
    subject.asis_trochanter[side]
        .filter(|d| d.is_finite() && *d > 0.0)
        .unwrap_or(0.1288 * subject.leg_length[side] - 0.04856)
}

/// Hip joint centre of `side` in the pelvis frame [m], for an inter-ASIS distance
/// `inter_asis` [m].
pub fn hip_centre_local(subject: &Cgm1Subject, side: usize, inter_asis: f64) -> Vector3<f64> {
    let mean_leg = 0.5 * (subject.leg_length[0] + subject.leg_length[1]);
    let c = 0.115 * mean_leg - 0.0153;
    let d = asis_trochanter(subject, side) + subject.marker_radius;
    let half = 0.5 * inter_asis;
    let toward_left = if side == LEFT { 1.0 } else { -1.0 };
    Vector3::new(
        c * THETA.cos() * BETA.sin() - d * BETA.cos(),
        toward_left * (half - c * THETA.sin()),
        -c * THETA.cos() * BETA.cos() - d * BETA.sin(),
    )
}
