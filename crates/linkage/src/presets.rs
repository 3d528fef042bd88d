//! Built-in mechanisms: the seed 003 Chebyshev–pantograph exoskeleton leg, a four-bar and a
//! slider-crank. Each is a [`MechanismSpec`] (so it can be written out as a TOML file).
//!
//! The seed 003 leg (`003_64053849cb45ee17.txt`, Table 1, §3, §5.2; topology in
//! docs/theory/linkage.md §6 and ../shared/design/seed003-leg-topology.md):
//!
//! | link | paper | points | role |
//! |---|---|---|---|
//! | crank | (1) | A, B | input, ω₁ = 2 rad/s about A |
//! | coupler | (2) | B, E, C | Lambda coupler; C on B→E extended, BC = 180 mm |
//! | rocker | (3) | D, E | Lambda rocker about D |
//! | link4 | (4) | C, G | dyad C-G-F |
//! | link5 | (5) | C, I | dyad C-I-H |
//! | femur | (6) | F, G, H | hip joint F to ground; bent: F→H is F→G turned 60° CCW |
//! | tibia | (7) | H, I, M | knee joint H; M 260 mm from I, 15° CCW past I→H |
//!
//! Dyads and branches: B-E-D with E on the right of B→D; C-G-F with G on the left of C→F;
//! C-I-H with I on the right of C→H.

use crate::dyad::{DyadSolution, rrr};
use crate::format::{
    AngleSpec, DriverSpec, JointKindSpec, JointSpec, LinkSpec, MechanismSpec, PointSpec,
};
use crate::mechanism::{Branch, SolverChoice};
use crate::vec2::Vec2;

/// Table 1 of seed 003, in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegGeometry {
    /// Crank pivot A [m].
    pub a: Vec2,
    /// Rocker pivot D [m].
    pub d: Vec2,
    /// Hip joint F [m].
    pub f: Vec2,
    /// l_AB [m].
    pub ab: f64,
    /// l_BE [m].
    pub be: f64,
    /// l_DE [m].
    pub de: f64,
    /// l_BC [m].
    pub bc: f64,
    /// l_FG [m].
    pub fg: f64,
    /// l_GC [m].
    pub gc: f64,
    /// l_CI [m].
    pub ci: f64,
    /// l_FH [m].
    pub fh: f64,
    /// l_HI [m].
    pub hi: f64,
    /// l_IM [m].
    pub im: f64,
    /// Angle of F→H from F→G on the femur [rad] (inferred: 60°).
    pub femur_bend: f64,
    /// Angle of I→M from I→H on the tibia [rad] (inferred: 15°).
    pub tibia_bend: f64,
    /// Angle of B→C from B→E on the coupler [rad] (Table 1 implies 0: C on the line).
    pub coupler_bend: f64,
    /// Crank speed ω₁ [rad/s].
    pub omega: f64,
}

impl LegGeometry {
    /// Seed 003 Table 1 with the inferred bends (60°, 15°, 0°) and ω₁ = 2 rad/s.
    pub fn seed003() -> Self {
        let mm = 1e-3;
        LegGeometry {
            a: Vec2::new(0.0, 0.0),
            d: Vec2::new(-73.5 * mm, -42.0 * mm),
            f: Vec2::new(-270.0 * mm, 421.0 * mm),
            ab: 25.0 * mm,
            be: 80.0 * mm,
            de: 100.0 * mm,
            bc: 180.0 * mm,
            fg: 90.0 * mm,
            gc: 270.0 * mm,
            ci: 330.0 * mm,
            fh: 430.0 * mm,
            hi: 430.0 * mm,
            im: 260.0 * mm,
            femur_bend: 60f64.to_radians(),
            tibia_bend: 15f64.to_radians(),
            coupler_bend: 0.0,
            omega: 2.0,
        }
    }

    /// The link lengths as a vector, in the order of [`LegGeometry::LENGTH_NAMES`] [m].
    pub fn lengths(&self) -> [f64; 10] {
        [self.ab, self.be, self.de, self.bc, self.fg, self.gc, self.ci, self.fh, self.hi, self.im]
    }

