//! Seed 000's patient + exoskeleton model as a floating sagittal 7-segment model with its three
//! phases as contact constraint sets.
//!
//! Segments: HAT (head–arms–trunk, with the pelvis), thigh, shank and foot of each leg. The HAT
//! moves on a planar joint `pelvis` (coordinates `pelvis_tx`, `pelvis_ty` [m]: the hip centre
//! in the world; `pelvis_tilt` [rad]); each leg hangs from the hip on revolute joints about +z
//! named as OpenSim's gait models name them, with OpenSim's signs (x forward, y up, z right):
//! `hip_flexion_s` (flexion +), `knee_angle_s` (extension +, so flexion is negative),
//! `ankle_angle_s` (dorsiflexion +), s ∈ {r, l}. At q = 0 the model stands upright with the
//! feet flat. 9 DOFs: 3 unactuated base DOFs and 6 actuated joints.
//!
//! Inertial parameters: seed 000 Table 2 (`exodyn_model::samples::SEED000`, a 70.6 kg model of
//! a 1.77 m subject), scaled to the subject: masses by `M / 70.595`, lengths by `H / 1.77`,
//! moments of inertia by both (`m L²`). Device segments add mass and inertia at the human
//! segment's centre of mass (seed 000 §3: the exoskeleton leg segments' mass and inertia as
//! fractions of the human's).

#![allow(clippy::needless_range_loop, clippy::too_many_arguments)] // index notation of the equations; solver entry points take the state and its options
use exodyn_model::samples::SEED000;
use exodyn_model::{
    ConstraintSetSpec, ConstraintSpec, FootContact, FrameKind, JointKind, JointSpec, Mat3,
    ModelSpec, PointSpec, Pose, Vec3,
};

/// Height of the subjects of seed 000's Table 2 [m] (177 ± 3 cm).
pub const TABLE2_HEIGHT_M: f64 = 1.77;

/// Total mass of seed 000's Table 2 model [kg]: `m_h + 2 (m_t + m_s + m_f)`.
pub fn table2_mass() -> f64 {
    SEED000.m_h + 2.0 * (SEED000.m_t + SEED000.m_s + SEED000.m_f)
}

/// Mass and moment of inertia (about its centre of mass, sagittal) of one segment kind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentInertia {
    /// Mass [kg].
    pub mass: f64,
    /// Moment of inertia about the centre of mass, about z [kg m²].
    pub inertia: f64,
}

/// The four segment kinds, in the order of seed 000's Eq. 8 (foot, shank, thigh, HAT).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SegmentKind {
    /// Foot.
    Foot,
    /// Shank.
    Shank,
    /// Thigh.
    Thigh,
    /// Head, arms and trunk.
    Hat,
}

impl SegmentKind {
    /// The four kinds.
    pub const ALL: [SegmentKind; 4] =
        [SegmentKind::Foot, SegmentKind::Shank, SegmentKind::Thigh, SegmentKind::Hat];

    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            SegmentKind::Foot => "foot",
            SegmentKind::Shank => "shank",
            SegmentKind::Thigh => "thigh",
            SegmentKind::Hat => "hat",
        }
    }
}

/// A torso on the HAT, driven kinematically by the trial's `lumbar_extension` (a rotation about
/// z at the lumbar joint; at 0 the torso frame is the HAT's). Its motion is prescribed, so it
/// enters the model's equations as the wrench it needs from the HAT (its mass times the
/// acceleration of its centre of mass minus gravity, and its moment) added to the base rows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Torso {
    /// Mass [kg].
    pub mass: f64,
    /// Moment of inertia about its centre of mass, about z [kg m²].
    pub inertia: f64,
    /// The lumbar joint in the HAT frame (origin at the hip centre, y up) [m].
    pub joint: [f64; 2],
    /// Centre of mass in the torso frame (origin at the lumbar joint) [m].
    pub com: [f64; 2],
}

