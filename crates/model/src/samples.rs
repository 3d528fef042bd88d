//! Built-in sample models: one set serves tests, doctests, examples, the demo and benchmarks.
//!
//! | name | DOFs | what |
//! |---|---|---|
//! | `pendulum` | 1 | one rigid link on a hinge |
//! | `double_pendulum` | 2 | two links on parallel hinges |
//! | `seven_segment` | 7 | seed 000 sagittal patient + exoskeleton chain, stance foot pivoting on the heel |
//! | `seven_segment_swing` | 6 | the same, stance foot flat and welded to the ground (θ2..θ7 of seed 000 eq. 5) |
//! | `lower_body_3d` | 6+3+3+1+1+2+2 = 18 | floating pelvis, spherical hips, hinge knees, universal ankles |
//! | `planar7` | 7 | reference chain: 7 links in series, revolute about parallel z axes |
//! | `spatial21` | 21 | reference chain: 7 links, each joined by revolutes about x, y, z |
//! | `balance_leg5` | 3+4 = 7 | seed 002's 5-link sagittal leg (phalanges, talus, tibia, femur, hip bone), DH chain |
//! | `argo` | 7 (6 independent) | seed 001's 4-segment ARGO gait model, reciprocal hip cable ([`crate::argo`]; z up) |
//!
//! The biomechanical samples use OpenSim's frame convention (x forward, y up, z to the right,
//! gravity along −y); joint signs follow CONVENTIONS.md (flexion positive at hip and knee,
//! dorsiflexion positive at the ankle, for the distal segment relative to the proximal one).

use crate::{FrameKind, JointKind, JointSpec, Mat3, Model, ModelSpec, Pose, Vec3};

/// Names accepted by [`by_name`], in the order of the table above.
pub const NAMES: &[&str] = &[
    "pendulum",
    "double_pendulum",
    "seven_segment",
    "seven_segment_swing",
    "lower_body_3d",
    "planar7",
    "spatial21",
    "balance_leg5",
    "argo",
];

/// A sample model by name (see [`NAMES`]); `None` for an unknown name.
pub fn by_name(name: &str) -> Option<Model> {
    spec_by_name(name)?.compile().ok()
}

/// The editable spec of a sample model by name (see [`NAMES`]); `None` for an unknown name.
pub fn spec_by_name(name: &str) -> Option<ModelSpec> {
    Some(match name {
        "pendulum" => pendulum_spec(),
        "double_pendulum" => double_pendulum_spec(),
        "seven_segment" => seven_segment_spec(false),
        "seven_segment_swing" => seven_segment_spec(true),
        "lower_body_3d" => lower_body_3d_spec(),
        "planar7" => planar7_spec(),
        "spatial21" => spatial21_spec(),
        "balance_leg5" => balance_leg5_spec(),
        "argo" => crate::argo::seed001().spec(),
        _ => return None,
    })
}

/// The coordinate couplings of a sample model by name (empty for samples without any).
pub fn couplings_by_name(name: &str) -> Vec<crate::CouplingSpec> {
    match name {
        "argo" => vec![crate::argo::coupling()],
        _ => Vec::new(),
    }
}

fn compiled(spec: ModelSpec) -> Model {
    // Every sample is valid by construction; `tests/samples.rs` compiles each of them.
    spec.compile().expect("sample models are valid") // ok: constant specs, tested
}

fn diag(x: f64, y: f64, z: f64) -> Mat3 {
    Mat3::from_diagonal(&Vec3::new(x, y, z))
}

/// Standard gravity [m/s²] used by the samples unless stated.
pub const G: f64 = 9.80665;

// ---------------------------------------------------------------- pendulums

/// Pendulum parameters: hinge about z at the world origin; the centre of mass hangs at
/// (0, −`PENDULUM_LC`, 0) at q = 0. Mass [kg].
pub const PENDULUM_MASS: f64 = 1.0;
/// Hinge to centre-of-mass distance [m].
pub const PENDULUM_LC: f64 = 1.0;
/// Moment of inertia about the centre of mass, about z [kg m²].
pub const PENDULUM_IZZ: f64 = 0.02;

