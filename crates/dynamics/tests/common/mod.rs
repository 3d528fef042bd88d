//! Shared helpers of the dynamics tests: a tiny deterministic generator, random models (trees
//! and chains with every joint kind) and random states.
#![allow(dead_code)]

use exodyn_model::*;
use nalgebra::DMatrix;

/// SplitMix64: deterministic, seedable, enough for test inputs.
pub struct Gen(u64);

impl Gen {
    pub fn new(seed: u64) -> Self {
        Gen(seed ^ 0x9E37_79B9_7F4A_7C15)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
    pub fn vec3(&mut self, r: f64) -> Vec3 {
        Vec3::new(self.uniform(-r, r), self.uniform(-r, r), self.uniform(-r, r))
    }
    pub fn unit(&mut self) -> Vec3 {
        loop {
            let v = self.vec3(1.0);
            if v.norm() > 0.2 {
                return v.normalize();
            }
        }
    }
    pub fn rot(&mut self) -> Rot3 {
        Rot3::exp(&self.vec3(2.0))
    }
    pub fn pose(&mut self) -> Pose {
        Pose::new(self.rot(), self.vec3(0.5))
    }
}

/// A random positive-definite inertia obeying the triangle inequality, in random axes.
pub fn random_inertia(g: &mut Gen) -> Mat3 {
    let (x, y, z) = (g.uniform(0.01, 0.2), g.uniform(0.01, 0.2), g.uniform(0.01, 0.2));
    let d = Mat3::from_diagonal(&Vec3::new(x + y, y + z, x + z));
    let r = g.rot().m;
    r * d * r.transpose()
}

fn spline(g: &mut Gen, amplitude: f64) -> AxisFunction {
    let x: Vec<f64> = (0..6).map(|k| -3.5 + 1.4 * k as f64).collect();
    let y: Vec<f64> = x.iter().map(|_| g.uniform(-amplitude, amplitude)).collect();
    // ok: knots are strictly increasing
    AxisFunction::NaturalCubicSpline(NaturalCubicSpline::new(x, y).unwrap())
}

/// A random custom joint with 2 coordinates: rotation 1 linear in q0, rotation 2 a spline of q1,
/// rotation 3 a multiplier of q0, translations: spline of q0, constant, linear in q1.
pub fn random_custom(g: &mut Gen) -> JointKind {
    JointKind::Custom(CustomJoint {
        rotations: [
            TransformAxis {
                axis: g.unit(),
                coordinate: Some(0),
                function: AxisFunction::Linear {
                    slope: g.uniform(0.5, 1.5),
                    intercept: g.uniform(-0.3, 0.3),
                },
            },
            TransformAxis { axis: g.unit(), coordinate: Some(1), function: spline(g, 1.0) },
            TransformAxis {
                axis: g.unit(),
                coordinate: Some(0),
                function: AxisFunction::Multiplier {
                    function: Box::new(spline(g, 0.5)),
                    scale: g.uniform(-1.0, 1.0),
                },
            },
        ],
        translations: [
            TransformAxis { axis: g.unit(), coordinate: Some(0), function: spline(g, 0.05) },
            TransformAxis {
                axis: g.unit(),
                coordinate: None,
                function: AxisFunction::Constant(g.uniform(-0.1, 0.1)),
            },
            TransformAxis {
                axis: g.unit(),
                coordinate: Some(1),
                function: AxisFunction::Linear { slope: 0.05, intercept: 0.0 },
            },
        ],
    })
}

/// Joint kinds by index, for random models: every kind exodyn has.
pub fn joint_kind(g: &mut Gen, k: usize) -> JointKind {
    match k % 8 {
        0 => JointKind::Revolute { axis: g.vec3(1.0) + Vec3::new(0.0, 0.0, 0.3) },
        1 => JointKind::Prismatic { axis: g.unit() },
        2 => JointKind::Spherical,
        3 => JointKind::Planar,
        4 => JointKind::Free,
        5 => JointKind::Universal { axis1: g.unit(), axis2: g.unit() },
        6 => random_custom(g),
        _ => JointKind::Fixed,
    }
}

/// A random model: `n` segments, a chain if `chain`, else a random tree; joint kinds random
/// (`kinds` given: cycled through in order).
pub fn random_model(seed: u64, n: usize, chain: bool) -> Model {
    random_model_of(seed, n, chain, &[0, 1, 2, 3, 4, 5, 6, 7])
}

/// As [`random_model`], with joint kinds drawn from `kinds` (indices of [`joint_kind`]).
pub fn random_model_of(seed: u64, n: usize, chain: bool, kinds: &[usize]) -> Model {
    let mut g = Gen::new(seed);
    let mut s = ModelSpec::new("random", g.vec3(10.0));
    for i in 0..n {
        let parent = if i == 0 {
            None
        } else if chain {
            Some(format!("s{}", i - 1))
        } else {
            Some(format!("s{}", g.below(i)))
        };
        let pick = kinds[g.below(kinds.len())];
        let mut kind = joint_kind(&mut g, pick);
        if i == 0 && matches!(kind, JointKind::Fixed) {
            kind = JointKind::Revolute { axis: g.unit() };
        }
        let mut j = JointSpec::new(format!("j{i}"), kind).at(g.pose());
        if g.below(2) == 0 {
            j = j.in_child(g.pose());
        }
        s.segment(
            format!("s{i}"),
            parent.as_deref(),
            j,
            g.uniform(0.5, 3.0),
            g.vec3(0.3),
            random_inertia(&mut g),
        );
        s.frame(format!("f{i}"), &format!("s{i}"), g.vec3(0.3), FrameKind::Marker);
    }
    // ok: random specs are valid by construction
    s.compile().unwrap()
}

/// A random model where every joint kind appears at least once (a tree of 16 segments).
pub fn every_kind_model(seed: u64) -> Model {
    let mut g = Gen::new(seed);
    let mut s = ModelSpec::new("every_kind", Vec3::new(0.0, -9.81, 0.0));
    for i in 0..16 {
        let parent = if i == 0 { None } else { Some(format!("s{}", g.below(i))) };
        let kind = if i == 0 { JointKind::Free } else { joint_kind(&mut g, i) };
        let j = JointSpec::new(format!("j{i}"), kind).at(g.pose());
        s.segment(
            format!("s{i}"),
            parent.as_deref(),
            j,
            g.uniform(0.5, 3.0),
            g.vec3(0.3),
            random_inertia(&mut g),
        );
        s.frame(format!("f{i}"), &format!("s{i}"), g.vec3(0.3), FrameKind::Marker);
    }
    // ok: valid by construction
    s.compile().unwrap()
}

/// A random planar model (revolute ±z, prismatic in x–y, planar joints; placements rotating
/// about z), with general 3D inertias and centres of mass out of the plane.
pub fn random_planar_model(seed: u64, n: usize) -> Model {
    let mut g = Gen::new(seed);
    let mut s =
        ModelSpec::new("planar", Vec3::new(g.uniform(-3.0, 3.0), -9.81, g.uniform(-3.0, 3.0)));
    for i in 0..n {
        let parent = if i == 0 { None } else { Some(format!("s{}", g.below(i))) };
        let kind = match g.below(4) {
            0 => JointKind::Revolute { axis: Vec3::z() },
            1 => JointKind::Revolute { axis: -Vec3::z() },
            2 => JointKind::Prismatic {
                axis: Vec3::new(g.uniform(-1.0, 1.0), g.uniform(-1.0, 1.0), 0.0)
                    + Vec3::new(0.1, 0.0, 0.0),
            },
            _ => JointKind::Planar,
        };
        let at = Pose::new(Rot3::rot_z(g.uniform(-3.0, 3.0)), g.vec3(0.5));
        s.segment(
            format!("s{i}"),
            parent.as_deref(),
            JointSpec::new(format!("j{i}"), kind).at(at),
            g.uniform(0.5, 3.0),
            g.vec3(0.3),
            random_inertia(&mut g),
        );
    }
    // ok: valid by construction
    s.compile().unwrap()
}

/// A random state (q with unit quaternions, v, a).
pub fn random_state(model: &Model, seed: u64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut g = Gen::new(seed.wrapping_mul(31).wrapping_add(7));
    let mut q: Vec<f64> = (0..model.nq()).map(|_| g.uniform(-1.5, 1.5)).collect();
    model.normalize_q(&mut q);
    let v = (0..model.nv()).map(|_| g.uniform(-1.5, 1.5)).collect();
    let a = (0..model.nv()).map(|_| g.uniform(-1.5, 1.5)).collect();
    (q, v, a)
}

pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

pub fn scale(a: &[f64]) -> f64 {
    a.iter().map(|x| x.abs()).fold(1.0, f64::max)
}

/// Central-difference check helper: relative error of `a` against `b`.
pub fn rel_err_mat(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).abs().max() / b.abs().max().max(1.0)
}