/// OpenSim's gait2354 scaled to subject01 (`subject01_simbody.osim`, 1.803 m): pelvis and torso
/// masses [kg], their centres of mass and the lumbar (back) joint relative to the hip centre
/// [m], I_zz about the centres of mass [kg m²] (Anderson & Pandy's trunk), used to split a HAT.
mod gait2354 {
    pub const HEIGHT: f64 = 1.8034;
    pub const PELVIS_MASS: f64 = 11.3751712907406;
    pub const TORSO_MASS: f64 = 33.0684545650479;
    /// Pelvis COM (−0.0724376, 0) minus hip (−0.0724376, −0.0677245).
    pub const PELVIS_COM: [f64; 2] = [0.0, 0.0677245];
    pub const PELVIS_I: f64 = 0.0559245;
    /// Back joint (−0.103175, 0.083503) minus hip.
    pub const BACK: [f64; 2] = [-0.0307374, 0.1512275];
    pub const TORSO_COM: [f64; 2] = [-0.0323916, 0.34551];
    pub const TORSO_I: f64 = 1.38256;
}

/// The subject's segment parameters (human only) and the device's additions.
#[derive(Debug, Clone, PartialEq)]
pub struct ExoParameters {
    /// Human segments: foot, shank, thigh, HAT (index = [`SegmentKind`] order).
    pub human: [SegmentInertia; 4],
    /// Device segments added to the human ones, same order (zero: no device).
    pub device: [SegmentInertia; 4],
    /// Shank length (ankle–knee) [m].
    pub l_s: f64,
    /// Thigh length (knee–hip) [m].
    pub l_t: f64,
    /// Ankle to shank centre of mass [m].
    pub l_gs: f64,
    /// Knee to thigh centre of mass [m].
    pub l_gt: f64,
    /// Hip to HAT centre of mass [m], along the HAT's long axis (up).
    pub l_gh: f64,
    /// Forward offset of the HAT's centre of mass from that axis [m] (seed 000: 0; a subject's
    /// pelvis + leaning torso puts it in front of the hip).
    pub hat_com_x: f64,
    /// Foot points in a frame at the ankle, x forward along the sole, y up: heel, toe, centre
    /// of mass [m].
    pub foot: [Vec3; 3],
    /// Gravity [m/s²] (magnitude, along −y).
    pub g: f64,
    /// A kinematically driven torso (then the HAT segment is the pelvis only); seed 000: none.
    pub torso: Option<Torso>,
}

impl ExoParameters {
    /// Seed 000 Table 2 scaled to a subject of `mass_kg` and `height_m` (see the module docs).
    pub fn scaled(mass_kg: f64, height_m: f64) -> ExoParameters {
        let a = SEED000;
        let km = mass_kg / table2_mass();
        let kl = height_m / TABLE2_HEIGHT_M;
        let ki = km * kl * kl;
        let seg = |m: f64, i: f64| SegmentInertia { mass: m * km, inertia: i * ki };
        let (ankle, com, toe) = a.foot_points();
        ExoParameters {
            human: [seg(a.m_f, a.i_f), seg(a.m_s, a.i_s), seg(a.m_t, a.i_t), seg(a.m_h, a.i_h)],
            device: [SegmentInertia { mass: 0.0, inertia: 0.0 }; 4],
            l_s: a.l_s * kl,
            l_t: a.l_t * kl,
            l_gs: a.l_gs * kl,
            l_gt: a.l_gt * kl,
            l_gh: a.l_gh * kl,
            hat_com_x: 0.0,
            foot: [-ankle * kl, (toe - ankle) * kl, (com - ankle) * kl],
            g: exodyn_model::samples::G,
            torso: None,
        }
    }