/// The pendulum spec: segment `link` on revolute `hinge` (axis z), gravity (0, −g, 0).
/// Equation of motion: `τ = (Izz + m lc²) q̈ + m g lc sin q`.
pub fn pendulum_spec() -> ModelSpec {
    let mut s = ModelSpec::new("pendulum", Vec3::new(0.0, -G, 0.0));
    s.segment(
        "link",
        None,
        JointSpec::new("hinge", JointKind::revolute_z()),
        PENDULUM_MASS,
        Vec3::new(0.0, -PENDULUM_LC, 0.0),
        diag(PENDULUM_IZZ, 0.002, PENDULUM_IZZ),
    );
    s.frame("tip", "link", Vec3::new(0.0, -2.0 * PENDULUM_LC, 0.0), FrameKind::Other);
    s
}

/// The compiled pendulum.
pub fn pendulum() -> Model {
    compiled(pendulum_spec())
}

/// Double pendulum: link lengths [m].
pub const DP_L: [f64; 2] = [1.0, 0.8];
/// Hinge to centre-of-mass distances [m].
pub const DP_LC: [f64; 2] = [0.5, 0.4];
/// Masses [kg].
pub const DP_M: [f64; 2] = [1.0, 1.5];
/// Moments of inertia about the centres of mass, about z [kg m²].
pub const DP_I: [f64; 2] = [0.1, 0.08];

/// The double pendulum spec: `link1` on `shoulder` (z, world origin), `link2` on `elbow`
/// (z, at (0, −l1, 0) of link1); both links hang along −y at q = 0.
pub fn double_pendulum_spec() -> ModelSpec {
    let mut s = ModelSpec::new("double_pendulum", Vec3::new(0.0, -G, 0.0));
    s.segment(
        "link1",
        None,
        JointSpec::new("shoulder", JointKind::revolute_z()),
        DP_M[0],
        Vec3::new(0.0, -DP_LC[0], 0.0),
        diag(DP_I[0], 0.01, DP_I[0]),
    );
    s.segment(
        "link2",
        Some("link1"),
        JointSpec::new("elbow", JointKind::revolute_z())
            .at(Pose::from_translation(Vec3::new(0.0, -DP_L[0], 0.0))),
        DP_M[1],
        Vec3::new(0.0, -DP_LC[1], 0.0),
        diag(DP_I[1], 0.01, DP_I[1]),
    );
    s.frame("tip", "link2", Vec3::new(0.0, -DP_L[1], 0.0), FrameKind::Other);
    s
}

/// The compiled double pendulum.
pub fn double_pendulum() -> Model {
    compiled(double_pendulum_spec())
}

// ---------------------------------------------------------------- seed 000

/// Anthropometry of seed 000 (000_537ab7e3507f57f2.txt), Table 2, lengths in m, masses in kg,
/// moments of inertia about the centre of mass in kg m², angles in rad.
///
/// Two misprints of the table are read as follows: the second `I_f = 0.1337` is the thigh's
/// `I_t` (the foot's `I_f = 0.0089` is given before it), and `L_f = 0.432` is the thigh length
/// `L_t` (the nomenclature defines `L_t`, which the table otherwise lacks; a 0.432 m foot is
/// implausible beside h_f = 0.12 m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Seed000Anthropometry {
    /// Ankle to foot centre of mass.
    pub l_gf: f64,
    /// Heel to ankle.
    pub h_f: f64,
    /// Heel to foot centre of mass.
    pub h_gf: f64,
    /// Ankle to shank centre of mass.
    pub l_gs: f64,
    /// Shank length (ankle to knee).
    pub l_s: f64,
    /// Knee to thigh centre of mass.
    pub l_gt: f64,
    /// Thigh length (knee to hip).
    pub l_t: f64,
    /// Hip to HAT centre of mass.
    pub l_gh: f64,
    /// Angle between sole and ankle, at the toe.
    pub alpha1: f64,
    /// Angle between sole and centre of mass, at the heel.
    pub alpha2: f64,
    /// Angle between sole and ankle, at the heel.
    pub alpha3: f64,
    /// Foot mass.
    pub m_f: f64,
    /// Shank mass.
    pub m_s: f64,
    /// Thigh mass.
    pub m_t: f64,
    /// Head-arms-trunk mass.
    pub m_h: f64,
    /// Foot moment of inertia.
    pub i_f: f64,
    /// Shank moment of inertia.
    pub i_s: f64,
    /// Thigh moment of inertia.
    pub i_t: f64,
    /// HAT moment of inertia.
    pub i_h: f64,
    /// Gravitational acceleration [m/s²].
    pub g: f64,
}

