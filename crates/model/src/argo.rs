//! Seed 001's model of ARGO-assisted paraplegic gait (`001_94cce2797cee93b4.txt`, "Kinematics
//! Analysis", Fig. 3): four rigid segments — the stance leg, the pelvis with the insensible trunk
//! below the lesion, the swing leg, and the HAT (head, arms and trunk above the lesion) — and
//! seven coordinates tied by the reciprocal cable (Eq. 1), six independent.
//!
//! The paper's frame: X forward, Y to the left, Z up, gravity (0, 0, −g). The stance leg is the
//! right leg (the model is symmetric: mirror for a left stance). Coordinates, in DOF order:
//!
//! | coordinate | paper | joint | axis |
//! |---|---|---|---|
//! | `theta1` | θ1, whole-body axial rotation about the stance leg | stance ankle (custom) | Z |
//! | `theta2` | θ2, lateral tilt over the stance leg | stance ankle | X (after Z) |
//! | `theta3` | θ3, forward inclination over the stance leg | stance ankle | Y (after Z, X) |
//! | `theta_p` | θp, pelvis on the stance leg | stance hip (revolute) | Y |
//! | `hip_swing` | swing leg on the pelvis | swing hip (revolute) | Y |
//! | `theta4` | θ4, trunk sagittal bending at the lesion (T10) | lesion (universal) | Y |
//! | `theta5` | θ5, trunk frontal bending | lesion | X (after Y) |
//!
//! Positive rotations about +Y lean the upper end of a segment forward. The paper's θ6 is the
//! swing leg's inclination in the same plane as θ3, `θ6 = θ3 + θp + hip_swing` ([`theta6`]); the
//! cable's Eq. 1, `θ6 − θ3 = 2 θp`, is then `hip_swing = θp`: coupling [`COUPLING_NAME`] with
//! `hip_swing` dependent, so the independent coordinates are the paper's θ1, θ2, θ3, θp, θ4, θ5
//! and their six torques τ1, τ2, τ3, τp, τ4, τ5 (the paper's `τp = −τ6` is the cable carrying the
//! swing hip's moment to the stance hip).
//!
//! **Segment parameters.** The paper gives the subject (96 kg, 1.80 m, lesion T10) but no
//! segment lengths, masses or inertias (its Fig. 3 and its reference 19 are not in the text), so
//! they come from de Leva (1996) Table 4 (male), scaled to the subject by stature ([`Argo::de_leva`]):
//! leg = thigh + shank + foot (knee and ankle locked by the orthosis), pelvis = lower + middle
//! trunk (below the xiphoid, the level taken for T10), HAT = head + upper trunk + both arms.
//! The hip joint centres are [`Argo::hip_width`] apart (0.1 × stature, an assumption). The
//! orthosis's own mass is not included (the paper gives none); add it to the segments' masses if
//! known.
//!
//! Markers (seed 001 Table 1 names without spaces, as `exodyn angles --segments seed001`
//! expects) are frames of kind marker: `RHeel`, `LHeel`, `RToe`, `LToe`, `RAnkle`, `LAnkle`,
//! `RHip`, `LHip`, `RASIS`, `LASIS`, `RPSIS`, `LPSIS`, `T10`, `C7`, `TopHead`, `RShoulder`,
//! `LShoulder`, placed by assumed offsets (heel 0.05 m behind and 0.07 m below the ankle, toe
//! 0.15 m ahead of it; ASIS 0.06 m ahead and 0.12 m to each side of the pelvis midline, PSIS
//! 0.10 m behind and 0.04 m to each side).

use crate::anthropometry::{BspTable, Sex, Subject};
use crate::{
    CouplingLaw, CouplingSpec, CustomJoint, FrameKind, JointKind, JointSpec, Mat3, ModelSpec, Pose,
    TransformAxis, Vec3,
};

/// Name of the reciprocal-cable coupling.
pub const COUPLING_NAME: &str = "argo_reciprocal_cable";

/// Body mass of seed 001's subject [kg].
pub const SUBJECT_MASS: f64 = 96.0;
/// Stature of seed 001's subject [m].
pub const SUBJECT_HEIGHT: f64 = 1.80;