    /// Splits the human HAT into a pelvis (the HAT segment, moving with `pelvis_tilt`) and a
    /// [`Torso`] driven by `lumbar_extension`, in gait2354's proportions (subject01: pelvis
    /// 25.6 % of pelvis + torso; geometry scaled by `height_m / 1.8034`, masses by the HAT's
    /// mass, inertias by both). The device's HAT fraction then applies to the pelvis part.
    pub fn with_driven_torso(mut self, height_m: f64) -> ExoParameters {
        use gait2354::*;
        let hat = self.human[SegmentKind::Hat as usize];
        let km = hat.mass / (PELVIS_MASS + TORSO_MASS);
        let kl = height_m / HEIGHT;
        let ki = km * kl * kl;
        self.human[SegmentKind::Hat as usize] =
            SegmentInertia { mass: PELVIS_MASS * km, inertia: PELVIS_I * ki };
        self.hat_com_x = PELVIS_COM[0] * kl;
        self.l_gh = PELVIS_COM[1] * kl;
        self.torso = Some(Torso {
            mass: TORSO_MASS * km,
            inertia: TORSO_I * ki,
            joint: BACK.map(|x| x * kl),
            com: TORSO_COM.map(|x| x * kl),
        });
        self
    }

    /// Sets the device segments as fractions of the human segments' mass and inertia.
    pub fn with_device_fractions(mut self, fractions: [f64; 4]) -> ExoParameters {
        for k in 0..4 {
            self.device[k] = SegmentInertia {
                mass: fractions[k] * self.human[k].mass,
                inertia: fractions[k] * self.human[k].inertia,
            };
        }
        self
    }

    /// Combined (human + device) mass and inertia of a segment kind.
    pub fn combined(&self, k: SegmentKind) -> SegmentInertia {
        let i = k as usize;
        SegmentInertia {
            mass: self.human[i].mass + self.device[i].mass,
            inertia: self.human[i].inertia + self.device[i].inertia,
        }
    }

    /// Total mass of the model (human + device, with the driven torso) [kg].
    pub fn total_mass(&self) -> f64 {
        let s = |k| self.combined(k).mass;
        s(SegmentKind::Hat)
            + 2.0 * (s(SegmentKind::Thigh) + s(SegmentKind::Shank) + s(SegmentKind::Foot))
            + self.torso.map_or(0.0, |t| t.mass)
    }

    /// The driven torso's wrench on the base rows (force x, y [N] in the world, moment about
    /// the hip [N m]) at the HAT's state `(θ, θ̇, θ̈)` with base acceleration `p̈_hip` and the
    /// lumbar state `(λ, λ̇, λ̈)`: with `u = R(θ) joint`, `w = R(θ + λ) com`,
    /// `c̈ = p̈ + θ̈ ẑ × u − θ̇² u + (θ̈ + λ̈) ẑ × w − (θ̇ + λ̇)² w`, `F = m (c̈ + g ŷ)`,
    /// `M = ((u + w) × F)_z + I (θ̈ + λ̈)`. Zero without a torso.
    pub fn torso_load(&self, hat: [f64; 3], p_dd: [f64; 2], lumbar: [f64; 3]) -> [f64; 3] {
        let Some(t) = self.torso else { return [0.0; 3] };
        let rot = |ang: f64, x: [f64; 2]| {
            let (s, c) = ang.sin_cos();
            [c * x[0] - s * x[1], s * x[0] + c * x[1]]
        };
        let [th, thd, thdd] = hat;
        let [l, ld, ldd] = lumbar;
        let u = rot(th, t.joint);
        let w = rot(th + l, t.com);
        let (om, al) = (thd + ld, thdd + ldd);
        let acc = [
            p_dd[0] - thdd * u[1] - thd * thd * u[0] - al * w[1] - om * om * w[0],
            p_dd[1] + thdd * u[0] - thd * thd * u[1] + al * w[0] - om * om * w[1],
        ];
        let f = [t.mass * acc[0], t.mass * (acc[1] + self.g)];
        let r = [u[0] + w[0], u[1] + w[1]];
        [f[0], f[1], r[0] * f[1] - r[1] * f[0] + t.inertia * al]
    }

