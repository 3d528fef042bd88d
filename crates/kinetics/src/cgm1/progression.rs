//! The progression frame of CGM 1.0 (docs/theory/cgm1.md Eq. C7): the horizontal lab axis
//! along which the pelvis moved most over the trial, with the sign of that movement, as `x`;
//! the vertical as `z`; `y = z × x`. When the pelvis moved less than `min_travel` (a static
//! trial, walking on the spot), the pelvis's own mean anterior axis, projected on the
//! horizontal, is used instead.

use nalgebra::{Matrix3, Vector3};

use crate::segment_frame::SegmentFrame;

/// The progression frame (columns x, y, z in lab coordinates) from the pelvis frames of the
/// trial (`None` where missing), the lab's vertical axis index `vertical` (0, 1, 2) and the
/// travel [m] below which the pelvis orientation is used. `None` when no pelvis frame exists.
pub fn progression_frame(
    pelvis: &[Option<SegmentFrame>],
    vertical: usize,
    min_travel: f64,
) -> Option<Matrix3<f64>> {
    let first = pelvis.iter().flatten().next()?;
    let last = pelvis.iter().flatten().next_back()?;
    let mut up = Vector3::zeros();
    up[vertical.min(2)] = 1.0;
    let travel = last.origin - first.origin;
    let horizontal = travel - up * up.dot(&travel);
    let x = if horizontal.norm() >= min_travel {
        // the dominant horizontal lab axis, signed
        let (mut axis, mut best) = (0, -1.0);
        for a in (0..3).filter(|a| *a != vertical) {
            if horizontal[a].abs() > best {
                best = horizontal[a].abs();
                axis = a;
            }
        }
        let mut x = Vector3::zeros();
        x[axis] = horizontal[axis].signum();
        x
    } else {
        let mut mean = Vector3::zeros();
        for p in pelvis.iter().flatten() {
            mean += p.rotation.column(0);
        }
        let h = mean - up * up.dot(&mean);
        let n = h.norm();
        if n.is_nan() || n <= 1e-9 {
            return None;
        }
        h / n
    };
    let y = up.cross(&x);
    Some(Matrix3::from_columns(&[x, y, up]))
}
