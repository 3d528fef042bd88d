//! Rigid transforms (SE(3)) and their action on points, motions and forces.

use crate::{Force, Mat3, Mat6, Motion, Rot3, Vec3, skew};

/// The placement `a_X_b` of a frame b in a frame a: `p_a = rot · p_b + trans`.
///
/// `rot` has b's axes as columns (in a's coordinates) and `trans` is b's origin in a [m].
/// Composition: `a_X_b * b_X_c = a_X_c`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pose {
    /// Orientation of b in a.
    pub rot: Rot3,
    /// Position of b's origin in a [m].
    pub trans: Vec3,
}

impl Pose {
    /// The identity pose.
    #[inline]
    pub fn identity() -> Self {
        Pose { rot: Rot3::identity(), trans: Vec3::zeros() }
    }

    /// A pose from a rotation and a translation [m].
    #[inline]
    pub fn new(rot: Rot3, trans: Vec3) -> Self {
        Pose { rot, trans }
    }

    /// A pure translation [m].
    #[inline]
    pub fn from_translation(trans: Vec3) -> Self {
        Pose { rot: Rot3::identity(), trans }
    }

    /// A pure rotation.
    #[inline]
    pub fn from_rotation(rot: Rot3) -> Self {
        Pose { rot, trans: Vec3::zeros() }
    }

    /// The inverse pose `b_X_a`.
    #[inline]
    pub fn inverse(&self) -> Pose {
        let rt = self.rot.inverse();
        Pose { trans: -(rt.m * self.trans), rot: rt }
    }

    /// Composition `self * other` (`a_X_b * b_X_c = a_X_c`).
    #[inline]
    pub fn compose(&self, other: &Pose) -> Pose {
        Pose {
            rot: Rot3 { m: self.rot.m * other.rot.m },
            trans: self.rot.m * other.trans + self.trans,
        }
    }

    /// `self⁻¹ * other` without forming the inverse (`(a_X_b)⁻¹ * a_X_c = b_X_c`).
    #[inline]
    pub fn inv_compose(&self, other: &Pose) -> Pose {
        Pose {
            rot: Rot3 { m: self.rot.m.tr_mul(&other.rot.m) },
            trans: self.rot.m.tr_mul(&(other.trans - self.trans)),
        }
    }

    /// Maps a point from b to a coordinates: `R p + t` [m].
    #[inline]
    pub fn transform_point(&self, p: &Vec3) -> Vec3 {
        self.rot.m * p + self.trans
    }

    /// Maps a point from a to b coordinates: `Rᵀ (p − t)` [m].
    #[inline]
    pub fn inv_transform_point(&self, p: &Vec3) -> Vec3 {
        self.rot.m.tr_mul(&(p - self.trans))
    }

    /// Re-expresses a motion given in b coordinates in a coordinates (Featherstone eq. 2.24):
    /// `ω_a = R ω_b`, `v_a = R v_b + t × ω_a`.
    #[inline]
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let ang = self.rot.m * m.ang;
        Motion { lin: self.rot.m * m.lin + self.trans.cross(&ang), ang }
    }

    /// Re-expresses a motion given in a coordinates in b coordinates:
    /// `ω_b = Rᵀ ω_a`, `v_b = Rᵀ (v_a − t × ω_a)`.
    #[inline]
    pub fn inv_act_motion(&self, m: &Motion) -> Motion {
        Motion {
            ang: self.rot.m.tr_mul(&m.ang),
            lin: self.rot.m.tr_mul(&(m.lin - self.trans.cross(&m.ang))),
        }
    }

    /// Re-expresses a force given in b coordinates in a coordinates (Featherstone eq. 2.25):
    /// `f_a = R f_b`, `n_a = R n_b + t × f_a`.
    #[inline]
    pub fn act_force(&self, f: &Force) -> Force {
        let lin = self.rot.m * f.lin;
        Force { ang: self.rot.m * f.ang + self.trans.cross(&lin), lin }
    }

    /// Re-expresses a force given in a coordinates in b coordinates:
    /// `f_b = Rᵀ f_a`, `n_b = Rᵀ (n_a − t × f_a)`.
    #[inline]
    pub fn inv_act_force(&self, f: &Force) -> Force {
        Force {
            lin: self.rot.m.tr_mul(&f.lin),
            ang: self.rot.m.tr_mul(&(f.ang - self.trans.cross(&f.lin))),
        }
    }

    /// The 6×6 matrix of [`Pose::act_motion`] (Featherstone's `a_X_b`), acting on (ω; v).
    pub fn motion_matrix(&self) -> Mat6 {
        let r = self.rot.m;
        let tr = skew(&self.trans) * r;
        let mut x = Mat6::zeros();
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
        x.fixed_view_mut::<3, 3>(3, 0).copy_from(&tr);
        x
    }

    /// The 6×6 matrix of [`Pose::act_force`] (Featherstone's `a_X_b^*`), acting on (n; f).
    pub fn force_matrix(&self) -> Mat6 {
        let r = self.rot.m;
        let tr = skew(&self.trans) * r;
        let mut x = Mat6::zeros();
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
        x.fixed_view_mut::<3, 3>(0, 3).copy_from(&tr);
        x
    }

    /// Exponential map of se(3): the pose reached after moving with the constant body twist
    /// `xi` (ω [rad], v [m], both integrated over unit time) from the identity, i.e.
    /// `exp([ξ])` with `R = exp(ω)`, `t = V(ω) v`.
    pub fn exp(xi: &Motion) -> Pose {
        let w = xi.ang;
        let th2 = w.norm_squared();
        let k = skew(&w);
        let rot = Rot3::exp(&w);
        // V = 1 + (1 − cos θ)/θ² [ω]× + (θ − sin θ)/θ³ [ω]×²
        let (b, c) = if th2 < 1e-12 {
            (0.5 - th2 / 24.0, 1.0 / 6.0 - th2 / 120.0)
        } else {
            let th = th2.sqrt();
            ((1.0 - th.cos()) / th2, (th - th.sin()) / (th2 * th))
        };
        let v: Mat3 = Mat3::identity() + k * b + k * k * c;
        Pose { rot, trans: v * xi.lin }
    }
}

impl std::ops::Mul for Pose {
    type Output = Pose;
    #[inline]
    fn mul(self, rhs: Pose) -> Pose {
        self.compose(&rhs)
    }
}