/// The dimensions and mass properties of the ARGO model (SI units).
#[derive(Debug, Clone, PartialEq)]
pub struct Argo {
    /// Ankle to hip joint centre, along the locked leg [m].
    pub leg_length: f64,
    /// Distance between the two hip joint centres [m].
    pub hip_width: f64,
    /// Height of the lesion joint (T10) above the hip joint centres [m].
    pub lesion_height: f64,
    /// Height of C7 above the lesion joint [m].
    pub c7_height: f64,
    /// Half the shoulder (biacromial) breadth [m].
    pub shoulder_half_width: f64,
    /// Leg mass [kg], centre of mass (leg frame: ankle origin, z to the hip) [m], inertia about
    /// the centre of mass [kg m²].
    pub leg: (f64, Vec3, Mat3),
    /// Pelvis (with the trunk below the lesion): mass, centre of mass (pelvis frame: origin at
    /// the stance hip, y to the swing hip, z up), inertia.
    pub pelvis: (f64, Vec3, Mat3),
    /// HAT: mass, centre of mass (HAT frame: origin at the lesion joint, z up), inertia.
    pub hat: (f64, Vec3, Mat3),
}

/// A part of a combined segment: mass, centre of mass and inertia about it (principal, in the
/// combined segment's axes).
struct Part {
    mass: f64,
    com: Vec3,
    inertia: Mat3,
}

/// Parallel-axis theorem: the combined mass, centre of mass and inertia about it.
fn combine(parts: &[Part]) -> (f64, Vec3, Mat3) {
    let m: f64 = parts.iter().map(|p| p.mass).sum();
    let c = parts.iter().fold(Vec3::zeros(), |acc, p| acc + p.com * p.mass) / m;
    let mut i = Mat3::zeros();
    for p in parts {
        let d = p.com - c;
        i += p.inertia + p.mass * (Mat3::identity() * d.dot(&d) - d * d.transpose());
    }
    (m, c, i)
}

