//! Passive joint moments and joint stiffness/damping (seed 000 §2, Eq. 4 and Table 1).
//!
//! Three models, all in CONVENTIONS.md signs on the way in and out (angles in rad, hip and
//! knee flexion positive, ankle dorsiflexion positive; a moment is positive when it acts in the
//! direction of its joint's positive angle):
//!
//! - [`DoubleExponential`]: seed 000 Eq. 4, `M = exp(c1 + c2 θ_distal + c3 θ + c4 θ_proximal)
//!   − exp(c5 + c6 θ_distal + c7 θ + c8 θ_proximal) + c9 (+ exp(c10 + c11 θ) at the knee)`,
//!   with the published coefficients of Riener & Edrich (1999), which seed 000 cites for Eq. 4
//!   ([`riener_edrich_1999`]); the paper's angles are in degrees with the ankle plantarflexion
//!   positive, converted here.
//! - [`ExponentialLimits`]: the Anderson–Pandy form used by 3dpredictsim,
//!   `τ = k1 exp(k2 (q − θ_upper)) + k3 exp(k4 (q − θ_lower))` in OpenSim gait2392 coordinate
//!   signs (knee_angle negative in flexion), converted here ([`anderson_pandy`]).
//! - [`ViscoElastic`]: a damped torsional spring, the joint stiffness and damping of seed 000
//!   Table 1 ([`seed000_table1`]).

/// A sagittal joint of the leg.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SagittalJoint {
    /// Hip flexion/extension.
    Hip,
    /// Knee flexion/extension.
    Knee,
    /// Ankle dorsi/plantarflexion.
    Ankle,
}

impl SagittalJoint {
    /// The three joints, proximal to distal.
    pub const ALL: [SagittalJoint; 3] =
        [SagittalJoint::Hip, SagittalJoint::Knee, SagittalJoint::Ankle];

    /// Lower-case name (`hip`, `knee`, `ankle`).
    pub fn name(self) -> &'static str {
        match self {
            SagittalJoint::Hip => "hip",
            SagittalJoint::Knee => "knee",
            SagittalJoint::Ankle => "ankle",
        }
    }
}

/// Sagittal joint angles of one leg [rad], CONVENTIONS.md signs: hip flexion +, knee flexion +,
/// ankle dorsiflexion +.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SagittalAngles {
    /// Hip flexion [rad].
    pub hip: f64,
    /// Knee flexion [rad].
    pub knee: f64,
    /// Ankle dorsiflexion [rad].
    pub ankle: f64,
}

const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;

/// One exponential of Eq. 4: `exp(c0 + c_ankle θa + c_knee θk + c_hip θh)` with the angles in
/// degrees in Riener & Edrich's signs (ankle plantarflexion +); coefficients per degree.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExpTerm {
    /// Constant `c0` [−].
    pub c0: f64,
    /// Ankle coefficient [1/deg].
    pub c_ankle: f64,
    /// Knee coefficient [1/deg].
    pub c_knee: f64,
    /// Hip coefficient [1/deg].
    pub c_hip: f64,
}

impl ExpTerm {
    /// `exp(c0 + c·θ)` for angles (ankle, knee, hip) in degrees, paper signs.
    fn value(&self, deg: [f64; 3]) -> f64 {
        (self.c0 + self.c_ankle * deg[0] + self.c_knee * deg[1] + self.c_hip * deg[2]).exp()
    }
}

/// Seed 000 Eq. 4 for one joint: `M = exp1 − exp2 + offset (+ hyperextension)` [N m].
///
/// Eq. 4 writes the angles as (distal, own, proximal); for the hip these are (knee, hip, –),
/// for the knee (ankle, knee, hip), for the ankle (–, ankle, knee), so one coefficient per
/// ankle, knee and hip angle covers all three joints, as Riener & Edrich tabulate them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DoubleExponential {
    /// Which joint's moment this is (sets the sign conversion of the result).
    pub joint: SagittalJoint,
    /// The positive exponential (`c1..c4`).
    pub exp1: ExpTerm,
    /// The subtracted exponential (`c5..c8`).
    pub exp2: ExpTerm,
    /// The constant `c9` [N m].
    pub offset: f64,
    /// The knee hyper-extension term `exp(c10 + c11 θ_knee)` (θ in degrees); `None` elsewhere.
    pub hyperextension: Option<ExpTerm>,
}