    /// Centre of mass of a segment kind in its segment frame [m] (see [`ExoParameters::spec`]).
    pub fn com(&self, k: SegmentKind) -> Vec3 {
        match k {
            SegmentKind::Hat => Vec3::new(self.hat_com_x, self.l_gh, 0.0),
            SegmentKind::Thigh => Vec3::new(0.0, -(self.l_t - self.l_gt), 0.0),
            SegmentKind::Shank => Vec3::new(0.0, -(self.l_s - self.l_gs), 0.0),
            SegmentKind::Foot => self.foot[2],
        }
    }

    /// The model spec (segments `hat`, `thigh_s`, `shank_s`, `foot_s`; frames `heel_s`,
    /// `toe_s`) with the six phase constraint sets of [`super::Phase::set_name`].
    pub fn spec(&self) -> ModelSpec {
        let mut s = ModelSpec::new("exo7", Vec3::new(0.0, -self.g, 0.0));
        let inertia = |k: SegmentKind| {
            let c = self.combined(k);
            (c.mass, Mat3::from_diagonal(&Vec3::new(c.inertia, 0.1 * c.inertia, c.inertia)))
        };
        let (m, i) = inertia(SegmentKind::Hat);
        s.segment(
            "hat",
            None,
            JointSpec::new("pelvis", JointKind::Planar).with_coordinates([
                "pelvis_tx",
                "pelvis_ty",
                "pelvis_tilt",
            ]),
            m,
            self.com(SegmentKind::Hat),
            i,
        );
        for side in ["r", "l"] {
            let down = |y: f64| Pose::from_translation(Vec3::new(0.0, -y, 0.0));
            let (m, i) = inertia(SegmentKind::Thigh);
            let thigh = format!("thigh_{side}");
            let shank = format!("shank_{side}");
            let foot = format!("foot_{side}");
            s.segment(
                thigh.clone(),
                Some("hat"),
                JointSpec::new(format!("hip_flexion_{side}"), JointKind::revolute_z()),
                m,
                self.com(SegmentKind::Thigh),
                i,
            );
            let (m, i) = inertia(SegmentKind::Shank);
            s.segment(
                shank.clone(),
                Some(&thigh),
                JointSpec::new(format!("knee_angle_{side}"), JointKind::revolute_z())
                    .at(down(self.l_t)),
                m,
                self.com(SegmentKind::Shank),
                i,
            );
            let (m, i) = inertia(SegmentKind::Foot);
            s.segment(
                foot.clone(),
                Some(&shank),
                JointSpec::new(format!("ankle_angle_{side}"), JointKind::revolute_z())
                    .at(down(self.l_s)),
                m,
                self.com(SegmentKind::Foot),
                i,
            );
            s.frame(format!("heel_{side}"), &foot, self.foot[0], FrameKind::Contact);
            s.frame(format!("toe_{side}"), &foot, self.foot[1], FrameKind::Contact);
        }
        s.constraint_sets = super::Phase::ALL.iter().map(|p| p.constraint_set()).collect();
        s
    }
}

/// A foot constraint of side `side` (`"r"`/`"l"`).
pub(crate) fn foot(side: &str, contact: FootContact) -> ConstraintSpec {
    ConstraintSpec::Foot {
        segment: format!("foot_{side}"),
        heel: PointSpec::Frame(format!("heel_{side}")),
        toe: PointSpec::Frame(format!("toe_{side}")),
        contact,
    }
}

/// An empty named set (helper for [`super::Phase::constraint_set`]).
pub(crate) fn set(name: &str, feet: &[(&str, FootContact)]) -> ConstraintSetSpec {
    feet.iter().fold(ConstraintSetSpec::new(name), |s, (side, c)| s.with(foot(side, *c)))
}
