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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn static_pendulum_hangs_with_its_weight() {
        // A 2 kg rod hanging still from a pivot 0.5 m above its centre of mass.
        let s = SegmentState {
            mass: 2.0,
            inertia: Matrix3::from_diagonal(&Vector3::new(0.1, 0.1, 0.02)),
            com: Vector3::zeros(),
            com_acceleration: Vector3::zeros(),
            angular_velocity: Vector3::zeros(),
            angular_acceleration: Vector3::zeros(),
            joint: Vector3::new(0.0, 0.5, 0.0),
        };
        let g = Vector3::new(0.0, -9.81, 0.0);
        let mut out = [JointLoad::default()];
        solve_chain(&[s], &Wrench::default(), &g, &mut out).unwrap();
        assert!((out[0].force - Vector3::new(0.0, 19.62, 0.0)).norm() < 1e-12);
        assert!(out[0].moment.norm() < 1e-12);
        // Centre of mass 0.1 m to the right of the pivot: gravity turns it clockwise (−z), so
        // the pivot must hold +m g · 0.1 about z.
        let s2 = SegmentState { joint: Vector3::new(-0.1, 0.5, 0.0), ..s };
        solve_chain(&[s2], &Wrench::default(), &g, &mut out).unwrap();
        assert!((out[0].moment.z - 0.1 * 19.62).abs() < 1e-12, "{}", out[0].moment);
        let mut short = [];
        assert!(solve_chain(&[s2], &Wrench::default(), &g, &mut short).is_err());
    }

    /// Bottom-up from a ground reaction made consistent with the chain's motion and top-down
    /// from the free head end must give the same joint loads (opposite signs: each is the load
    /// on the other segment), and bottom-up must leave nothing at the free end.
    #[test]
    fn bottom_up_and_top_down_agree() {
        let v = |x: f64, y: f64, z: f64| Vector3::new(x, y, z);
        let inertia = |a: f64, b: f64, c: f64, d: f64| {
            let m = Matrix3::new(a, d, 0.0, d, b, 0.0, 0.0, 0.0, c);
            m * m.transpose() * 0.5 // symmetric positive definite, not diagonal
        };
        let (ankle, knee, hip, head) =
            (v(0.05, 0.08, 0.1), v(0.1, 0.5, 0.11), v(0.08, 0.92, 0.1), v(0.1, 1.7, 0.0));
        let cop = v(0.12, 0.0, 0.1);
        let seg = |mass: f64,
                   i: Matrix3<f64>,
                   com: Vector3<f64>,
                   a: Vector3<f64>,
                   w: Vector3<f64>,
                   al: Vector3<f64>| SegmentState {
            mass,
            inertia: i,
            com,
            com_acceleration: a,
            angular_velocity: w,
            angular_acceleration: al,
            joint: Vector3::zeros(),
        };
        let foot = seg(
            1.0,
            inertia(0.05, 0.1, 0.08, 0.01),
            v(0.1, 0.05, 0.1),
            v(1.0, -2.0, 0.3),
            v(0.5, 1.0, -3.0),
            v(10.0, -5.0, 20.0),
        );
        let shank = seg(
            3.5,
            inertia(0.2, 0.05, 0.2, 0.02),
            v(0.08, 0.3, 0.1),
            v(0.5, 1.0, -0.2),
            v(0.2, -0.3, 2.0),
            v(-3.0, 2.0, 15.0),
        );
        let thigh = seg(
            8.0,
            inertia(0.3, 0.1, 0.3, 0.05),
            v(0.09, 0.7, 0.1),
            v(-0.4, 0.6, 0.1),
            v(-0.1, 0.4, -1.0),
            v(1.0, 4.0, -8.0),
        );
        let hat = seg(
            45.0,
            inertia(1.5, 0.4, 1.4, 0.1),
            v(0.1, 1.3, 0.05),
            v(0.3, -0.5, 0.05),
            v(0.05, 0.1, 0.3),
            v(0.5, -1.0, 2.0),
        );
        let g = v(0.0, -9.80665, 0.0);
        let up = [
            SegmentState { joint: ankle, ..foot },
            SegmentState { joint: knee, ..shank },
            SegmentState { joint: hip, ..thigh },
            SegmentState { joint: head, ..hat },
        ];
        let grf = required_external_load(&up, &g, &cop);
        let mut bu = [JointLoad::default(); 4];
        solve_chain(&up, &grf, &g, &mut bu).unwrap();
        assert!(bu[3].force.norm() < 1e-10 && bu[3].moment.norm() < 1e-10, "{:?}", bu[3]);
        let down = [
            SegmentState { joint: hip, ..hat },
            SegmentState { joint: knee, ..thigh },
            SegmentState { joint: ankle, ..shank },
            SegmentState { joint: cop, ..foot },
        ];
        let mut td = [JointLoad::default(); 4];
        solve_chain(&down, &Wrench { point: head, ..Default::default() }, &g, &mut td).unwrap();
        // Pairs (bottom-up index, top-down index) of the same joint: ankle, knee, hip.
        for (b, t) in [(0usize, 2usize), (1, 1), (2, 0)] {
            assert!((bu[b].force + td[t].force).norm() < 1e-9, "joint {b}");
            assert!((bu[b].moment + td[t].moment).norm() < 1e-9, "joint {b}");
        }
        // Top-down ends with the ground reaction on the foot at the centre of pressure.
        assert!(
            (td[3].force - grf.force).norm() < 1e-9 && (td[3].moment - grf.moment).norm() < 1e-9
        );
    }
}