impl Argo {
    /// The model's parameters for a subject of `mass` [kg] and `height` [m] from de Leva (1996)
    /// Table 4 (male). Errors only for a non-positive mass or height.
    pub fn de_leva(
        mass: f64,
        height: f64,
    ) -> Result<Argo, crate::anthropometry::AnthropometryError> {
        let s = Subject::new(mass, height)?;
        let t = BspTable::DeLeva(Sex::Male);
        let seg = |name: &str| s.scale(t, name);
        // inertia about the COM with the long axis along z: [sagittal about y, transverse about x,
        // longitudinal about z] (the longitudinal moment of a segment without one: transverse/10)
        let diag = |si: &crate::anthropometry::SegmentInertia| {
            let [sag, tr, lo] = si.inertia_com;
            let (sag, tr) = (sag.unwrap_or(0.0), tr.unwrap_or(0.0));
            Mat3::from_diagonal(&Vec3::new(tr, sag, lo.unwrap_or(0.1 * tr)))
        };
        let (thigh, shank, foot) = (seg("Thigh")?, seg("Shank")?, seg("Foot")?);
        let leg_length = thigh.length + shank.length;
        let z = |h: f64| Vec3::new(0.0, 0.0, h);
        let leg = combine(&[
            // proximal ends: knee for the shank, hip for the thigh (leg frame origin at the ankle)
            Part {
                mass: shank.mass,
                com: z(shank.length - shank.com_from_proximal),
                inertia: diag(&shank),
            },
            Part {
                mass: thigh.mass,
                com: z(leg_length - thigh.com_from_proximal),
                inertia: diag(&thigh),
            },
            Part {
                mass: foot.mass,
                // foot long axis forward (x): its inertia axes rotated accordingly
                com: Vec3::new(foot.com_from_proximal - 0.05, 0.0, -0.05),
                inertia: {
                    let d = diag(&foot);
                    Mat3::from_diagonal(&Vec3::new(d[(2, 2)], d[(1, 1)], d[(0, 0)]))
                },
            },
        ]);
        let hip_width = 0.1 * height;
        let (lower, middle) = (seg("Lower trunk")?, seg("Middle trunk")?);
        let lesion_height = lower.length + middle.length;
        let mid = Vec3::new(0.0, hip_width / 2.0, 0.0);
        // proximal ends: omphalion for the lower trunk, xiphoid for the middle trunk (both above)
        let pelvis = combine(&[
            Part {
                mass: lower.mass,
                com: mid + z(lower.length - lower.com_from_proximal),
                inertia: diag(&lower),
            },
            Part {
                mass: middle.mass,
                com: mid + z(lesion_height - middle.com_from_proximal),
                inertia: diag(&middle),
            },
        ]);
        let (upper, head, arm, fore, hand) =
            (seg("Upper trunk")?, seg("Head")?, seg("Upper arm")?, seg("Forearm")?, seg("Hand")?);
        let c7_height = upper.length;
        // half the biacromial breadth, 0.259 × stature (Drillis & Contini 1966)
        let shoulder_y = 0.5 * 0.259 * height;
        let arm_parts = |side: f64| {
            let y = side * shoulder_y;
            [
                Part {
                    mass: arm.mass,
                    com: Vec3::new(0.0, y, upper.length - arm.com_from_proximal),
                    inertia: diag(&arm),
                },
                Part {
                    mass: fore.mass,
                    com: Vec3::new(0.0, y, upper.length - arm.length - fore.com_from_proximal),
                    inertia: diag(&fore),
                },
                Part {
                    mass: hand.mass,
                    com: Vec3::new(
                        0.0,
                        y,
                        upper.length - arm.length - fore.length - hand.com_from_proximal,
                    ),
                    inertia: diag(&hand),
                },
            ]
        };
        let [a1, a2, a3] = arm_parts(1.0);
        let [a4, a5, a6] = arm_parts(-1.0);
        let hat = combine(&[
            // upper trunk from the suprasternale (top) down to the xiphoid (the lesion joint)
            Part {
                mass: upper.mass,
                com: z(upper.length - upper.com_from_proximal),
                inertia: diag(&upper),
            },
            // head from the vertex down to the mid-gonion, sitting on top of the upper trunk
            Part {
                mass: head.mass,
                com: z(upper.length + head.length - head.com_from_proximal),
                inertia: diag(&head),
            },
            a1,
            a2,
            a3,
            a4,
            a5,
            a6,
        ]);
        Ok(Argo {
            leg_length,
            hip_width,
            lesion_height,
            c7_height,
            shoulder_half_width: shoulder_y,
            leg,
            pelvis,
            hat,
        })
    }