    /// Names of [`LegGeometry::lengths`].
    pub const LENGTH_NAMES: [&'static str; 10] =
        ["l_AB", "l_BE", "l_DE", "l_BC", "l_FG", "l_GC", "l_CI", "l_FH", "l_HI", "l_IM"];

    /// A copy with the lengths replaced (order of [`LegGeometry::LENGTH_NAMES`]).
    pub fn with_lengths(&self, l: &[f64; 10]) -> Self {
        LegGeometry {
            ab: l[0],
            be: l[1],
            de: l[2],
            bc: l[3],
            fg: l[4],
            gc: l[5],
            ci: l[6],
            fh: l[7],
            hi: l[8],
            im: l[9],
            ..*self
        }
    }

    /// Point positions A, B, C, D, E, F, G, H, I, M at crank angle `phi` [rad], by the closed-form
    /// dyads with the preset's branches; `None` when a dyad does not assemble.
    pub fn points_at(&self, phi: f64) -> Option<[Vec2; 10]> {
        let b = self.a + Vec2::from_angle(phi) * self.ab;
        let e = mid(rrr(b, self.d, self.be, self.de, Branch::Right))?;
        let c = b + ((e - b) * (self.bc / self.be)).rotated(self.coupler_bend);
        let g = mid(rrr(c, self.f, self.gc, self.fg, Branch::Left))?;
        let h = self.f + ((g - self.f) * (self.fh / self.fg)).rotated(self.femur_bend);
        let i = mid(rrr(c, h, self.ci, self.hi, Branch::Right))?;
        let m = i + ((h - i) * (self.im / self.hi)).rotated(self.tibia_bend);
        Some([self.a, b, c, self.d, e, self.f, g, h, i, m])
    }
}

fn mid(s: DyadSolution) -> Option<Vec2> {
    match s {
        DyadSolution::Assembled { mid, .. } => Some(mid),
        DyadSolution::Open { .. } => None,
    }
}

/// Masses of the leg's links from a linear density: each link is made of uniform bars (the
/// segments listed per link), which gives its mass, centre of mass and inertia exactly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegMasses {
    /// Mass per length of the bars [kg/m] (0 for a massless, purely kinematic leg).
    pub linear_density: f64,
}

impl Default for LegMasses {
    /// 1.2 kg/m: a 30 × 15 mm aluminium bar (ρ = 2700 kg/m³), as a neutral default.
    fn default() -> Self {
        LegMasses { linear_density: 1.2 }
    }
}

/// Mass [kg], centre of mass [m] and inertia about it [kg m²] of uniform bars `(p, q)`.
pub fn bars_inertia(bars: &[(Vec2, Vec2)], density: f64) -> (f64, Vec2, f64) {
    let mut m = 0.0;
    let mut first = Vec2::ZERO;
    for &(p, q) in bars {
        let mk = density * (q - p).norm();
        m += mk;
        first += (p + q) * (0.5 * mk);
    }
    if !(m > 0.0) {
        let c = bars.first().map(|&(p, q)| (p + q) * 0.5).unwrap_or_default();
        return (0.0, c, 0.0);
    }
    let com = first * (1.0 / m);
    let mut j = 0.0;
    for &(p, q) in bars {
        let len = (q - p).norm();
        let mk = density * len;
        // J = m L²/12 about the bar's middle, plus m d² (parallel axes)
        j += mk * len * len / 12.0 + mk * ((p + q) * 0.5 - com).norm_sq();
    }
    (m, com, j)
}

