//! Rotation matrices (SO(3)).

use crate::{Mat3, Vec3, skew};

/// A rotation, stored as a 3×3 orthonormal matrix `R` (determinant +1).
///
/// As part of a pose `a_X_b`, the columns of `R` are the axes of frame b in a's coordinates,
/// so `v_a = R v_b`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rot3 {
    /// The rotation matrix.
    pub m: Mat3,
}

impl Default for Rot3 {
    fn default() -> Self {
        Self::identity()
    }
}

impl Rot3 {
    /// The identity rotation.
    #[inline]
    pub fn identity() -> Self {
        Rot3 { m: Mat3::identity() }
    }

    /// Wraps a matrix that the caller knows is orthonormal with determinant +1 (not checked).
    #[inline]
    pub fn from_matrix_unchecked(m: Mat3) -> Self {
        Rot3 { m }
    }

    /// Rotation by `angle` [rad] about the x axis.
    #[inline]
    pub fn rot_x(angle: f64) -> Self {
        let (s, c) = angle.sin_cos();
        Rot3 { m: Mat3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c) }
    }

    /// Rotation by `angle` [rad] about the y axis.
    #[inline]
    pub fn rot_y(angle: f64) -> Self {
        let (s, c) = angle.sin_cos();
        Rot3 { m: Mat3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c) }
    }

    /// Rotation by `angle` [rad] about the z axis.
    #[inline]
    pub fn rot_z(angle: f64) -> Self {
        let (s, c) = angle.sin_cos();
        Rot3 { m: Mat3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0) }
    }

    /// Rotation by `angle` [rad] about the unit vector `axis` (Rodrigues' formula).
    /// The axis must have unit length (not checked here; the model validates axes).
    #[inline]
    pub fn from_axis_angle(axis: &Vec3, angle: f64) -> Self {
        let (s, c) = angle.sin_cos();
        Self::from_axis_sin_cos(axis, s, c)
    }

    /// Rotation about the unit vector `axis` given the sine and cosine of the angle:
    /// `R = c·1 + s·[a]× + (1 − c)·a aᵀ`.
    #[inline]
    pub fn from_axis_sin_cos(axis: &Vec3, s: f64, c: f64) -> Self {
        let t = 1.0 - c;
        let (x, y, z) = (axis.x, axis.y, axis.z);
        Rot3 {
            m: Mat3::new(
                c + t * x * x,
                t * x * y - s * z,
                t * x * z + s * y,
                t * x * y + s * z,
                c + t * y * y,
                t * y * z - s * x,
                t * x * z - s * y,
                t * y * z + s * x,
                c + t * z * z,
            ),
        }
    }

    /// Exponential map of so(3): rotation by the angle `|w|` [rad] about `w/|w|`.
    pub fn exp(w: &Vec3) -> Self {
        let th2 = w.norm_squared();
        if th2 < 1e-16 {
            // second-order series of Rodrigues' formula
            let k = skew(w);
            return Rot3 { m: Mat3::identity() + k + 0.5 * k * k };
        }
        let th = th2.sqrt();
        Self::from_axis_angle(&(w / th), th)
    }

    /// Logarithm map: the rotation vector `w` (axis times angle in [0, π], rad) with `exp(w) = self`.
    pub fn log(&self) -> Vec3 {
        let m = &self.m;
        let tr = m[(0, 0)] + m[(1, 1)] + m[(2, 2)];
        let cos = ((tr - 1.0) * 0.5).clamp(-1.0, 1.0);
        let th = cos.acos();
        let vee = Vec3::new(m[(2, 1)] - m[(1, 2)], m[(0, 2)] - m[(2, 0)], m[(1, 0)] - m[(0, 1)]);
        if th < 1e-6 {
            return 0.5 * vee;
        }
        if th > std::f64::consts::PI - 1e-6 {
            // near π: axis from the symmetric part, R ≈ 2 a aᵀ − 1
            let d = Vec3::new(m[(0, 0)], m[(1, 1)], m[(2, 2)]);
            let k = d.imax();
            let mut a = Vec3::zeros();
            a[k] = ((d[k] + 1.0) * 0.5).max(0.0).sqrt();
            for j in 0..3 {
                if j != k && a[k] > 0.0 {
                    a[j] = (m[(k, j)] + m[(j, k)]) / (4.0 * a[k]);
                }
            }
            let a = a.normalize();
            // choose the sign that agrees with the antisymmetric part
            let sign = if a.dot(&vee) < 0.0 { -1.0 } else { 1.0 };
            return sign * th * a;
        }
        vee * (th / (2.0 * th.sin()))
    }

    /// Rotation of the unit quaternion (w, x, y, z); the quaternion is normalised first.
    /// A zero quaternion gives the identity.
    pub fn from_quaternion(w: f64, x: f64, y: f64, z: f64) -> Self {
        let n = (w * w + x * x + y * y + z * z).sqrt();
        if n == 0.0 || !n.is_finite() {
            return Self::identity();
        }
        let (w, x, y, z) = (w / n, x / n, y / n, z / n);
        Rot3 {
            m: Mat3::new(
                1.0 - 2.0 * (y * y + z * z),
                2.0 * (x * y - w * z),
                2.0 * (x * z + w * y),
                2.0 * (x * y + w * z),
                1.0 - 2.0 * (x * x + z * z),
                2.0 * (y * z - w * x),
                2.0 * (x * z - w * y),
                2.0 * (y * z + w * x),
                1.0 - 2.0 * (x * x + y * y),
            ),
        }
    }

    /// The unit quaternion (w, x, y, z) of this rotation, with w ≥ 0 (Shepperd's method).
    pub fn to_quaternion(&self) -> [f64; 4] {
        let m = &self.m;
        let tr = m[(0, 0)] + m[(1, 1)] + m[(2, 2)];
        let q = if tr > 0.0 {
            let s = (tr + 1.0).sqrt() * 2.0;
            [
                0.25 * s,
                (m[(2, 1)] - m[(1, 2)]) / s,
                (m[(0, 2)] - m[(2, 0)]) / s,
                (m[(1, 0)] - m[(0, 1)]) / s,
            ]
        } else if m[(0, 0)] > m[(1, 1)] && m[(0, 0)] > m[(2, 2)] {
            let s = (1.0 + m[(0, 0)] - m[(1, 1)] - m[(2, 2)]).sqrt() * 2.0;
            [
                (m[(2, 1)] - m[(1, 2)]) / s,
                0.25 * s,
                (m[(0, 1)] + m[(1, 0)]) / s,
                (m[(0, 2)] + m[(2, 0)]) / s,
            ]
        } else if m[(1, 1)] > m[(2, 2)] {
            let s = (1.0 + m[(1, 1)] - m[(0, 0)] - m[(2, 2)]).sqrt() * 2.0;
            [
                (m[(0, 2)] - m[(2, 0)]) / s,
                (m[(0, 1)] + m[(1, 0)]) / s,
                0.25 * s,
                (m[(1, 2)] + m[(2, 1)]) / s,
            ]
        } else {
            let s = (1.0 + m[(2, 2)] - m[(0, 0)] - m[(1, 1)]).sqrt() * 2.0;
            [
                (m[(1, 0)] - m[(0, 1)]) / s,
                (m[(0, 2)] + m[(2, 0)]) / s,
                (m[(1, 2)] + m[(2, 1)]) / s,
                0.25 * s,
            ]
        };
        if q[0] < 0.0 { [-q[0], -q[1], -q[2], -q[3]] } else { q }
    }

    /// Rotation from roll, pitch, yaw [rad] as URDF defines it: `R = Rz(yaw) · Ry(pitch) · Rx(roll)`.
    pub fn from_rpy(roll: f64, pitch: f64, yaw: f64) -> Self {
        Rot3 { m: Self::rot_z(yaw).m * Self::rot_y(pitch).m * Self::rot_x(roll).m }
    }

    /// The inverse (transpose) rotation.
    #[inline]
    pub fn inverse(&self) -> Self {
        Rot3 { m: self.m.transpose() }
    }

    /// Rotates a vector: `R v`.
    #[inline]
    pub fn apply(&self, v: &Vec3) -> Vec3 {
        self.m * v
    }

    /// Applies the inverse rotation: `Rᵀ v`.
    #[inline]
    pub fn apply_inv(&self, v: &Vec3) -> Vec3 {
        self.m.tr_mul(v)
    }

    /// Composition `self · other`.
    #[inline]
    pub fn compose(&self, other: &Rot3) -> Rot3 {
        Rot3 { m: self.m * other.m }
    }

    /// Angle [rad] of the relative rotation `selfᵀ · other` (geodesic distance on SO(3)).
    pub fn angle_to(&self, other: &Rot3) -> f64 {
        Rot3 { m: self.m.tr_mul(&other.m) }.log().norm()
    }
}

impl std::ops::Mul for Rot3 {
    type Output = Rot3;
    #[inline]
    fn mul(self, rhs: Rot3) -> Rot3 {
        self.compose(&rhs)
    }
}