    /// The model spec (see the module doc); name `argo`.
    pub fn spec(&self) -> ModelSpec {
        let mut s = ModelSpec::new("argo", Vec3::new(0.0, 0.0, -crate::samples::G));
        let (x, y, z) = (Vec3::x(), Vec3::y(), Vec3::z());
        let ankle = CustomJoint {
            rotations: [
                TransformAxis::coordinate(z, 0),
                TransformAxis::coordinate(x, 1),
                TransformAxis::coordinate(y, 2),
            ],
            translations: [
                TransformAxis::fixed(x),
                TransformAxis::fixed(y),
                TransformAxis::fixed(z),
            ],
        };
        let mut stance_ankle = JointSpec::new("stance_ankle", JointKind::Custom(ankle));
        stance_ankle.coordinates = vec!["theta1".into(), "theta2".into(), "theta3".into()];
        let (m, c, i) = self.leg;
        s.segment("stance_leg", None, stance_ankle, m, c, i);
        let (m, c, i) = self.pelvis;
        s.segment(
            "pelvis",
            Some("stance_leg"),
            JointSpec::new("theta_p", JointKind::Revolute { axis: y })
                .at(Pose::from_translation(Vec3::new(0.0, 0.0, self.leg_length))),
            m,
            c,
            i,
        );
        let (m, c, i) = self.leg;
        // the swing leg's frame matches the stance leg's (origin at its ankle, z to its hip),
        // so its joint child frame is at the hip end
        s.segment(
            "swing_leg",
            Some("pelvis"),
            JointSpec::new("hip_swing", JointKind::Revolute { axis: y })
                .at(Pose::from_translation(Vec3::new(0.0, self.hip_width, 0.0)))
                .in_child(Pose::from_translation(Vec3::new(0.0, 0.0, self.leg_length))),
            m,
            c,
            i,
        );
        let mut lesion = JointSpec::new("lesion", JointKind::Universal { axis1: y, axis2: x })
            .at(Pose::from_translation(Vec3::new(0.0, self.hip_width / 2.0, self.lesion_height)));
        lesion.coordinates = vec!["theta4".into(), "theta5".into()];
        let (m, c, i) = self.hat;
        s.segment("hat", Some("pelvis"), lesion, m, c, i);
        let marker = |s: &mut ModelSpec, name: &str, seg: &str, p: Vec3| {
            s.frame(name, seg, p, FrameKind::Marker);
        };
        let (l, w) = (self.leg_length, self.hip_width);
        let mid = w / 2.0;
        marker(&mut s, "RAnkle", "stance_leg", Vec3::new(0.0, -0.05, 0.0));
        marker(&mut s, "RHeel", "stance_leg", Vec3::new(-0.05, 0.0, -0.07));
        marker(&mut s, "RToe", "stance_leg", Vec3::new(0.15, 0.0, -0.07));
        marker(&mut s, "RHip", "stance_leg", Vec3::new(0.0, -0.05, l));
        marker(&mut s, "LAnkle", "swing_leg", Vec3::new(0.0, 0.05, 0.0));
        marker(&mut s, "LHeel", "swing_leg", Vec3::new(-0.05, 0.0, -0.07));
        marker(&mut s, "LToe", "swing_leg", Vec3::new(0.15, 0.0, -0.07));
        marker(&mut s, "LHip", "pelvis", Vec3::new(0.0, w + 0.05, 0.0));
        marker(&mut s, "RASIS", "pelvis", Vec3::new(0.06, mid - 0.12, 0.08));
        marker(&mut s, "LASIS", "pelvis", Vec3::new(0.06, mid + 0.12, 0.08));
        marker(&mut s, "RPSIS", "pelvis", Vec3::new(-0.10, mid - 0.04, 0.10));
        marker(&mut s, "LPSIS", "pelvis", Vec3::new(-0.10, mid + 0.04, 0.10));
        marker(&mut s, "T10", "hat", Vec3::new(-0.10, 0.0, 0.0));
        marker(&mut s, "C7", "hat", Vec3::new(-0.08, 0.0, self.c7_height));
        marker(&mut s, "TopHead", "hat", Vec3::new(0.0, 0.0, self.c7_height + 0.23));
        let sh = self.shoulder_half_width;
        marker(&mut s, "RShoulder", "hat", Vec3::new(0.0, -sh, self.c7_height - 0.02));
        marker(&mut s, "LShoulder", "hat", Vec3::new(0.0, sh, self.c7_height - 0.02));
        s
    }
}

/// The reciprocal cable (seed 001 Eq. 1 in the model's coordinates): `hip_swing − θp = 0`,
/// `hip_swing` dependent.
pub fn coupling() -> CouplingSpec {
    CouplingSpec {
        name: COUPLING_NAME.into(),
        dependent: "hip_swing".into(),
        law: CouplingLaw::Linear {
            terms: vec![("hip_swing".into(), 1.0), ("theta_p".into(), -1.0)],
            constant: 0.0,
        },
    }
}

/// The paper's θ6 [rad] from the model's coordinates: `θ6 = θ3 + θp + hip_swing`.
pub fn theta6(theta3: f64, theta_p: f64, hip_swing: f64) -> f64 {
    theta3 + theta_p + hip_swing
}

/// The paper's θ6 as a linear expression of the model's coordinates (for studies that hold θ6).
pub fn theta6_terms() -> Vec<(String, f64)> {
    vec![("theta3".into(), 1.0), ("theta_p".into(), 1.0), ("hip_swing".into(), 1.0)]
}

/// Seed 001's subject (96 kg, 1.80 m).
pub fn seed001() -> Argo {
    Argo::de_leva(SUBJECT_MASS, SUBJECT_HEIGHT).expect("positive constants") // ok: constant positive mass and height
}
