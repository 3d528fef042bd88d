//! Segment-wise Newton–Euler inverse dynamics of an open chain: from a known load at one end
//! (the ground reaction at the foot, or nothing at a free end), each segment's unknown joint
//! load at the other end, segment by segment (seed 004 Eqs. 6–7; seed 002 Eq. 11; Winter 2009
//! ch. 5). No generalized coordinates are needed: only each segment's mass, inertia, centre of
//! mass kinematics and angular kinematics, all in the lab frame.
//!
//! For segment `i` with the already known load `(F_in, M_in)` acting at point `p_in` and the
//! unknown joint load `(F_out, M_out)` at its outward joint `p_out` (theory Eqs. D1–D2):
//!
//! `F_out = m (a − g) − F_in`
//! `M_out = I α + ω × I ω − M_in − (p_in − c) × F_in − (p_out − c) × F_out`
//!
//! where `M_out` is the moment about `p_out`. The next segment receives `(−F_out, −M_out)` at the
//! same point (Newton's third law). Bottom-up (foot first, load = ground reaction at the centre
//! of pressure) and top-down (head end first, load = 0) are the same recursion in opposite orders.

use nalgebra::{Matrix3, Vector3};

use crate::KineticsError;

/// Kinematic and inertial state of one segment at one instant, all in the lab frame (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentState {
    /// Mass [kg].
    pub mass: f64,
    /// Inertia tensor about the centre of mass, lab axes [kg·m²] (`R I_local Rᵀ`).
    pub inertia: Matrix3<f64>,
    /// Centre of mass position [m].
    pub com: Vector3<f64>,
    /// Centre of mass acceleration [m/s²].
    pub com_acceleration: Vector3<f64>,
    /// Angular velocity [rad/s].
    pub angular_velocity: Vector3<f64>,
    /// Angular acceleration [rad/s²].
    pub angular_acceleration: Vector3<f64>,
    /// The joint through which the recursion leaves this segment (its outward joint centre) [m].
    pub joint: Vector3<f64>,
}

/// A load: a force applied at a point plus a free moment.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wrench {
    /// Force [N].
    pub force: Vector3<f64>,
    /// Free moment (couple) [N·m].
    pub moment: Vector3<f64>,
    /// Point of application of the force [m] (e.g. the centre of pressure).
    pub point: Vector3<f64>,
}

/// The load a segment receives at its outward joint from the next segment, moment about the
/// joint centre, lab axes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct JointLoad {
    /// Joint reaction (intersegmental) force on the segment [N].
    pub force: Vector3<f64>,
    /// Net joint moment on the segment about the joint centre [N·m].
    pub moment: Vector3<f64>,
}

impl JointLoad {
    /// The moment resolved on the axes of a frame (rotation frame-to-lab): `Rᵀ M`.
    pub fn moment_in(&self, frame: &Matrix3<f64>) -> Vector3<f64> {
        frame.transpose() * self.moment
    }
}

/// Solves the chain `segments` (in recursion order) from the known load `start` on the first
/// segment; writes the load each segment receives at its outward joint into `out`
/// (`out.len() == segments.len()`). No allocation.
pub fn solve_chain(
    segments: &[SegmentState],
    start: &Wrench,
    gravity: &Vector3<f64>,
    out: &mut [JointLoad],
) -> Result<(), KineticsError> {
    if out.len() != segments.len() {
        return Err(KineticsError::Mismatch {
            what: format!("{} segments but room for {} joint loads", segments.len(), out.len()),
        });
    }
    let (mut f_in, mut m_in, mut p_in) = (start.force, start.moment, start.point);
    for (s, load) in segments.iter().zip(out.iter_mut()) {
        // F_out = m (a − g) − F_in  (Eq. D1)
        let f_out = s.mass * (s.com_acceleration - gravity) - f_in;
        // M_out = I α + ω × I ω − M_in − (p_in − c) × F_in − (p_out − c) × F_out  (Eq. D2)
        let iw = s.inertia * s.angular_velocity;
        let m_out = s.inertia * s.angular_acceleration + s.angular_velocity.cross(&iw)
            - m_in
            - (p_in - s.com).cross(&f_in)
            - (s.joint - s.com).cross(&f_out);
        *load = JointLoad { force: f_out, moment: m_out };
        // The next segment receives the opposite load at the same joint.
        f_in = -f_out;
        m_in = -m_out;
        p_in = s.joint;
    }
    Ok(())
}

/// Net external load on a whole chain needed for its motion (the load `start` that makes the
/// last joint load vanish): `F = Σ mᵢ (aᵢ − g)`, moment about `point` of the rates of change of
/// angular momentum and of the gravity-corrected linear ones. Used to make a synthetic ground
/// reaction consistent with a free chain, and to compute residuals.
pub fn required_external_load(
    segments: &[SegmentState],
    gravity: &Vector3<f64>,
    point: &Vector3<f64>,
) -> Wrench {
    let mut force = Vector3::zeros();
    let mut moment = Vector3::zeros();
    for s in segments {
        let f = s.mass * (s.com_acceleration - gravity);
        force += f;
        moment += s.inertia * s.angular_acceleration
            + s.angular_velocity.cross(&(s.inertia * s.angular_velocity));
        moment += (s.com - point).cross(&f);
    }
    Wrench { force, moment, point: *point }
}
