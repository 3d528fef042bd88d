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
        }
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

    /// Total mass of the model (human + device) [kg].
    pub fn total_mass(&self) -> f64 {
        let s = |k| self.combined(k).mass;
        s(SegmentKind::Hat)
            + 2.0 * (s(SegmentKind::Thigh) + s(SegmentKind::Shank) + s(SegmentKind::Foot))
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