/// Table 2 of seed 000.
pub const SEED000: Seed000Anthropometry = Seed000Anthropometry {
    l_gf: 0.126,
    h_f: 0.120,
    h_gf: 0.194,
    l_gs: 0.2294,
    l_s: 0.435,
    l_gt: 0.1715,
    l_t: 0.432,
    l_gh: 0.3202,
    alpha1: 0.581,
    alpha2: 0.305,
    alpha3: 0.955,
    m_f: 1.2,
    m_s: 3.510,
    m_t: 8.806,
    m_h: 43.563,
    i_f: 0.0089,
    i_s: 0.0484,
    i_t: 0.1337,
    i_h: 3.555,
    g: 9.807,
};

impl Seed000Anthropometry {
    /// Foot geometry in a foot frame with the heel at the origin, x forward along the sole,
    /// y up: (ankle, centre of mass, toe) [m]. The ankle is at `h_f (cos α3, sin α3)`; the
    /// centre of mass lies in the direction of `h_gf (cos α2, sin α2)` from the ankle, at the
    /// distance `l_gf` (the table's three foot lengths disagree by 3 %; `l_gf` is the one the
    /// equations of motion use); the toe is where the line from the ankle at `α1` meets the sole.
    pub fn foot_points(&self) -> (Vec3, Vec3, Vec3) {
        let ankle = Vec3::new(self.h_f * self.alpha3.cos(), self.h_f * self.alpha3.sin(), 0.0);
        let g_tri = Vec3::new(self.h_gf * self.alpha2.cos(), self.h_gf * self.alpha2.sin(), 0.0);
        let dir = (g_tri - ankle).normalize();
        let com = ankle + dir * self.l_gf;
        let toe = Vec3::new(ankle.x + ankle.y / self.alpha1.tan(), 0.0, 0.0);
        (ankle, com, toe)
    }
}

/// Sagittal inertia tensor for a segment whose long axis is y: `Izz` from the seed; `Ixx = Izz`
/// and `Iyy = 0.1 Izz` are placeholders (the seed is planar; they do not enter sagittal
/// dynamics) chosen to satisfy the triangle inequality.
fn sagittal_inertia(izz: f64) -> Mat3 {
    diag(izz, 0.1 * izz, izz)
}

