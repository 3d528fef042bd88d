//! Joint kinds that describe the same motion give the same dynamics: a custom joint
//! (rotation about z driven by q3, translations along x, y driven by q1, q2) equals the planar
//! joint; a universal joint equals two revolutes through a massless segment; a custom joint with
//! a spline coupling reproduces a model where the coupled translation is written out (checked
//! through the kinematics of a frame).

mod common;
use exodyn_dynamics::*;
use exodyn_model::*;

fn inertia() -> Mat3 {
    Mat3::new(0.3, 0.02, -0.01, 0.02, 0.2, 0.03, -0.01, 0.03, 0.25)
}

fn with_root(kind: JointKind, coords: &[&str]) -> ModelSpec {
    let mut s = ModelSpec::new("eq", Vec3::new(0.3, -9.81, 0.2));
    let at = Pose::new(Rot3::exp(&Vec3::new(0.2, -0.1, 0.4)), Vec3::new(0.1, 0.2, -0.3));
    s.segment(
        "a",
        None,
        JointSpec::new("root", kind).at(at).with_coordinates(coords.iter().copied()),
        2.0,
        Vec3::new(0.1, -0.2, 0.05),
        inertia(),
    );
    s.segment(
        "b",
        Some("a"),
        JointSpec::new("hinge", JointKind::Revolute { axis: Vec3::new(0.3, 0.1, 1.0) })
            .at(Pose::from_translation(Vec3::new(0.0, -0.4, 0.1))),
        1.5,
        Vec3::new(0.0, -0.2, 0.0),
        inertia(),
    );
    s.frame("tip", "b", Vec3::new(0.05, -0.4, 0.02), FrameKind::Marker);
    s
}

fn same_dynamics(m1: &Model, m2: &Model, q1: &[f64], q2: &[f64], v: &[f64], a: &[f64]) {
    let (mut w1, mut w2) = (Workspace::new(m1), Workspace::new(m2));
    let t1 = rnea(m1, &mut w1, q1, v, a, None).unwrap().to_vec();
    let t2 = rnea(m2, &mut w2, q2, v, a, None).unwrap().to_vec();
    assert!(common::max_abs_diff(&t1, &t2) < 1e-10 * common::scale(&t1), "{t1:?} vs {t2:?}");
    let c1 = crba(m1, &mut w1, q1).unwrap().clone();
    let c2 = crba(m2, &mut w2, q2).unwrap().clone();
    assert!((c1 - c2).abs().max() < 1e-11);
    fk(m1, &mut w1, q1, v, a).unwrap();
    fk(m2, &mut w2, q2, v, a).unwrap();
    let f = FrameId(0);
    let (p1, p2) = (frame_pose(m1, &w1, f).unwrap(), frame_pose(m2, &w2, f).unwrap());
    assert!((p1.trans - p2.trans).norm() < 1e-13);
    let (a1, a2) =
        (frame_acceleration(m1, &w1, f).unwrap(), frame_acceleration(m2, &w2, f).unwrap());
    assert!((a1.lin - a2.lin).norm() < 1e-10 && (a1.ang - a2.ang).norm() < 1e-10);
}

#[test]
fn custom_joint_equals_planar_joint() {
    let custom = JointKind::Custom(CustomJoint {
        rotations: [
            TransformAxis::coordinate(Vec3::z(), 2),
            TransformAxis::fixed(Vec3::x()),
            TransformAxis::fixed(Vec3::y()),
        ],
        translations: [
            TransformAxis::coordinate(Vec3::x(), 0),
            TransformAxis::coordinate(Vec3::y(), 1),
            TransformAxis::fixed(Vec3::z()),
        ],
    });
    let m1 = with_root(JointKind::Planar, &[]).compile().unwrap();
    let m2 = with_root(custom, &["x", "y", "theta"]).compile().unwrap();
    let mut g = common::Gen::new(3);
    for _ in 0..20 {
        let q: Vec<f64> = (0..4).map(|_| g.uniform(-2.0, 2.0)).collect();
        let v: Vec<f64> = (0..4).map(|_| g.uniform(-2.0, 2.0)).collect();
        let a: Vec<f64> = (0..4).map(|_| g.uniform(-2.0, 2.0)).collect();
        same_dynamics(&m1, &m2, &q, &q, &v, &a);
    }
}