/// The seed 003 leg as a mechanism spec at crank angle 0 (the reference pose), with link masses
/// from `masses`. Names: points A, B, C, D, E, F, G, H, I, M; angles `hip_angle` (joint F) and
/// `knee_angle` (joint H), both clockwise positive and zero at crank angle 0.
pub fn seed003_leg(geom: &LegGeometry, masses: LegMasses) -> Option<MechanismSpec> {
    let p = geom.points_at(0.0)?;
    let [a, b, c, d, e, f, g, h, i, m] = p;
    let names = ["A", "B", "C", "D", "E", "F", "G", "H", "I", "M"];
    let points = names
        .iter()
        .zip(p.iter())
        .map(|(n, v)| PointSpec { name: n.to_string(), at: [v.x, v.y] })
        .collect();
    let link = |name: &str, pts: &[&str], bars: &[(Vec2, Vec2)]| {
        let (mass, com, inertia) = bars_inertia(bars, masses.linear_density);
        LinkSpec {
            name: name.into(),
            points: pts.iter().map(|s| s.to_string()).collect(),
            mass,
            inertia,
            com: Some([com.x, com.y]),
        }
    };
    let links = vec![
        link("crank", &["A", "B"], &[(a, b)]),
        link("coupler", &["B", "E", "C"], &[(b, c)]),
        link("rocker", &["D", "E"], &[(d, e)]),
        link("link4", &["C", "G"], &[(c, g)]),
        link("link5", &["C", "I"], &[(c, i)]),
        link("femur", &["F", "G", "H"], &[(f, g), (f, h)]),
        link("tibia", &["H", "I", "M"], &[(i, h), (i, m)]),
    ];
    let joint = |name: &str, point: &str, l1: &str, l2: &str| JointSpec {
        name: Some(name.into()),
        point: point.into(),
        links: [l1.into(), l2.into()],
        kind: JointKindSpec::Revolute,
        axis: None,
    };
    let joints = vec![
        joint("A", "A", "ground", "crank"),
        joint("B", "B", "crank", "coupler"),
        joint("D", "D", "ground", "rocker"),
        joint("E", "E", "coupler", "rocker"),
        joint("C4", "C", "coupler", "link4"),
        joint("C5", "C", "coupler", "link5"),
        joint("F", "F", "ground", "femur"),
        joint("G", "G", "link4", "femur"),
        joint("H", "H", "femur", "tibia"),
        joint("I", "I", "link5", "tibia"),
    ];
    Some(MechanismSpec {
        name: "seed003-leg".into(),
        gravity: [0.0, -9.80665],
        solver: SolverChoice::Dyads,
        points,
        links,
        joints,
        driver: DriverSpec {
            joint: "A".into(),
            toward: "B".into(),
            omega: geom.omega,
            phi0: Some(0.0),
            torque: None,
        },
        loads: Vec::new(),
        angles: vec![
            AngleSpec { name: "hip_angle".into(), joint: "F".into(), sign: -1.0, offset: 0.0 },
            AngleSpec { name: "knee_angle".into(), joint: "H".into(), sign: -1.0, offset: 0.0 },
        ],
        dyads: Vec::new(),
        lengths: Default::default(),
    })
}

/// A four-bar A-B-C-D: ground pivots A (origin) and D = (d, 0), crank AB = a at `theta2`
/// [rad], coupler BC = b, rocker DC = c, with C on `branch` of the directed line B → D.
/// Massless unless `density` [kg/m] is positive (uniform bars). Angle `rocker_angle` is the
/// absolute rocker angle change from the reference pose.
pub fn four_bar(
    a: f64,
    b: f64,
    c: f64,
    d: f64,
    theta2: f64,
    branch: Branch,
    density: f64,
) -> Option<MechanismSpec> {
    let pa = Vec2::ZERO;
    let pd = Vec2::new(d, 0.0);
    let pb = Vec2::from_angle(theta2) * a;
    let pc = mid(rrr(pb, pd, b, c, branch))?;
    let link = |name: &str, pts: [&str; 2], p: Vec2, q: Vec2| {
        let (mass, com, inertia) = bars_inertia(&[(p, q)], density);
        LinkSpec {
            name: name.into(),
            points: pts.iter().map(|s| s.to_string()).collect(),
            mass,
            inertia,
            com: Some([com.x, com.y]),
        }
    };
    let joint = |point: &str, l1: &str, l2: &str| JointSpec {
        name: None,
        point: point.into(),
        links: [l1.into(), l2.into()],
        kind: JointKindSpec::Revolute,
        axis: None,
    };
    Some(MechanismSpec {
        name: "four-bar".into(),
        gravity: [0.0, -9.80665],
        solver: SolverChoice::Dyads,
        points: vec![
            PointSpec { name: "A".into(), at: [pa.x, pa.y] },
            PointSpec { name: "B".into(), at: [pb.x, pb.y] },
            PointSpec { name: "C".into(), at: [pc.x, pc.y] },
            PointSpec { name: "D".into(), at: [pd.x, pd.y] },
        ],
        links: vec![
            link("crank", ["A", "B"], pa, pb),
            link("coupler", ["B", "C"], pb, pc),
            link("rocker", ["D", "C"], pd, pc),
        ],
        joints: vec![
            joint("A", "ground", "crank"),
            joint("B", "crank", "coupler"),
            joint("C", "coupler", "rocker"),
            joint("D", "ground", "rocker"),
        ],
        driver: DriverSpec {
            joint: "A".into(),
            toward: "B".into(),
            omega: 1.0,
            phi0: None,
            torque: None,
        },
        loads: Vec::new(),
        angles: vec![AngleSpec {
            name: "rocker_angle".into(),
            joint: "D".into(),
            sign: 1.0,
            offset: 0.0,
        }],
        dyads: Vec::new(),
        lengths: Default::default(),
    })
}

