//! Spatial (6D) vector algebra after Featherstone (2008), *Rigid Body Dynamics Algorithms*, ch. 2:
//! poses (SE3), rotations, motion and force vectors, spatial inertias. No heap allocation.
//!
//! Conventions (used by every exodyn crate):
//! - A spatial vector is stored as (angular, linear), as in Featherstone: a [`Motion`] is
//!   (ω [rad/s], v [m/s]) where `v` is the velocity of the body-fixed point that is momentarily at
//!   the frame origin; a [`Force`] is (n [N m], f [N]) with the moment `n` taken about the frame
//!   origin.
//! - A [`Pose`] `a_X_b` is the placement of frame *b* in frame *a*: rotation `rot` (columns are b's
//!   axes in a's coordinates) and translation `trans` (b's origin in a's coordinates, m). It maps
//!   coordinates of a point from b to a: `p_a = rot · p_b + trans`, and `a_X_b * b_X_c = a_X_c`.
//!   [`Pose::act_motion`] re-expresses a motion from b coordinates to a coordinates (Featherstone's
//!   `a_X_b` for motions, eq. 2.24), [`Pose::inv_act_motion`] the reverse; same for forces
//!   (Featherstone's `a_X_b^*`, eq. 2.25).
//! - Quaternions are stored (w, x, y, z), unit norm, `w` the scalar part.

mod force;
mod inertia;
mod motion;
mod pose;
mod rot;

pub use force::Force;
pub use inertia::SpatialInertia;
pub use motion::Motion;
pub use pose::Pose;
pub use rot::Rot3;

/// 3-vector of `f64` (stack allocated).
pub type Vec3 = nalgebra::Vector3<f64>;
/// 3×3 matrix of `f64` (stack allocated).
pub type Mat3 = nalgebra::Matrix3<f64>;
/// 6×6 matrix of `f64` (stack allocated), used for articulated-body inertias.
pub type Mat6 = nalgebra::Matrix6<f64>;
/// 6-vector of `f64`, spatial vector as (angular, linear).
pub type Vec6 = nalgebra::Vector6<f64>;

/// Skew-symmetric cross-product matrix `[a]×` with `[a]× b = a × b`.
#[inline]
pub fn skew(a: &Vec3) -> Mat3 {
    Mat3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}