/// The seed 000 seven-segment patient + exoskeleton chain (Figure 1b): stance (right) foot,
/// shank, thigh, HAT, swing (left) thigh, shank, foot, in the sagittal x–y plane.
///
/// Segment frames (q = 0 is upright standing, feet flat): `foot_r` at the heel; `shank_r`,
/// `thigh_r` at their distal joints with y toward the next joint; `hat` at the hip, y up;
/// `thigh_l`, `shank_l`, `foot_l` at their proximal joints (hip, knee, ankle) with y up.
/// Joints (all 1 DOF, DOF = joint name): `ankle_r`, `knee_r`, `hip_r` (the stance leg, whose
/// chain runs distal to proximal, so the axes are −z, +z, −z to keep flexion/dorsiflexion
/// positive), `hip_l` (+z), `knee_l` (−z), `ankle_l` (+z). With `swing = false`, `foot_r` pivots
/// on the heel about z (joint `heel_r`, 7 DOFs); with `swing = true` it is welded to the ground
/// (6 DOFs θ2..θ7 of the seed's eq. 5). Gravity (0, −9.807, 0) as in Table 2.
pub fn seven_segment_spec(swing: bool) -> ModelSpec {
    let a = SEED000;
    let (ankle, com_f, toe) = a.foot_points();
    let name = if swing { "seven_segment_swing" } else { "seven_segment" };
    let mut s = ModelSpec::new(name, Vec3::new(0.0, -a.g, 0.0));
    let rz = |sign: f64| JointKind::Revolute { axis: Vec3::new(0.0, 0.0, sign) };
    let root = if swing { JointKind::Fixed } else { rz(1.0) };
    let foot_i = sagittal_inertia(a.i_f);
    s.segment("foot_r", None, JointSpec::new("heel_r", root), a.m_f, com_f, foot_i);
    let up = |y: f64| Pose::from_translation(Vec3::new(0.0, y, 0.0));
    s.segment(
        "shank_r",
        Some("foot_r"),
        JointSpec::new("ankle_r", rz(-1.0)).at(Pose::from_translation(ankle)),
        a.m_s,
        Vec3::new(0.0, a.l_gs, 0.0),
        sagittal_inertia(a.i_s),
    );
    s.segment(
        "thigh_r",
        Some("shank_r"),
        JointSpec::new("knee_r", rz(1.0)).at(up(a.l_s)),
        a.m_t,
        Vec3::new(0.0, a.l_gt, 0.0),
        sagittal_inertia(a.i_t),
    );
    s.segment(
        "hat",
        Some("thigh_r"),
        JointSpec::new("hip_r", rz(-1.0)).at(up(a.l_t)),
        a.m_h,
        Vec3::new(0.0, a.l_gh, 0.0),
        sagittal_inertia(a.i_h),
    );
    s.segment(
        "thigh_l",
        Some("hat"),
        JointSpec::new("hip_l", rz(1.0)),
        a.m_t,
        Vec3::new(0.0, -(a.l_t - a.l_gt), 0.0),
        sagittal_inertia(a.i_t),
    );
    s.segment(
        "shank_l",
        Some("thigh_l"),
        JointSpec::new("knee_l", rz(-1.0)).at(up(-a.l_t)),
        a.m_s,
        Vec3::new(0.0, -(a.l_s - a.l_gs), 0.0),
        sagittal_inertia(a.i_s),
    );
    s.segment(
        "foot_l",
        Some("shank_l"),
        JointSpec::new("ankle_l", rz(1.0)).at(up(-a.l_s)),
        a.m_f,
        com_f - ankle,
        foot_i,
    );
    s.frame("heel_r", "foot_r", Vec3::zeros(), FrameKind::Contact);
    s.frame("toe_r", "foot_r", toe, FrameKind::Contact);
    s.frame("heel_l", "foot_l", -ankle, FrameKind::Contact);
    s.frame("toe_l", "foot_l", toe - ankle, FrameKind::Contact);
    s.frame("hip", "hat", Vec3::zeros(), FrameKind::Other);
    s.frame("knee_l_centre", "shank_l", Vec3::zeros(), FrameKind::Other);
    s.frame("ankle_l_centre", "foot_l", Vec3::zeros(), FrameKind::Other);
    s.frame(
        "exo_shank_l_cuff",
        "shank_l",
        Vec3::new(0.05, -0.5 * a.l_s, 0.0),
        FrameKind::Attachment,
    );
    s.frame(
        "exo_thigh_l_cuff",
        "thigh_l",
        Vec3::new(0.06, -0.5 * a.l_t, 0.0),
        FrameKind::Attachment,
    );
    s
}

/// The compiled seven-segment chain (7 DOFs, stance foot on a heel pivot).
pub fn seven_segment() -> Model {
    compiled(seven_segment_spec(false))
}

/// The compiled swing-phase chain (6 DOFs, stance foot welded).
pub fn seven_segment_swing() -> Model {
    compiled(seven_segment_spec(true))
}

// ---------------------------------------------------------------- 3D lower body