impl DoubleExponential {
    /// Angles in degrees, paper signs, as (ankle, knee, hip).
    fn paper_degrees(a: &SagittalAngles) -> [f64; 3] {
        [-a.ankle * DEG_PER_RAD, a.knee * DEG_PER_RAD, a.hip * DEG_PER_RAD]
    }

    /// Sign from the paper's moment to CONVENTIONS.md (the ankle is plantarflexion + there).
    fn out_sign(&self) -> f64 {
        if self.joint == SagittalJoint::Ankle { -1.0 } else { 1.0 }
    }

    /// The passive elastic moment [N m] at `angles`, positive in the joint's positive direction.
    pub fn moment(&self, angles: &SagittalAngles) -> f64 {
        let d = Self::paper_degrees(angles);
        let mut m = self.exp1.value(d) - self.exp2.value(d) + self.offset;
        if let Some(h) = &self.hyperextension {
            m += h.value(d);
        }
        self.out_sign() * m
    }

    /// `∂M/∂(hip, knee, ankle)` [N m/rad] at `angles` (analytic).
    pub fn gradient(&self, angles: &SagittalAngles) -> [f64; 3] {
        let d = Self::paper_degrees(angles);
        // ∂M_paper/∂θ_paper per degree, in (ankle, knee, hip) order
        let mut g = [0.0; 3];
        let mut add = |t: &ExpTerm, s: f64| {
            let e = s * t.value(d);
            g[0] += e * t.c_ankle;
            g[1] += e * t.c_knee;
            g[2] += e * t.c_hip;
        };
        add(&self.exp1, 1.0);
        add(&self.exp2, -1.0);
        if let Some(h) = &self.hyperextension {
            add(h, 1.0);
        }
        // chain rule: θ_paper = σ (180/π) θ with σ = −1 for the ankle
        let k = self.out_sign() * DEG_PER_RAD;
        [k * g[2], k * g[1], -k * g[0]]
    }
}

/// Riener & Edrich (1999), J Biomech 32:539–544, passive elastic moments of 10 healthy
/// subjects; the coefficient set seed 000 Eq. 4 refers to (its refs. 28–30). Angles in the
/// paper are degrees; the knee carries the hyper-extension term `exp(2.220 − 0.150 θk)`.
pub fn riener_edrich_1999(joint: SagittalJoint) -> DoubleExponential {
    let t = |c0, c_ankle, c_knee, c_hip| ExpTerm { c0, c_ankle, c_knee, c_hip };
    match joint {
        SagittalJoint::Hip => DoubleExponential {
            joint,
            exp1: t(1.4655, 0.0, -0.0034, -0.0750),
            exp2: t(1.3403, 0.0, -0.0226, 0.0305),
            offset: 8.072,
            hyperextension: None,
        },
        SagittalJoint::Knee => DoubleExponential {
            joint,
            exp1: t(1.800, -0.0460, -0.0352, 0.0217),
            exp2: t(-3.971, -0.0004, 0.0495, -0.0128),
            offset: -4.820,
            hyperextension: Some(t(2.220, 0.0, -0.150, 0.0)),
        },
        SagittalJoint::Ankle => DoubleExponential {
            joint,
            exp1: t(2.1016, -0.0843, -0.0176, 0.0),
            exp2: t(-7.9763, 0.1949, 0.0008, 0.0),
            offset: -1.792,
            hyperextension: None,
        },
    }
}

/// Exponential joint-limit moments (Anderson & Pandy form, as in 3dpredictsim):
/// `τ(q) = k1 exp(k2 (q − θ_upper)) + k3 exp(k4 (q − θ_lower))` [N m], `q` the OpenSim
/// coordinate [rad] in the coordinate's own sign.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExponentialLimits {
    /// `k1` [N m].
    pub k1: f64,
    /// `k2` [1/rad].
    pub k2: f64,
    /// `k3` [N m].
    pub k3: f64,
    /// `k4` [1/rad].
    pub k4: f64,
    /// Lower limit `θ_lower` [rad].
    pub theta_lower: f64,
    /// Upper limit `θ_upper` [rad].
    pub theta_upper: f64,
    /// +1 when the coordinate has the CONVENTIONS.md sign, −1 when it is opposite (knee_angle).
    pub coordinate_sign: f64,
}