#[test]
fn universal_equals_two_revolutes_through_a_massless_segment() {
    let (a1, a2) = (Vec3::new(0.0, 0.0, 1.0), Vec3::new(1.0, 0.2, 0.0).normalize());
    let m1 = with_root(JointKind::Universal { axis1: a1, axis2: a2 }, &[]).compile().unwrap();
    // the same with the universal split into two revolutes
    let mut s = with_root(JointKind::Revolute { axis: a1 }, &[]);
    let seg_a = s.segments[0].clone();
    s.segments[0] = SegmentSpec {
        name: "virtual".into(),
        mass: 0.0,
        com: Vec3::zeros(),
        inertia: Mat3::zeros(),
        ..seg_a.clone()
    };
    s.segments.insert(
        1,
        SegmentSpec {
            parent: Some("virtual".into()),
            joint: JointSpec::new("second", JointKind::Revolute { axis: a2 }),
            ..seg_a
        },
    );
    let m2 = s.compile().unwrap();
    assert_eq!((m1.nv(), m2.nv()), (3, 3));
    let mut g = common::Gen::new(4);
    for _ in 0..20 {
        let q: Vec<f64> = (0..3).map(|_| g.uniform(-2.0, 2.0)).collect();
        let v: Vec<f64> = (0..3).map(|_| g.uniform(-2.0, 2.0)).collect();
        let a: Vec<f64> = (0..3).map(|_| g.uniform(-2.0, 2.0)).collect();
        same_dynamics(&m1, &m2, &q, &q, &v, &a);
    }
}

#[test]
fn spline_coupled_translation_moves_the_child_as_written() {
    // knee-like custom joint: flexion about z, the child origin translated along x by a spline
    // of the flexion angle; the frame position must be R(θ) p + (f(θ), 0, 0) in the parent
    let spline = NaturalCubicSpline::new(
        vec![-2.0, -1.0, 0.0, 1.0, 2.0],
        vec![0.01, -0.02, 0.0, 0.015, 0.03],
    )
    .unwrap();
    let f = AxisFunction::NaturalCubicSpline(spline);
    let custom = JointKind::Custom(CustomJoint {
        rotations: [
            TransformAxis::coordinate(Vec3::z(), 0),
            TransformAxis::fixed(Vec3::x()),
            TransformAxis::fixed(Vec3::y()),
        ],
        translations: [
            TransformAxis { axis: Vec3::x(), coordinate: Some(0), function: f.clone() },
            TransformAxis::fixed(Vec3::y()),
            TransformAxis::fixed(Vec3::z()),
        ],
    });
    let mut s = ModelSpec::new("knee", Vec3::new(0.0, -9.81, 0.0));
    s.segment(
        "shank",
        None,
        JointSpec::new("knee", custom).with_coordinates(["knee_angle"]),
        3.0,
        Vec3::new(0.0, -0.2, 0.0),
        inertia(),
    );
    s.frame("ankle", "shank", Vec3::new(0.0, -0.4, 0.0), FrameKind::Other);
    let m = s.compile().unwrap();
    assert_eq!(m.dof_names(), ["knee_angle"]);
    let mut ws = Workspace::new(&m);
    for th in [-1.7, -0.5, 0.0, 0.8, 1.9] {
        fk_positions(&m, &mut ws, &[th]).unwrap();
        let p = frame_pose(&m, &ws, FrameId(0)).unwrap().trans;
        let expect =
            Rot3::rot_z(th).apply(&Vec3::new(0.0, -0.4, 0.0)) + Vec3::new(f.eval(th).0, 0.0, 0.0);
        assert!((p - expect).norm() < 1e-14, "{th}: {p:?} vs {expect:?}");
    }
}