/// A 3D lower body: `pelvis` on a free joint (`pelvis`, 6 DOFs), spherical hips (`hip_r`,
/// `hip_l`), hinge knees about −z (`knee_r`, `knee_l`, flexion positive) and universal ankles
/// (`ankle_r`, `ankle_l`: dorsiflexion about z, then inversion about the rotated x axis;
/// DOFs `<ankle>_1`, `<ankle>_2`). Segment masses, lengths and sagittal inertias from seed 000
/// Table 2 (the pelvis carries the HAT); hip half-width 0.085 m and the non-sagittal moments of
/// inertia are placeholders. At q = neutral the pelvis origin is at the world origin, legs
/// hanging along −y.
pub fn lower_body_3d_spec() -> ModelSpec {
    let a = SEED000;
    let (ankle, com_f, toe) = a.foot_points();
    let mut s = ModelSpec::new("lower_body_3d", Vec3::new(0.0, -G, 0.0));
    s.segment(
        "pelvis",
        None,
        JointSpec::new("pelvis", JointKind::Free),
        a.m_h,
        Vec3::new(0.0, a.l_gh, 0.0),
        diag(a.i_h, 0.3 * a.i_h, a.i_h),
    );
    for (side, z) in [("r", 0.085), ("l", -0.085)] {
        let thigh = format!("thigh_{side}");
        let shank = format!("shank_{side}");
        let foot = format!("foot_{side}");
        s.segment(
            thigh.clone(),
            Some("pelvis"),
            JointSpec::new(format!("hip_{side}"), JointKind::Spherical)
                .at(Pose::from_translation(Vec3::new(0.0, 0.0, z))),
            a.m_t,
            Vec3::new(0.0, -(a.l_t - a.l_gt), 0.0),
            sagittal_inertia(a.i_t),
        );
        s.segment(
            shank.clone(),
            Some(&thigh),
            JointSpec::new(format!("knee_{side}"), JointKind::Revolute { axis: -Vec3::z() })
                .at(Pose::from_translation(Vec3::new(0.0, -a.l_t, 0.0))),
            a.m_s,
            Vec3::new(0.0, -(a.l_s - a.l_gs), 0.0),
            sagittal_inertia(a.i_s),
        );
        s.segment(
            foot.clone(),
            Some(&shank),
            JointSpec::new(
                format!("ankle_{side}"),
                JointKind::Universal { axis1: Vec3::z(), axis2: Vec3::x() },
            )
            .at(Pose::from_translation(Vec3::new(0.0, -a.l_s, 0.0))),
            a.m_f,
            com_f - ankle,
            diag(0.3 * a.i_f, a.i_f, a.i_f),
        );
        s.frame(format!("heel_{side}"), &foot, -ankle, FrameKind::Contact);
        s.frame(format!("toe_{side}"), &foot, toe - ankle, FrameKind::Contact);
    }
    s
}

/// The compiled 3D lower body.
pub fn lower_body_3d() -> Model {
    compiled(lower_body_3d_spec())
}

// ---------------------------------------------------------------- reference chains

/// Link length of the reference chains [m].
pub const REF_LINK_LENGTH: f64 = 0.4;

/// Inertia of reference link `k` (0-based, mass k+1 kg) about its centre of mass [kg m²]:
/// a slender rod along x, `diag(0.001 m, m l²/12, m l²/12)`.
pub fn reference_link_inertia(mass: f64) -> Mat3 {
    let l = REF_LINK_LENGTH;
    diag(1e-3 * mass, mass * l * l / 12.0, mass * l * l / 12.0)
}

/// `planar7`: 7 links in series, `link1..link7`, joints `j1..j7` revolute about z. Joint 1 at
/// the world origin; joint k+1 at (0.4, 0, 0) in link k; link k has mass k kg, centre of mass
/// at (0.2, 0, 0), inertia [`reference_link_inertia`]. Gravity (0, −9.81, 0).
/// `crates/dynamics/benches/pinocchio_reference.py` builds the identical chain.
pub fn planar7_spec() -> ModelSpec {
    let mut s = ModelSpec::new("planar7", Vec3::new(0.0, -9.81, 0.0));
    for k in 1..=7 {
        let m = k as f64;
        let parent = (k > 1).then(|| format!("link{}", k - 1));
        let at = if k > 1 { Vec3::new(REF_LINK_LENGTH, 0.0, 0.0) } else { Vec3::zeros() };
        s.segment(
            format!("link{k}"),
            parent.as_deref(),
            JointSpec::new(format!("j{k}"), JointKind::revolute_z()).at(Pose::from_translation(at)),
            m,
            Vec3::new(0.5 * REF_LINK_LENGTH, 0.0, 0.0),
            reference_link_inertia(m),
        );
    }
    s.frame("tip", "link7", Vec3::new(REF_LINK_LENGTH, 0.0, 0.0), FrameKind::Other);
    s
}

