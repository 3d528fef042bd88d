//! Spatial inertia of a rigid body.

use crate::{Force, Mat3, Mat6, Motion, Pose, Vec3, skew};
use std::ops::{Add, AddAssign};

/// The spatial inertia of a rigid body about a frame's origin (Featherstone 2008, §2.13):
/// mass `m` [kg], first moment `h = m c` [kg m] (c the centre of mass in this frame, m) and
/// rotational inertia `i_o` about the frame origin [kg m²] (symmetric).
///
/// Acting on a motion: `I v = (i_o ω + h × v, m v − h × ω)` (eq. 2.63).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SpatialInertia {
    /// Mass [kg].
    pub mass: f64,
    /// First mass moment `m c` [kg m].
    pub h: Vec3,
    /// Rotational inertia about the frame origin [kg m²].
    pub i_o: Mat3,
}

impl SpatialInertia {
    /// Zero inertia.
    #[inline]
    pub fn zero() -> Self {
        SpatialInertia { mass: 0.0, h: Vec3::zeros(), i_o: Mat3::zeros() }
    }

    /// From mass [kg], centre of mass `com` [m] and inertia about the centre of mass `i_com`
    /// [kg m²], all in this frame: `i_o = i_com − m [c]×[c]×` (parallel-axis theorem, eq. 2.63).
    pub fn from_com(mass: f64, com: &Vec3, i_com: &Mat3) -> Self {
        let c = skew(com);
        SpatialInertia { mass, h: com * mass, i_o: i_com - c * c * mass }
    }

    /// Centre of mass [m] (the origin when the mass is zero).
    #[inline]
    pub fn com(&self) -> Vec3 {
        if self.mass > 0.0 { self.h / self.mass } else { Vec3::zeros() }
    }

    /// Rotational inertia about the centre of mass [kg m²]: `i_o + m [c]×[c]×`.
    pub fn inertia_com(&self) -> Mat3 {
        let c = skew(&self.com());
        self.i_o + c * c * self.mass
    }

    /// Momentum of the body moving with `v`: `I v = (i_o ω + h × v, m v − h × ω)`.
    #[inline]
    pub fn mul_motion(&self, v: &Motion) -> Force {
        Force {
            ang: self.i_o * v.ang + self.h.cross(&v.lin),
            lin: v.lin * self.mass - self.h.cross(&v.ang),
        }
    }

    /// Kinetic energy [J] of the body moving with `v`: `½ vᵀ I v`.
    #[inline]
    pub fn kinetic_energy(&self, v: &Motion) -> f64 {
        0.5 * v.dot(&self.mul_motion(v))
    }

    /// Re-expresses an inertia given in frame b in frame a, where `pose = a_X_b`
    /// (Featherstone eq. 2.66, `a_X_b^* I_b b_X_a`).
    pub fn transformed(&self, pose: &Pose) -> SpatialInertia {
        let r = pose.rot.m;
        let t = pose.trans;
        let hr = r * self.h;
        let rir = r * self.i_o * r.transpose();
        let st = skew(&t);
        let sh = skew(&hr);
        // i_o' = R i_o Rᵀ − ([Rh]×[t]× + [t]×[Rh]×) − m [t]×[t]×
        let i_o = rir - (sh * st + st * sh) - st * st * self.mass;
        SpatialInertia { mass: self.mass, h: hr + t * self.mass, i_o }
    }

    /// The 6×6 matrix acting on (ω; v): `[[i_o, [h]×], [−[h]×, m 1]]` (Featherstone eq. 2.63).
    pub fn to_matrix(&self) -> Mat6 {
        let sh = skew(&self.h);
        let mut m = Mat6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.i_o);
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&sh);
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-sh));
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&(Mat3::identity() * self.mass));
        m
    }

    /// The 10 inertial parameters `π = (m, m cx, m cy, m cz, Ixx, Ixy, Ixz, Iyy, Iyz, Izz)` with
    /// the inertia about the frame origin (kg, kg m, kg m²): the regressor's parameter order.
    pub fn to_parameters(&self) -> [f64; 10] {
        let i = &self.i_o;
        [
            self.mass,
            self.h.x,
            self.h.y,
            self.h.z,
            i[(0, 0)],
            i[(0, 1)],
            i[(0, 2)],
            i[(1, 1)],
            i[(1, 2)],
            i[(2, 2)],
        ]
    }

    /// The inverse of [`SpatialInertia::to_parameters`].
    pub fn from_parameters(p: &[f64; 10]) -> Self {
        SpatialInertia {
            mass: p[0],
            h: Vec3::new(p[1], p[2], p[3]),
            i_o: Mat3::new(p[4], p[5], p[6], p[5], p[7], p[8], p[6], p[8], p[9]),
        }
    }
}

impl Add for SpatialInertia {
    type Output = SpatialInertia;
    #[inline]
    fn add(self, r: SpatialInertia) -> SpatialInertia {
        SpatialInertia { mass: self.mass + r.mass, h: self.h + r.h, i_o: self.i_o + r.i_o }
    }
}
impl AddAssign for SpatialInertia {
    #[inline]
    fn add_assign(&mut self, r: SpatialInertia) {
        self.mass += r.mass;
        self.h += r.h;
        self.i_o += r.i_o;
    }
}