/// An offset slider-crank: crank AB = r about A (origin) at `theta` [rad], rod BC = l, slider C
/// on the line y = e along +x, on the side x > x_B (`Branch::Left`) or x < x_B.
pub fn slider_crank(r: f64, l: f64, e: f64, theta: f64, density: f64) -> Option<MechanismSpec> {
    let pb = Vec2::from_angle(theta) * r;
    let dy = e - pb.y;
    let dx2 = l * l - dy * dy;
    if !(dx2 > 0.0) {
        return None;
    }
    let pc = Vec2::new(pb.x + dx2.sqrt(), e);
    let (mc, cc, jc) = bars_inertia(&[(Vec2::ZERO, pb)], density);
    let (mr, cr, jr) = bars_inertia(&[(pb, pc)], density);
    Some(MechanismSpec {
        name: "slider-crank".into(),
        gravity: [0.0, -9.80665],
        solver: SolverChoice::Dyads,
        points: vec![
            PointSpec { name: "A".into(), at: [0.0, 0.0] },
            PointSpec { name: "B".into(), at: [pb.x, pb.y] },
            PointSpec { name: "C".into(), at: [pc.x, pc.y] },
        ],
        links: vec![
            LinkSpec {
                name: "crank".into(),
                points: vec!["A".into(), "B".into()],
                mass: mc,
                inertia: jc,
                com: Some([cc.x, cc.y]),
            },
            LinkSpec {
                name: "rod".into(),
                points: vec!["B".into(), "C".into()],
                mass: mr,
                inertia: jr,
                com: Some([cr.x, cr.y]),
            },
            LinkSpec {
                name: "slider".into(),
                points: vec!["C".into()],
                mass: density * l,
                inertia: 0.0,
                com: Some([pc.x, pc.y]),
            },
        ],
        joints: vec![
            JointSpec {
                name: None,
                point: "A".into(),
                links: ["ground".into(), "crank".into()],
                kind: JointKindSpec::Revolute,
                axis: None,
            },
            JointSpec {
                name: None,
                point: "B".into(),
                links: ["crank".into(), "rod".into()],
                kind: JointKindSpec::Revolute,
                axis: None,
            },
            JointSpec {
                name: None,
                point: "C".into(),
                links: ["rod".into(), "slider".into()],
                kind: JointKindSpec::Revolute,
                axis: None,
            },
            JointSpec {
                name: Some("guide".into()),
                point: "C".into(),
                links: ["ground".into(), "slider".into()],
                kind: JointKindSpec::Prismatic,
                axis: Some([1.0, 0.0]),
            },
        ],
        driver: DriverSpec {
            joint: "A".into(),
            toward: "B".into(),
            omega: 1.0,
            phi0: None,
            torque: None,
        },
        loads: Vec::new(),
        angles: Vec::new(),
        dyads: Vec::new(),
        lengths: Default::default(),
    })
}

/// The seed 003 leg walking on level ground: `legs` copies of `mech` (crank phases 0 and π), a
/// 10 kg frame (its centre of mass midway between the crank pivot A and the hip F) held
/// upright, a stiff servo on the crank law φ = ω t (k_p = 2000 N m/rad, k_d = 20 N m s/rad),
/// point contact at M with the default contact law. `None` when `mech` lacks points A, F, M.
pub fn seed003_walk(
    mech: &crate::Mechanism,
    legs: usize,
    omega: f64,
) -> Option<crate::walker::WalkerSpec> {
    use crate::walker::{Attach, ContactPoint, FrameBody, FrameMotion, Motor, WalkerSpec};
    let q = mech.reference_coords();
    let (a, f, m) = (mech.point_id("A")?, mech.point_id("F")?, mech.point_id("M")?);
    let com = (mech.point_position(&q, a) + mech.point_position(&q, f)) * 0.5;
    let np = mech.points.get(m)?;
    Some(WalkerSpec {
        legs: (0..legs).map(|k| k as f64 * std::f64::consts::PI).collect(),
        frame: FrameBody { mass: 10.0, inertia: 10.0 * 0.25 / 6.0, com },
        frame_motion: FrameMotion::Upright,
        motor: Motor::Servo { omega, kp: 2000.0, kd: 20.0, max_torque: 1e4 },
        contact: crate::contact::ContactModel::default(),
        contacts: (0..legs)
            .map(|k| ContactPoint {
                name: format!("M{}", k + 1),
                attach: Attach::Link { leg: k, link: np.link },
                local: np.local,
            })
            .collect(),
        terrain: crate::terrain::Terrain::level(0.0),
        humans: Vec::new(),
        gravity: mech.gravity,
        max_pitch: 45f64.to_radians(),
        max_tracking_error: 0.5,
    })
}