/// The compiled `planar7`.
pub fn planar7() -> Model {
    compiled(planar7_spec())
}

/// `spatial21`: 7 links in series; link k is joined to link k−1 (or the world) by three
/// revolute joints `j{k}x`, `j{k}y`, `j{k}z` about x, y, z in that order, through two massless
/// segments `link{k}_a`, `link{k}_b` at the same point. The joint point and the links' mass,
/// centre of mass and inertia are as in [`planar7_spec`]. Gravity (0, −9.81, 0).
pub fn spatial21_spec() -> ModelSpec {
    let mut s = ModelSpec::new("spatial21", Vec3::new(0.0, -9.81, 0.0));
    for k in 1..=7 {
        let m = k as f64;
        let parent = (k > 1).then(|| format!("link{}", k - 1));
        let at = if k > 1 { Vec3::new(REF_LINK_LENGTH, 0.0, 0.0) } else { Vec3::zeros() };
        let (a, b, l) = (format!("link{k}_a"), format!("link{k}_b"), format!("link{k}"));
        let rev = |axis: Vec3| JointKind::Revolute { axis };
        s.segment(
            a.clone(),
            parent.as_deref(),
            JointSpec::new(format!("j{k}x"), rev(Vec3::x())).at(Pose::from_translation(at)),
            0.0,
            Vec3::zeros(),
            Mat3::zeros(),
        );
        s.segment(
            b.clone(),
            Some(&a),
            JointSpec::new(format!("j{k}y"), rev(Vec3::y())),
            0.0,
            Vec3::zeros(),
            Mat3::zeros(),
        );
        s.segment(
            l,
            Some(&b),
            JointSpec::new(format!("j{k}z"), rev(Vec3::z())),
            m,
            Vec3::new(0.5 * REF_LINK_LENGTH, 0.0, 0.0),
            reference_link_inertia(m),
        );
    }
    s.frame("tip", "link7", Vec3::new(REF_LINK_LENGTH, 0.0, 0.0), FrameKind::Other);
    s
}

/// The compiled `spatial21`.
pub fn spatial21() -> Model {
    compiled(spatial21_spec())
}

// ---------------------------------------------------------------- seed 002's 5-link leg

/// Table I of seed 002 (Yang, Wu & Chang, *Modeling and Design of an Active Leg Orthosis for
/// Tumble Protection*) and the Stage I included angles of its §II, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Seed002Leg {
    /// Hip bone mass `m_h` [kg] (Table I).
    pub m_h: f64,
    /// Femur mass `m_fe` [kg] (Table I).
    pub m_fe: f64,
    /// Tibia mass `m_ti` [kg] (Table I).
    pub m_ti: f64,
    /// Foot (talus link) mass `m_fo` [kg] (Table I).
    pub m_fo: f64,
    /// Phalange mass [kg]: not in Table I (see [`balance_leg5_spec`]).
    pub m_p: f64,
    /// Instep (talus link) length `l_i` [m] (Table I).
    pub l_i: f64,
    /// Tibia length `l_ti` [m] (Table I).
    pub l_ti: f64,
    /// Femur length `l_fe` [m] (Table I).
    pub l_fe: f64,
    /// Hip bone length `l_h` [m] (Table I).
    pub l_h: f64,
    /// Phalange length [m]: not in Table I (see [`balance_leg5_spec`]).
    pub l_p: f64,
    /// ψ, the included angle between the floor and the instep in balance [rad] (56.56°, §II).
    pub psi: f64,
    /// α, the included angle between tibia and instep [rad] (126.12°).
    pub alpha: f64,
    /// β, the knee's included angle between femur and tibia (flexion from straight) [rad] (0.18°).
    pub beta: f64,
    /// γ, the included angle between hip bone and femur [rad] (3.73°).
    pub gamma: f64,
}

