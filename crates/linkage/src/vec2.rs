//! Plane vectors and rigid planar poses (the crate's own small types; no allocation).

use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A vector in the plane, components in metres (or whatever the quantity's unit is).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Vec2 {
    /// x component (horizontal, forward in the preset frames).
    pub x: f64,
    /// y component (vertical, up).
    pub y: f64,
}

impl Vec2 {
    /// The zero vector.
    pub const ZERO: Vec2 = Vec2 { x: 0.0, y: 0.0 };

    /// A vector from its components.
    pub const fn new(x: f64, y: f64) -> Self {
        Vec2 { x, y }
    }

    /// The unit vector at angle `a` [rad] from the x axis, counter-clockwise.
    pub fn from_angle(a: f64) -> Self {
        let (s, c) = a.sin_cos();
        Vec2 { x: c, y: s }
    }

    /// Dot product.
    pub fn dot(self, o: Vec2) -> f64 {
        self.x * o.x + self.y * o.y
    }

    /// z component of the cross product `self × o` (positive when `o` is counter-clockwise).
    pub fn cross(self, o: Vec2) -> f64 {
        self.x * o.y - self.y * o.x
    }

    /// The vector turned 90° counter-clockwise: `k × v`.
    pub fn perp(self) -> Vec2 {
        Vec2 { x: -self.y, y: self.x }
    }

    /// Euclidean length (√(x² + y²); no overflow guard, lengths here are metres).
    pub fn norm(self) -> f64 {
        (self.x * self.x + self.y * self.y).sqrt()
    }

    /// Squared length.
    pub fn norm_sq(self) -> f64 {
        self.dot(self)
    }

    /// Angle from the x axis [rad], in (−π, π].
    pub fn angle(self) -> f64 {
        self.y.atan2(self.x)
    }

    /// The vector rotated by `a` [rad] counter-clockwise.
    pub fn rotated(self, a: f64) -> Vec2 {
        let (s, c) = a.sin_cos();
        self.rotated_sc(s, c)
    }

    /// The vector rotated by the angle whose sine and cosine are given.
    pub fn rotated_sc(self, s: f64, c: f64) -> Vec2 {
        Vec2 { x: c * self.x - s * self.y, y: s * self.x + c * self.y }
    }

    /// True when both components are finite.
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
}

impl Add for Vec2 {
    type Output = Vec2;
    fn add(self, o: Vec2) -> Vec2 {
        Vec2 { x: self.x + o.x, y: self.y + o.y }
    }
}
impl Sub for Vec2 {
    type Output = Vec2;
    fn sub(self, o: Vec2) -> Vec2 {
        Vec2 { x: self.x - o.x, y: self.y - o.y }
    }
}
impl AddAssign for Vec2 {
    fn add_assign(&mut self, o: Vec2) {
        self.x += o.x;
        self.y += o.y;
    }
}
impl SubAssign for Vec2 {
    fn sub_assign(&mut self, o: Vec2) {
        self.x -= o.x;
        self.y -= o.y;
    }
}
impl Neg for Vec2 {
    type Output = Vec2;
    fn neg(self) -> Vec2 {
        Vec2 { x: -self.x, y: -self.y }
    }
}
impl Mul<f64> for Vec2 {
    type Output = Vec2;
    fn mul(self, k: f64) -> Vec2 {
        Vec2 { x: self.x * k, y: self.y * k }
    }
}
impl Mul<Vec2> for f64 {
    type Output = Vec2;
    fn mul(self, v: Vec2) -> Vec2 {
        v * self
    }
}

/// A rigid planar pose: the body frame's origin `pos` [m] and its angle `angle` [rad]
/// (counter-clockwise from the world x axis).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pose2 {
    /// Origin of the body frame in world coordinates [m].
    pub pos: Vec2,
    /// Orientation of the body frame [rad].
    pub angle: f64,
}

impl Pose2 {
    /// The identity pose.
    pub const IDENTITY: Pose2 = Pose2 { pos: Vec2::ZERO, angle: 0.0 };

    /// World position of a point given in body coordinates: `r + R(θ) s`.
    pub fn transform(&self, s: Vec2) -> Vec2 {
        self.pos + s.rotated(self.angle)
    }

    /// A body-fixed vector expressed in world axes: `R(θ) s`.
    pub fn rotate(&self, s: Vec2) -> Vec2 {
        s.rotated(self.angle)
    }
}

/// `a` wrapped into (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if a > -PI && a <= PI {
        return a;
    }
    let d = a - TAU * (a / TAU).round();
    if d <= -PI {
        d + TAU
    } else if d > PI {
        d - TAU
    } else {
        d
    }
}

/// The representative of angle `a` [rad] nearest to `reference` (keeps angle histories continuous).
pub fn nearest_angle(a: f64, reference: f64) -> f64 {
    reference + wrap_angle(a - reference)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_and_perp_agree() {
        let v = Vec2::new(0.3, -1.2);
        let r = v.rotated(std::f64::consts::FRAC_PI_2);
        assert!((r - v.perp()).norm() < 1e-15);
        assert!((v.cross(v.perp()) - v.norm_sq()).abs() < 1e-15);
    }

    #[test]
    fn nearest_angle_unwraps() {
        let a = nearest_angle(-3.1, 3.1);
        assert!((a - (std::f64::consts::TAU - 3.1)).abs() < 1e-12);
        assert!((wrap_angle(7.0) - (7.0 - std::f64::consts::TAU)).abs() < 1e-12);
    }
}
