//! Internal joint moments and powers of CGM 1.0 (docs/theory/cgm1.md Eqs. C12–C14): segment
//! by segment Newton–Euler from the ground reaction on the foot up to the hip
//! ([`crate::newton_euler::solve_chain`]), Dempster's segment parameters as Plug-in Gait uses
//! them (mass fractions foot 0.0145, shank 0.0465, thigh 0.100 of body mass; centres of mass at
//! 0.5 of ankle→toe, and 0.567 of the joint line from the proximal joint of shank and thigh
//! ([`COM_FRACTION`]); transverse radii of gyration 0.475, 0.302, 0.323 of the segment length,
//! none about the long axis), and segment velocities and accelerations by central
//! differences of the segment frames.
//!
//! Each joint's moment is the moment the proximal segment exerts on the distal one about the
//! joint centre, resolved in the distal segment's frame `(M_x, M_y, M_z)` and given as
//! components along the joint's angles (positive in the direction of the positive angle, the
//! left side mirrored as the angles are): hip `[−M_y, ±M_x, ±M_z]` (flexion, adduction,
//! internal rotation), knee `[M_y, ±M_x, ±M_z]` (flexion, varus, internal rotation), ankle
//! `[−M_y, ∓M_x, ±M_z]` (dorsiflexion, inversion, internal rotation); upper signs right. The
//! joint power is `M · (ω_distal − ω_proximal)`.

use nalgebra::{Matrix3, Vector3};

use super::RIGHT;
use super::frames::Cgm1Pose;
use crate::newton_euler::{JointLoad, SegmentState, Wrench, solve_chain};
use crate::segment_frame::SegmentFrame;

/// Mass fractions of body mass: foot, shank, thigh (Dempster via Winter 2009 Table 4.1).
pub const MASS_FRACTION: [f64; 3] = [0.0145, 0.0465, 0.100];
/// Transverse radii of gyration about the centre of mass, fraction of segment length.
pub const RADIUS_OF_GYRATION: [f64; 3] = [0.475, 0.302, 0.323];
/// Centre of mass along the segment: the foot's from the ankle centre toward the toe; the
/// shank's and thigh's from the proximal joint toward the distal one, as Plug-in Gait applies
/// its table's 0.567 (docs/validation.md: measured from the distal joint, Dempster's anatomical
/// placement, the swing-phase moments differ from Plug-in Gait's by 0.055–0.066 N·m/kg RMS
/// instead of 0.044–0.049).
pub const COM_FRACTION: [f64; 3] = [0.5, 0.567, 0.567];

/// One side's moments [N·m] (per frame: hip, knee, ankle, each along its three angles) and
/// joint powers [W] (hip, knee, ankle); NaN where the pose or the foot's load is unknown.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LegKinetics {
    /// `moments[f][j][k]`: frame `f`, joint `j` (0 hip, 1 knee, 2 ankle), component `k`.
    pub moments: Vec<[[f64; 3]; 3]>,
    /// `powers[f][j]`: frame `f`, joint `j` [W].
    pub powers: Vec<[f64; 3]>,
}

fn vee(w: &Matrix3<f64>) -> Vector3<f64> {
    0.5 * Vector3::new(w[(2, 1)] - w[(1, 2)], w[(0, 2)] - w[(2, 0)], w[(1, 0)] - w[(0, 1)])
}

/// Angular velocities [rad/s] of a frame sequence by central differences (`ω^ = Ṙ Rᵀ`).
fn angular_velocity(frames: &[Option<Matrix3<f64>>], rate: f64) -> Vec<Option<Vector3<f64>>> {
    (0..frames.len())
        .map(|f| {
            if f == 0 || f + 1 >= frames.len() {
                return None;
            }
            let (a, b, c) = (frames[f - 1]?, frames[f]?, frames[f + 1]?);
            Some(vee(&((c - a) * (0.5 * rate) * b.transpose())))
        })
        .collect()
}

/// Zero-lag low-pass of each run of known values of a vector series, in place.
fn smooth(x: &mut [Option<Vector3<f64>>], cutoff_hz: f64, rate: f64) {
    let Ok(mut filter) = exodyn_signal::ZeroLag::lowpass(4, cutoff_hz, rate) else { return };
    let mut start = 0;
    while start < x.len() {
        if x[start].is_none() {
            start += 1;
            continue;
        }
        let end = (start..x.len()).find(|&i| x[i].is_none()).unwrap_or(x.len());
        for a in 0..3 {
            let mut v: Vec<f64> = x[start..end].iter().map(|p| p.map_or(0.0, |p| p[a])).collect();
            if filter.filter_in_place(&mut v).is_ok() {
                for (p, y) in x[start..end].iter_mut().zip(v) {
                    if let Some(p) = p {
                        p[a] = y;
                    }
                }
            }
        }
        start = end;
    }
}

fn central<T: Copy + std::ops::Sub<Output = T> + std::ops::Mul<f64, Output = T>>(
    x: &[Option<T>],
    f: usize,
    rate: f64,
) -> Option<T> {
    if f == 0 || f + 1 >= x.len() {
        return None;
    }
    Some((x[f + 1]? - x[f - 1]?) * (0.5 * rate))
}