/// Seed 002's values (Table I; §II's Stage I angles); the phalanges' length and mass are this
/// crate's assumption (no table has a toe segment): 0.06 m and a quarter of the foot mass.
pub const SEED002: Seed002Leg = Seed002Leg {
    m_h: 3.0,
    m_fe: 4.0,
    m_ti: 3.0,
    m_fo: 1.0,
    m_p: 0.25,
    l_i: 0.15,
    l_ti: 0.3,
    l_fe: 0.45,
    l_h: 0.2,
    l_p: 0.06,
    psi: 56.56 * std::f64::consts::PI / 180.0,
    alpha: 126.12 * std::f64::consts::PI / 180.0,
    beta: 0.18 * std::f64::consts::PI / 180.0,
    gamma: 3.73 * std::f64::consts::PI / 180.0,
};

/// Sagittal moment of inertia about the centre of mass of a link of mass `m` [kg] and length
/// `l` [m] with the radius of gyration `rho` (fraction of length): `diag(0.01 I, I, I)`,
/// `I = m (ρ l)²` (the small axial moment keeps the tensor physical; it does not enter sagittal
/// dynamics).
fn link_inertia(m: f64, l: f64, rho: f64) -> Mat3 {
    let i = m * (rho * l).powi(2);
    diag(0.01 * i, i, i)
}