impl ExponentialLimits {
    /// `τ(q)` in the coordinate's own sign, `q` [rad] in the coordinate's own sign.
    pub fn coordinate_moment(&self, q: f64) -> f64 {
        self.k1 * (self.k2 * (q - self.theta_upper)).exp()
            + self.k3 * (self.k4 * (q - self.theta_lower)).exp()
    }

    /// The passive moment [N m] at the CONVENTIONS.md angle `theta` [rad], in CONVENTIONS.md sign.
    pub fn moment(&self, theta: f64) -> f64 {
        self.coordinate_sign * self.coordinate_moment(self.coordinate_sign * theta)
    }

    /// `dM/dθ` [N m/rad] at the CONVENTIONS.md angle `theta` (the sign flips cancel).
    pub fn derivative(&self, theta: f64) -> f64 {
        let q = self.coordinate_sign * theta;
        self.k1 * self.k2 * (self.k2 * (q - self.theta_upper)).exp()
            + self.k3 * self.k4 * (self.k4 * (q - self.theta_lower)).exp()
    }
}

/// Anderson–Pandy coefficients as in 3dpredictsim `PassiveMomentsData.m` for the sagittal
/// coordinates hip_flexion, knee_angle (flexion negative in OpenSim, so converted) and
/// ankle_angle.
pub fn anderson_pandy(joint: SagittalJoint) -> ExponentialLimits {
    let (k1, k2, k3, k4, theta_lower, theta_upper, coordinate_sign) = match joint {
        SagittalJoint::Hip => (-2.44, 5.05, 1.51, -21.88, -0.6981, 1.81, 1.0),
        SagittalJoint::Knee => (-6.09, 33.94, 11.03, -11.33, -2.4, 0.13, -1.0),
        SagittalJoint::Ankle => (-2.03, 38.11, 0.18, -12.12, -0.74, 0.52, 1.0),
    };
    ExponentialLimits { k1, k2, k3, k4, theta_lower, theta_upper, coordinate_sign }
}

/// A damped torsional spring between two segments: stiffness, damping and rest angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViscoElastic {
    /// Stiffness `k` [N m/rad].
    pub stiffness: f64,
    /// Damping `c` [N m s/rad].
    pub damping: f64,
    /// Rest angle `θ0` [rad].
    pub rest_angle: f64,
}

impl ViscoElastic {
    /// The torque an actuator must add to move the joint against the spring-damper,
    /// `T = k (θ − θ0) + c θ̇` [N m] (the spring-damper itself acts on the joint with `−T`).
    pub fn torque(&self, theta: f64, theta_dot: f64) -> f64 {
        self.stiffness * (theta - self.rest_angle) + self.damping * theta_dot
    }
}

/// Seed 000 Table 1: stiffness [N m/deg] of ankle, knee, hip (the table's "Nm/8" is N m/°).
pub const TABLE1_STIFFNESS_NM_PER_DEG: [(SagittalJoint, f64); 3] =
    [(SagittalJoint::Ankle, 4.87), (SagittalJoint::Knee, 3.39), (SagittalJoint::Hip, 3.60)];

/// Seed 000 Table 1: damping [N m s/deg], given as an upper bound (`< 0.013`) for all joints;
/// the bound is used.
pub const TABLE1_DAMPING_NMS_PER_DEG: f64 = 0.013;

/// Seed 000 Table 1 stiffness and damping of `joint`, converted to SI (per rad), rest angle 0.
pub fn seed000_table1(joint: SagittalJoint) -> ViscoElastic {
    let k = TABLE1_STIFFNESS_NM_PER_DEG.iter().find(|(j, _)| *j == joint).map_or(0.0, |(_, k)| *k); // ok: every joint is in the table
    ViscoElastic {
        stiffness: k * DEG_PER_RAD,
        damping: TABLE1_DAMPING_NMS_PER_DEG * DEG_PER_RAD,
        rest_angle: 0.0,
    }
}
