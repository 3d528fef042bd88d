//! Spatial force vectors (wrenches) and momenta.

use crate::{Motion, Vec3, Vec6};
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A spatial force vector (n, f): moment [N m] about the frame origin and force [N]
/// (Featherstone 2008, §2.4). Also used for spatial momentum (kg m²/s, kg m/s).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Force {
    /// Moment n about the frame origin.
    pub ang: Vec3,
    /// Force f.
    pub lin: Vec3,
}

impl Force {
    /// Builds a force from its moment and force parts.
    #[inline]
    pub const fn new(ang: Vec3, lin: Vec3) -> Self {
        Force { ang, lin }
    }

    /// The zero force.
    #[inline]
    pub fn zero() -> Self {
        Force { ang: Vec3::zeros(), lin: Vec3::zeros() }
    }

    /// A pure force `f` [N] whose line of action passes through the point `p` [m]
    /// (moment about the origin `p × f`).
    #[inline]
    pub fn at_point(f: &Vec3, p: &Vec3) -> Self {
        Force { ang: p.cross(f), lin: *f }
    }

    /// As a 6-vector (n; f).
    #[inline]
    pub fn to_vec6(&self) -> Vec6 {
        Vec6::new(self.ang.x, self.ang.y, self.ang.z, self.lin.x, self.lin.y, self.lin.z)
    }

    /// From a 6-vector (n; f).
    #[inline]
    pub fn from_vec6(v: &Vec6) -> Self {
        Force { ang: Vec3::new(v[0], v[1], v[2]), lin: Vec3::new(v[3], v[4], v[5]) }
    }

    /// Scalar product with a motion.
    #[inline]
    pub fn dot(&self, m: &Motion) -> f64 {
        m.dot(self)
    }

    /// The moment [N m] of this force about the point `p` (same coordinates): `n − p × f`.
    #[inline]
    pub fn moment_about(&self, p: &Vec3) -> Vec3 {
        self.ang - p.cross(&self.lin)
    }
}

impl Add for Force {
    type Output = Force;
    #[inline]
    fn add(self, r: Force) -> Force {
        Force { ang: self.ang + r.ang, lin: self.lin + r.lin }
    }
}
impl Sub for Force {
    type Output = Force;
    #[inline]
    fn sub(self, r: Force) -> Force {
        Force { ang: self.ang - r.ang, lin: self.lin - r.lin }
    }
}
impl AddAssign for Force {
    #[inline]
    fn add_assign(&mut self, r: Force) {
        self.ang += r.ang;
        self.lin += r.lin;
    }
}
impl SubAssign for Force {
    #[inline]
    fn sub_assign(&mut self, r: Force) {
        self.ang -= r.ang;
        self.lin -= r.lin;
    }
}
impl Neg for Force {
    type Output = Force;
    #[inline]
    fn neg(self) -> Force {
        Force { ang: -self.ang, lin: -self.lin }
    }
}
impl Mul<f64> for Force {
    type Output = Force;
    #[inline]
    fn mul(self, s: f64) -> Force {
        Force { ang: self.ang * s, lin: self.lin * s }
    }
}