/// `balance_leg5`: seed 002's five-link sagittal leg (§III, Fig. 6, Eqs. 1–5), written as the
/// paper writes it: a chain of homogeneous transforms from the phalanges up to the hip bone,
/// standard Denavit–Hartenberg rows `ⁱ⁻¹Tᵢ = Rz(θᵢ) Tx(aᵢ)` (d = α = 0, all joint axes z; the
/// paper's `ω_i = ω_{i−1} + [0 0 θ̇_i]ᵀ`).
///
/// | link (segment) | joint, DOF | parent | a [m] | θ offset (q = 0) |
/// |---|---|---|---|---|
/// | `phalanges` | `phalanx` planar `(tx, ty, rz)`: the paper's translation `d_p` (and a pitch the paper holds at 0, `ω_p = 0`) | world | — | 0 |
/// | `talus` | `metatarsal` revolute, θ_ta | phalanges | `l_i` | π − ψ |
/// | `tibia` | `ankle` revolute, θ_ti | talus | `l_ti` | α − π |
/// | `femur` | `knee` revolute, θ_f | tibia | `l_fe` | β |
/// | `hip` | `hip` revolute, θ_h | femur | `l_h` | γ |
///
/// Frames: x forward, y up, z to the right (OpenSim's); gravity (0, −9.80665, 0). The phalanges'
/// frame is at the metatarsal joint (5th metatarsal head), x forward along the floor; DH frame
/// `i` of each other link is at its distal end (talus: the ankle, tibia: the knee, femur: the
/// hip joint, hip bone: its top, where the upper body's force `f_body` acts), x along the link
/// from its proximal joint. At q = 0 the leg stands in the paper's Stage I posture (the instep
/// ψ = 56.56° above the floor, α = 126.12° between tibia and instep, β = 0.18° at the knee,
/// γ = 3.73° at the hip). Joint angles are positive about +z (counter-clockwise seen from the
/// left, the paper's sign); the paper's Eqs. 9–10 disagree in the sign of θ_f and θ_h between
/// the positions and the velocities; the velocities' form (all +z) is used.
///
/// Masses and lengths are Table I's (`m_h` 3, `m_fe` 4, `m_ti` 3, `m_fo` 1 kg; `l_i` 0.15,
/// `l_ti` 0.3, `l_fe` 0.45, `l_h` 0.2 m); centres of mass at mid-link (the paper's assumption
/// 3). **Not in the paper**, taken from anthropometry: the moments of inertia, `m (ρ l)²` with
/// the radius of gyration about the centre of mass from Dempster via Winter (2009) Table 4.1
/// ([`crate::anthropometry::DEMPSTER_WINTER`]: Foot 0.475 for talus and phalanges, Leg 0.302
/// for the tibia, Thigh 0.323 for the femur; the table has none for the pelvis, so the hip
/// bone is a uniform rod, ρ = 1/√12). No table has a toe segment: the phalanges' length
/// (0.06 m) and mass (0.25 kg, a quarter of `m_fo`) are this crate's assumption ([`SEED002`]).
///
/// Markers (kind marker) as the paper places its LEDs (Fig. 2): `MT5` at the metatarsal joint,
/// `HEE` on the floor 0.05 m behind the ankle (in the Stage I posture), `ANK` at the ankle,
/// `KNE` at the knee, `ASI` at the hip joint, `SOB` at the top of the hip bone; frame
/// `upper_body` (other) at the top of the hip bone, where `f_body` is applied.
pub fn balance_leg5_spec() -> ModelSpec {
    use crate::anthropometry::BspTable;
    use crate::format::dh::{Convention, DhRow};
    let p = SEED002;
    let rho = |name: &str| {
        BspTable::DempsterWinter
            .segment(name)
            .and_then(|s| s.gyration)
            .map(|g| g.sagittal)
            .unwrap_or(f64::NAN)
    };
    let mut s = ModelSpec::new("balance_leg5", Vec3::new(0.0, -G, 0.0));
    s.segment(
        "phalanges",
        None,
        JointSpec::new("phalanx", JointKind::Planar),
        p.m_p,
        Vec3::new(0.5 * p.l_p, 0.0, 0.0),
        link_inertia(p.m_p, p.l_p, rho("Foot")),
    );
    let rows = [
        (
            "talus",
            "metatarsal",
            "phalanges",
            p.l_i,
            std::f64::consts::PI - p.psi,
            p.m_fo,
            rho("Foot"),
        ),
        ("tibia", "ankle", "talus", p.l_ti, p.alpha - std::f64::consts::PI, p.m_ti, rho("Leg")),
        ("femur", "knee", "tibia", p.l_fe, p.beta, p.m_fe, rho("Thigh")),
        ("hip", "hip", "femur", p.l_h, p.gamma, p.m_h, 1.0 / 12f64.sqrt()),
    ];
    for (name, joint, parent, a, theta, m, r) in rows {
        let row = DhRow { a, alpha: 0.0, d: 0.0, theta, prismatic: false };
        let (parent_to_joint, child_to_joint) = row.joint_frames(Convention::Standard);
        let mut js = JointSpec::new(joint, JointKind::revolute_z());
        js.parent_to_joint = parent_to_joint;
        js.child_to_joint = child_to_joint;
        s.segment(name, Some(parent), js, m, Vec3::new(-0.5 * a, 0.0, 0.0), link_inertia(m, a, r));
    }
    // the heel: on the floor 0.05 m behind the ankle in the Stage I posture, in the talus frame
    let dir = std::f64::consts::PI - p.psi;
    let ankle = Vec3::new(p.l_i * dir.cos(), p.l_i * dir.sin(), 0.0);
    let heel_world = Vec3::new(ankle.x - 0.05, 0.0, 0.0);
    let heel = crate::Rot3::rot_z(dir).inverse().apply(&(heel_world - ankle));
    s.frame("MT5", "phalanges", Vec3::zeros(), FrameKind::Marker);
    s.frame("HEE", "talus", heel, FrameKind::Marker);
    s.frame("ANK", "talus", Vec3::zeros(), FrameKind::Marker);
    s.frame("KNE", "tibia", Vec3::zeros(), FrameKind::Marker);
    s.frame("ASI", "femur", Vec3::zeros(), FrameKind::Marker);
    s.frame("SOB", "hip", Vec3::zeros(), FrameKind::Marker);
    s.frame("upper_body", "hip", Vec3::zeros(), FrameKind::Other);
    s
}

/// The compiled `balance_leg5` (7 DOFs: `phalanx_tx`, `phalanx_ty`, `phalanx_rz`, `metatarsal`,
/// `ankle`, `knee`, `hip`).
pub fn balance_leg5() -> Model {
    compiled(balance_leg5_spec())
}
