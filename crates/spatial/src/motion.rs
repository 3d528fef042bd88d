//! Spatial motion vectors (twists): velocities and accelerations.

use crate::{Force, Vec3, Vec6};
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A spatial motion vector (ω, v): angular part [rad/s or rad/s²] and linear part [m/s or m/s²]
/// of the body-fixed point at the frame origin (Featherstone 2008, §2.3).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motion {
    /// Angular part ω.
    pub ang: Vec3,
    /// Linear part v (of the point at the frame origin).
    pub lin: Vec3,
}

impl Motion {
    /// Builds a motion from its angular and linear parts.
    #[inline]
    pub const fn new(ang: Vec3, lin: Vec3) -> Self {
        Motion { ang, lin }
    }

    /// The zero motion.
    #[inline]
    pub fn zero() -> Self {
        Motion { ang: Vec3::zeros(), lin: Vec3::zeros() }
    }

    /// As a 6-vector (ω; v).
    #[inline]
    pub fn to_vec6(&self) -> Vec6 {
        Vec6::new(self.ang.x, self.ang.y, self.ang.z, self.lin.x, self.lin.y, self.lin.z)
    }

    /// From a 6-vector (ω; v).
    #[inline]
    pub fn from_vec6(v: &Vec6) -> Self {
        Motion { ang: Vec3::new(v[0], v[1], v[2]), lin: Vec3::new(v[3], v[4], v[5]) }
    }

    /// Spatial cross product for motions, `self × m` (Featherstone eq. 2.31):
    /// `(ω × m_ω, ω × m_v + v × m_ω)`.
    #[inline]
    pub fn cross_motion(&self, m: &Motion) -> Motion {
        Motion { ang: self.ang.cross(&m.ang), lin: self.ang.cross(&m.lin) + self.lin.cross(&m.ang) }
    }

    /// Spatial cross product for forces, `self ×* f` (Featherstone eq. 2.32):
    /// `(ω × n + v × f, ω × f)`.
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force { ang: self.ang.cross(&f.ang) + self.lin.cross(&f.lin), lin: self.ang.cross(&f.lin) }
    }

    /// Scalar product with a force: power [W] when self is a velocity.
    #[inline]
    pub fn dot(&self, f: &Force) -> f64 {
        self.ang.dot(&f.ang) + self.lin.dot(&f.lin)
    }

    /// Linear velocity [m/s] of the body-fixed point at `p` (same coordinates): `v + ω × p`.
    #[inline]
    pub fn point_velocity(&self, p: &Vec3) -> Vec3 {
        self.lin + self.ang.cross(p)
    }
}

impl Add for Motion {
    type Output = Motion;
    #[inline]
    fn add(self, r: Motion) -> Motion {
        Motion { ang: self.ang + r.ang, lin: self.lin + r.lin }
    }
}
impl Sub for Motion {
    type Output = Motion;
    #[inline]
    fn sub(self, r: Motion) -> Motion {
        Motion { ang: self.ang - r.ang, lin: self.lin - r.lin }
    }
}
impl AddAssign for Motion {
    #[inline]
    fn add_assign(&mut self, r: Motion) {
        self.ang += r.ang;
        self.lin += r.lin;
    }
}
impl SubAssign for Motion {
    #[inline]
    fn sub_assign(&mut self, r: Motion) {
        self.ang -= r.ang;
        self.lin -= r.lin;
    }
}
impl Neg for Motion {
    type Output = Motion;
    #[inline]
    fn neg(self) -> Motion {
        Motion { ang: -self.ang, lin: -self.lin }
    }
}
impl Mul<f64> for Motion {
    type Output = Motion;
    #[inline]
    fn mul(self, s: f64) -> Motion {
        Motion { ang: self.ang * s, lin: self.lin * s }
    }
}
