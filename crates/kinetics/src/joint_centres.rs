//! Joint centres from markers: hip joint centre by regression on pelvic dimensions (Bell,
//! Davis, Harrington) and knee/ankle centres midway between medial and lateral markers.
//!
//! All three regressions are written in the ISB pelvis frame (Wu et al. 2002): origin at the
//! mid-point of the two ASIS, `x` anterior, `y` superior, `z` to the right (theory Eqs. K8–K11).

use nalgebra::Vector3;

use crate::KineticsError;
use crate::segment_frame::{SegmentFrame, frame_from_three};

/// Pelvic landmarks in the lab [m]. The posterior reference is the mid-point of the two PSIS
/// markers, or the sacral marker when the PSIS are absent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pelvis {
    /// Right anterior superior iliac spine (RASI).
    pub right_asis: Vector3<f64>,
    /// Left anterior superior iliac spine (LASI).
    pub left_asis: Vector3<f64>,
    /// Mid-PSIS or sacrum (SACR).
    pub posterior: Vector3<f64>,
}

impl Pelvis {
    /// The ISB pelvis frame: origin mid-ASIS, `z` from left to right ASIS, `x` anterior in the
    /// plane of the ASIS and the posterior point, `y = z × x` superior.
    pub fn frame(&self) -> Result<SegmentFrame, KineticsError> {
        let mid = 0.5 * (self.right_asis + self.left_asis);
        // Primary z towards the right ASIS, secondary x towards the front (away from posterior).
        let front = mid + (mid - self.posterior);
        frame_from_three(mid, self.right_asis, front, 2, 0)
    }
    /// Inter-ASIS distance (pelvic width, PW) [m].
    pub fn width(&self) -> f64 {
        (self.right_asis - self.left_asis).norm()
    }
    /// Distance from mid-ASIS to the posterior point (pelvic depth, PD) [m].
    pub fn depth(&self) -> f64 {
        (0.5 * (self.right_asis + self.left_asis) - self.posterior).norm()
    }
}

/// A hip-joint-centre regression.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HipRegression {
    /// Bell, Pedersen & Brand (1990) *J Biomech* 23:617–621: `(−0.19, −0.30, ±0.36) · PW`.
    Bell,
    /// Davis, Õunpuu, Tyburski & Gage (1991) *Hum Mov Sci* 10:575–587 (the Plug-in Gait
    /// hip): `C = 0.115 L − 0.0153`, `x_dis = 0.1288 L − 0.04856` [m], θ = 28.4°, β = 18°.
    Davis {
        /// Leg length ASIS to medial malleolus [m].
        leg_length: f64,
        /// Marker radius [m] (the ASIS marker sits that far off the bone).
        marker_radius: f64,
    },
    /// Harrington, Zavatsky, Lawson, Yuan & Theologis (2007) *J Biomech* 40:595–602:
    /// `x = −0.24 PD − 0.0099`, `y = −0.30 PW − 0.0109`, `z = ±(0.33 PW + 0.0073)` [m].
    Harrington,
}

/// Right and left hip joint centres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HipCentres {
    /// Right hip joint centre in the lab [m].
    pub right: Vector3<f64>,
    /// Left hip joint centre in the lab [m].
    pub left: Vector3<f64>,
}

/// Hip joint centre of the right side in the pelvis frame [m] (left: mirror `z`).
pub fn hip_centre_local(
    method: HipRegression,
    width: f64,
    depth: f64,
) -> Result<Vector3<f64>, KineticsError> {
    let positive = |name: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(KineticsError::InvalidInput {
                what: format!("{name} = {v} must be positive"),
                hint: "check the pelvic markers and subject data".into(),
            })
        }
    };
    let pw = positive("pelvic width [m]", width)?;
    Ok(match method {
        HipRegression::Bell => Vector3::new(-0.19 * pw, -0.30 * pw, 0.36 * pw),
        HipRegression::Harrington => {
            let pd = positive("pelvic depth [m]", depth)?;
            Vector3::new(-0.24 * pd - 0.0099, -0.30 * pw - 0.0109, 0.33 * pw + 0.0073)
        }
        HipRegression::Davis { leg_length, marker_radius } => {
            let l = positive("leg length [m]", leg_length)?;
            if !(marker_radius.is_finite() && marker_radius >= 0.0) {
                return Err(KineticsError::InvalidInput {
                    what: format!("marker radius = {marker_radius}"),
                    hint: "give a radius >= 0 in metres".into(),
                });
            }
            let c = 0.115 * l - 0.0153;
            let x_dis = 0.1288 * l - 0.04856;
            let (theta, beta) = (28.4f64.to_radians(), 18.0f64.to_radians());
            Vector3::new(
                -(x_dis + marker_radius) * beta.cos() + c * theta.cos() * beta.sin(),
                -(x_dis + marker_radius) * beta.sin() - c * theta.cos() * beta.cos(),
                pw / 2.0 - c * theta.sin(),
            )
        }
    })
}

/// Both hip joint centres in the lab by the chosen regression.
pub fn hip_centres(method: HipRegression, pelvis: &Pelvis) -> Result<HipCentres, KineticsError> {
    let frame = pelvis.frame()?;
    let r = hip_centre_local(method, pelvis.width(), pelvis.depth())?;
    let l = Vector3::new(r.x, r.y, -r.z);
    Ok(HipCentres { right: frame.to_lab(&r), left: frame.to_lab(&l) })
}

/// Midway between a lateral and a medial marker, e.g. the knee centre from the femoral
/// epicondyles or the ankle centre from the malleoli.
pub fn midpoint(lateral: &Vector3<f64>, medial: &Vector3<f64>) -> Vector3<f64> {
    0.5 * (lateral + medial)
}
