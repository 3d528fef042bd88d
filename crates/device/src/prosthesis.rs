//! Knee linear actuator of a trans-femoral prosthesis (seed 004 §4): an actuator between an
//! attachment point D on the thigh and E on the shank; from the knee angle and moment over the
//! gait cycle its length, velocity, force and the stroke it needs.
//!
//! Sagittal geometry, both points relative to the knee centre in their segment's axes
//! (x anterior, y proximal, m). Knee flexion θ (positive) rotates the shank by −θ about z
//! relative to the thigh (its distal end moves posteriorly), so in thigh axes
//! `E(θ) = R(−θ) e` and the actuator vector is `p(θ) = R(−θ) e − d`, its length `L = |p|`.
//! The moment arm is exact: `r = dL/dθ = p·(dp/dθ)/L` with `dp/dθ = −J R(−θ) e`,
//! `J = [[0, −1], [1, 0]]`. Virtual work `F dL = M dθ` gives the actuator force
//! `F = M / r` (F > 0 pushes, i.e. tends to lengthen the actuator; M is the internal knee
//! moment the actuator supplies, flexion positive), and `L̇ = r θ̇`.

use crate::DeviceError;
use crate::actuator::{check_time, derivative};
use crate::error::{check_finite, check_len};

/// The stroke of seed 004's actuator [m].
pub const SEED004_STROKE_M: f64 = 0.053;

/// Default minimum moment arm [m]: below it the line of action passes too near the knee
/// centre for the force to be meaningful.
pub const DEFAULT_MIN_MOMENT_ARM_M: f64 = 0.001;

/// Attachment points of the actuator, relative to the knee centre [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KneeActuatorGeometry {
    /// Point D on the thigh, thigh axes (x anterior, y proximal) [m].
    pub thigh_point: [f64; 2],
    /// Point E on the shank, shank axes (x anterior, y proximal; below the knee y < 0) [m].
    pub shank_point: [f64; 2],
}

impl KneeActuatorGeometry {
    /// The actuator vector `p = E − D` in thigh axes at knee flexion `theta` [rad].
    fn vector(&self, theta: f64) -> ([f64; 2], [f64; 2]) {
        let (s, c) = (-theta).sin_cos();
        let [ex, ey] = self.shank_point;
        let e = [c * ex - s * ey, s * ex + c * ey];
        let p = [e[0] - self.thigh_point[0], e[1] - self.thigh_point[1]];
        // dp/dθ = −J e with J (x, y) = (−y, x)
        (p, [e[1], -e[0]])
    }

    /// Actuator length `L(θ)` [m].
    pub fn length(&self, theta: f64) -> f64 {
        let (p, _) = self.vector(theta);
        p[0].hypot(p[1])
    }

    /// Moment arm `r = dL/dθ` [m/rad = m]; positive when flexion lengthens the actuator.
    pub fn moment_arm(&self, theta: f64) -> f64 {
        let (p, dp) = self.vector(theta);
        let l = p[0].hypot(p[1]);
        if l > 0.0 { (p[0] * dp[0] + p[1] * dp[1]) / l } else { 0.0 }
    }
}

/// The actuator's behaviour over a motion and its stroke check.
#[derive(Debug, Clone, PartialEq)]
pub struct ProsthesisPlan {
    /// Actuator length per sample [m].
    pub length: Vec<f64>,
    /// Actuator velocity `L̇ = r θ̇` [m/s].
    pub velocity: Vec<f64>,
    /// Moment arm `r` [m].
    pub moment_arm: Vec<f64>,
    /// Actuator force `F = M / r` [N], positive pushing.
    pub force: Vec<f64>,
    /// Shortest and longest length [m].
    pub length_range: (f64, f64),
    /// Stroke used, `L_max − L_min` [m].
    pub stroke: f64,
    /// Stroke available [m].
    pub stroke_limit: f64,
    /// Peak absolute force [N] and its sample index.
    pub peak_force: (f64, usize),
    /// Peak absolute velocity [m/s] and its sample index.
    pub peak_velocity: (f64, usize),
}

impl ProsthesisPlan {
    /// True when the motion fits the stroke.
    pub fn within_stroke(&self) -> bool {
        self.stroke <= self.stroke_limit
    }
}

/// Plans the actuator from `time` [s], knee flexion `angle` [rad] and internal knee
/// `moment` [N m] (flexion positive). Errors when the moment arm falls below
/// `min_moment_arm` [m] at some sample (the force would blow up there).
pub fn plan(
    geometry: &KneeActuatorGeometry,
    time: &[f64],
    angle: &[f64],
    moment: &[f64],
    stroke_limit: f64,
    min_moment_arm: f64,
) -> Result<ProsthesisPlan, DeviceError> {
    let n = time.len();
    check_time(time, 3)?;
    check_len("knee angle", angle, n)?;
    check_len("knee moment", moment, n)?;
    check_finite("knee angle", angle)?;
    check_finite("knee moment", moment)?;
    let pts = geometry.thigh_point.iter().chain(&geometry.shank_point);
    if pts.clone().any(|x| !x.is_finite())
        || stroke_limit.is_nan()
        || stroke_limit <= 0.0
        || min_moment_arm.is_nan()
        || min_moment_arm < 0.0
    {
        return Err(DeviceError::InvalidInput {
            what: format!(
                "attachment points {:?}, {:?}, stroke {stroke_limit} m, minimum moment arm {min_moment_arm} m",
                geometry.thigh_point, geometry.shank_point
            ),
            hint: "give finite points in m, a positive stroke and a non-negative minimum arm"
                .into(),
        });
    }
    let omega = derivative(time, angle)?;
    let mut p = ProsthesisPlan {
        length: Vec::with_capacity(n),
        velocity: Vec::with_capacity(n),
        moment_arm: Vec::with_capacity(n),
        force: Vec::with_capacity(n),
        length_range: (f64::INFINITY, f64::NEG_INFINITY),
        stroke: 0.0,
        stroke_limit,
        peak_force: (0.0, 0),
        peak_velocity: (0.0, 0),
    };
    for i in 0..n {
        let (l, r) = (geometry.length(angle[i]), geometry.moment_arm(angle[i]));
        if r.abs() < min_moment_arm || r == 0.0 {
            return Err(DeviceError::SingularMomentArm {
                sample: i,
                angle_rad: angle[i],
                moment_arm_m: r,
                min_m: min_moment_arm,
            });
        }
        let (v, f) = (r * omega[i], moment[i] / r);
        p.length_range = (p.length_range.0.min(l), p.length_range.1.max(l));
        if f.abs() > p.peak_force.0 {
            p.peak_force = (f.abs(), i);
        }
        if v.abs() > p.peak_velocity.0 {
            p.peak_velocity = (v.abs(), i);
        }
        p.length.push(l);
        p.velocity.push(v);
        p.moment_arm.push(r);
        p.force.push(f);
    }
    p.stroke = p.length_range.1 - p.length_range.0;
    Ok(p)
}