/// Moments and powers of side `side` over the trial: `poses` per frame, `loads` the ground
/// reaction on that foot per frame (force and moment about the lab origin, `point` unused;
/// `None` where unknown; a zero wrench in swing), body `mass` [kg], frame `rate` [Hz],
/// `gravity` [m/s²]; with `smoothing_hz`, the centres of mass and angular velocities are
/// low-pass filtered (4th-order zero-lag Butterworth) over each run of known frames before
/// they are differentiated.
pub fn leg_kinetics(
    poses: &[Option<Cgm1Pose>],
    loads: &[Option<Wrench>],
    side: usize,
    mass: f64,
    rate: f64,
    gravity: &Vector3<f64>,
    smoothing_hz: Option<f64>,
) -> LegKinetics {
    let n = poses.len();
    let seg = |p: &Cgm1Pose, j: usize| -> SegmentFrame {
        match j {
            0 => p.foot[side],
            1 => p.shank[side],
            _ => p.thigh[side],
        }
    };
    // centre of mass and length of foot (0), shank (1), thigh (2)
    let geometry = |p: &Cgm1Pose, j: usize| -> (Vector3<f64>, f64) {
        let (distal, proximal) = match j {
            0 => (p.ankle[side], p.toe[side]),
            1 => (p.ankle[side], p.knee[side]),
            _ => (p.knee[side], p.hip[side]),
        };
        // the foot's fraction runs from the ankle, the shank's and thigh's from the proximal joint
        let from_distal = if j == 0 { COM_FRACTION[j] } else { 1.0 - COM_FRACTION[j] };
        (distal + from_distal * (proximal - distal), (proximal - distal).norm())
    };
    let mut com: [Vec<Option<Vector3<f64>>>; 3] = Default::default();
    let mut rot: [Vec<Option<Matrix3<f64>>>; 4] = Default::default();
    for p in poses {
        for j in 0..3 {
            com[j].push(p.as_ref().map(|p| geometry(p, j).0));
            rot[j].push(p.as_ref().map(|p| seg(p, j).rotation));
        }
        rot[3].push(p.as_ref().map(|p| p.pelvis.rotation));
    }
    let mut omega: Vec<Vec<Option<Vector3<f64>>>> =
        rot.iter().map(|r| angular_velocity(r, rate)).collect();
    if let Some(fc) = smoothing_hz {
        for c in com.iter_mut() {
            smooth(c, fc, rate);
        }
        for w in omega.iter_mut() {
            smooth(w, fc, rate);
        }
    }
    let velocity: Vec<Vec<Option<Vector3<f64>>>> =
        com.iter().map(|c| (0..n).map(|f| central(c, f, rate)).collect()).collect();
    let k = if side == RIGHT { 1.0 } else { -1.0 };
    let mut out =
        LegKinetics { moments: vec![[[f64::NAN; 3]; 3]; n], powers: vec![[f64::NAN; 3]; n] };
    let mut states = [SegmentState {
        mass: 0.0,
        inertia: Matrix3::zeros(),
        com: Vector3::zeros(),
        com_acceleration: Vector3::zeros(),
        angular_velocity: Vector3::zeros(),
        angular_acceleration: Vector3::zeros(),
        joint: Vector3::zeros(),
    }; 3];
    let mut joint_loads = [JointLoad::default(); 3];
    for f in 0..n {
        let (Some(p), Some(load)) = (poses[f].as_ref(), loads.get(f).copied().flatten()) else {
            continue;
        };
        let mut ok = true;
        for j in 0..3 {
            let (c, length) = geometry(p, j);
            let (Some(a), Some(w), Some(dw)) =
                (central(&velocity[j], f, rate), omega[j][f], central(&omega[j], f, rate))
            else {
                ok = false;
                break;
            };
            let m = MASS_FRACTION[j] * mass;
            let i_t = m * (RADIUS_OF_GYRATION[j] * length).powi(2);
            // the foot's long axis is its x, the shank's and thigh's their z
            let local = if j == 0 {
                Matrix3::from_diagonal(&Vector3::new(0.0, i_t, i_t))
            } else {
                Matrix3::from_diagonal(&Vector3::new(i_t, i_t, 0.0))
            };
            let r = seg(p, j).rotation;
            let joint = match j {
                0 => p.ankle[side],
                1 => p.knee[side],
                _ => p.hip[side],
            };
            states[j] = SegmentState {
                mass: m,
                inertia: r * local * r.transpose(),
                com: c,
                com_acceleration: a,
                angular_velocity: w,
                angular_acceleration: dw,
                joint,
            };
        }
        if !ok {
            continue;
        }
        let start = Wrench { force: load.force, moment: load.moment, point: Vector3::zeros() };
        if solve_chain(&states, &start, gravity, &mut joint_loads).is_err() {
            continue;
        }
        // joint_loads[0]: on the foot at the ankle; [1]: on the shank at the knee; [2]: on the
        // thigh at the hip
        for (j, joint) in [2usize, 1, 0].into_iter().enumerate() {
            let distal = seg(p, joint).rotation;
            let m = joint_loads[joint].moment_in(&distal);
            out.moments[f][j] = match j {
                0 => [-m.y, k * m.x, k * m.z],
                1 => [m.y, k * m.x, k * m.z],
                _ => [-m.y, -k * m.x, k * m.z],
            };
            let proximal = if joint == 2 { 3 } else { joint + 1 };
            if let (Some(wd), Some(wp)) = (omega[joint][f], omega[proximal][f]) {
                out.powers[f][j] = joint_loads[joint].moment.dot(&(wd - wp));
            }
        }
    }
    out
}
