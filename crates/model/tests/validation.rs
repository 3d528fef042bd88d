//! Compile-time validation: every rejection names its item; valid specs compile as documented.

use exodyn_model::*;

fn rod() -> Mat3 {
    Mat3::from_diagonal(&Vec3::new(0.1, 0.01, 0.1))
}

fn two_links() -> ModelSpec {
    let mut s = ModelSpec::new("t", Vec3::new(0.0, -9.81, 0.0));
    s.segment(
        "a",
        None,
        JointSpec::new("ja", JointKind::revolute_z()),
        1.0,
        Vec3::new(0.0, -0.5, 0.0),
        rod(),
    );
    s.segment(
        "b",
        Some("a"),
        JointSpec::new("jb", JointKind::revolute_z())
            .at(Pose::from_translation(Vec3::new(0.0, -1.0, 0.0))),
        1.0,
        Vec3::new(0.0, -0.5, 0.0),
        rod(),
    );
    s
}

#[test]
fn rejects_unknown_parent() {
    let mut s = two_links();
    s.segments[1].parent = Some("nope".into());
    let e = s.compile().unwrap_err();
    assert_eq!(e, ModelError::UnknownParent { segment: "b".into(), parent: "nope".into() });
    assert!(e.to_string().contains("`nope`"));
}

#[test]
fn rejects_cycle() {
    let mut s = two_links();
    s.segments[0].parent = Some("b".into());
    match s.compile().unwrap_err() {
        ModelError::Cycle { segments } => {
            assert_eq!(segments, vec!["a".to_string(), "b".to_string()])
        }
        e => panic!("unexpected {e}"),
    }
}

#[test]
fn rejects_duplicates() {
    let mut s = two_links();
    s.segments[1].name = "a".into();
    assert_eq!(
        s.compile().unwrap_err(),
        ModelError::DuplicateName { kind: "segment", name: "a".into() }
    );
    let mut s = two_links();
    s.segments[1].joint.name = "ja".into();
    assert_eq!(
        s.compile().unwrap_err(),
        ModelError::DuplicateName { kind: "joint", name: "ja".into() }
    );
    let mut s = two_links();
    s.frame("f", "a", Vec3::zeros(), FrameKind::Marker).frame(
        "f",
        "b",
        Vec3::zeros(),
        FrameKind::Marker,
    );
    assert_eq!(
        s.compile().unwrap_err(),
        ModelError::DuplicateName { kind: "frame", name: "f".into() }
    );
    let mut s = two_links();
    s.segments[1].joint.coordinates = vec!["ja".into()];
    assert_eq!(
        s.compile().unwrap_err(),
        ModelError::DuplicateName { kind: "DOF", name: "ja".into() }
    );
}

#[test]
fn rejects_bad_mass_and_inertia() {
    let mut s = two_links();
    s.segments[0].mass = -1.0;
    assert!(matches!(s.compile().unwrap_err(), ModelError::NegativeMass { .. }));
    let mut s = two_links();
    s.segments[0].mass = f64::NAN;
    assert!(matches!(s.compile().unwrap_err(), ModelError::NonFinite { .. }));
    let mut s = two_links();
    s.segments[1].inertia = Mat3::from_diagonal(&Vec3::new(0.1, -0.01, 0.1));
    assert!(
        matches!(s.compile().unwrap_err(), ModelError::InertiaNotPositiveDefinite { ref segment, .. } if segment == "b")
    );
    let mut s = two_links();
    s.segments[1].inertia = Mat3::from_diagonal(&Vec3::new(0.1, 0.01, 0.3));
    assert!(matches!(s.compile().unwrap_err(), ModelError::InertiaTriangleInequality { .. }));
    let mut s = two_links();
    s.segments[1].inertia[(0, 1)] = 0.01;
    assert!(matches!(s.compile().unwrap_err(), ModelError::InertiaNotSymmetric { .. }));
}

#[test]
fn rejects_zero_axis_and_bad_custom() {
    let mut s = two_links();
    s.segments[1].joint.kind = JointKind::Prismatic { axis: Vec3::zeros() };
    assert_eq!(s.compile().unwrap_err(), ModelError::ZeroAxis { joint: "jb".into() });
    let mut s = two_links();
    s.segments[1].joint.kind = JointKind::Custom(CustomJoint {
        rotations: [
            TransformAxis::coordinate(Vec3::z(), 0),
            TransformAxis::fixed(Vec3::x()),
            TransformAxis::fixed(Vec3::y()),
        ],
        translations: [
            TransformAxis::coordinate(Vec3::x(), 2),
            TransformAxis::fixed(Vec3::y()),
            TransformAxis::fixed(Vec3::z()),
        ],
    });
    s.segments[1].joint.coordinates = vec!["k1".into(), "k2".into()];
    assert_eq!(
        s.compile().unwrap_err(),
        ModelError::BadCoordinate { joint: "jb".into(), index: 2, count: 2 }
    );
    let mut s = two_links();
    s.frame("f", "zzz", Vec3::zeros(), FrameKind::Marker);
    assert!(matches!(s.compile().unwrap_err(), ModelError::UnknownFrameSegment { .. }));
    assert_eq!(ModelSpec::new("e", Vec3::zeros()).compile().unwrap_err(), ModelError::Empty);
}

#[test]
fn fixed_joints_merge_into_parent() {
    let mut s = two_links();
    s.segment(
        "c",
        Some("b"),
        JointSpec::new("weld", JointKind::Fixed)
            .at(Pose::from_translation(Vec3::new(0.0, -1.0, 0.0))),
        2.0,
        Vec3::new(0.1, 0.0, 0.0),
        rod(),
    );
    s.frame("cf", "c", Vec3::new(0.0, 0.0, 0.3), FrameKind::Marker);
    let m = s.compile().unwrap();
    assert_eq!(m.n_segments(), 2);
    assert_eq!(m.nv(), 2);
    assert!((m.total_mass() - 4.0).abs() < 1e-12);
    let b = &m.segments()[1];
    // combined centre of mass of b (1 kg at y = −0.5) and c (2 kg at (0.1, −1))
    let com = b.inertia.com();
    assert!((com - Vec3::new(0.2 / 3.0, -2.5 / 3.0, 0.0)).norm() < 1e-12);
    let (sid, pose) = m.segment_frame("c").unwrap();
    assert_eq!(sid, SegmentId(1));
    assert!((pose.trans - Vec3::new(0.0, -1.0, 0.0)).norm() < 1e-15);
    let f = &m.frames()[m.frame_id("cf").unwrap().index()];
    assert_eq!(f.segment, SegmentId(1));
    assert!((f.pose.trans - Vec3::new(0.0, -1.0, 0.3)).norm() < 1e-15);
}

#[test]
fn sorted_parent_before_child_and_names() {
    // spec lists children before parents
    let mut s = ModelSpec::new("t", Vec3::zeros());
    s.segment(
        "ball",
        Some("base"),
        JointSpec::new("ball", JointKind::Spherical),
        1.0,
        Vec3::zeros(),
        rod(),
    );
    s.segment("base", None, JointSpec::new("root", JointKind::Free), 1.0, Vec3::zeros(), rod());
    s.segment(
        "pl",
        Some("ball"),
        JointSpec::new("pl", JointKind::Planar),
        1.0,
        Vec3::zeros(),
        rod(),
    );
    let m = s.compile().unwrap();
    for (i, seg) in m.segments().iter().enumerate() {
        if let Some(p) = seg.parent {
            assert!(p.index() < i);
        }
    }
    assert_eq!(m.segments()[0].name, "base");
    assert_eq!((m.nq(), m.nv()), (7 + 4 + 3, 6 + 3 + 3));
    assert_eq!(
        m.q_names(),
        [
            "root_tx", "root_ty", "root_tz", "root_qw", "root_qx", "root_qy", "root_qz", "ball_qw",
            "ball_qx", "ball_qy", "ball_qz", "pl_tx", "pl_ty", "pl_rz"
        ]
    );
    assert_eq!(
        m.dof_names(),
        [
            "root_tx", "root_ty", "root_tz", "root_rx", "root_ry", "root_rz", "ball_rx", "ball_ry",
            "ball_rz", "pl_tx", "pl_ty", "pl_rz"
        ]
    );
    assert_eq!(m.dof_id("ball_ry"), Some(DofId(7)));
    assert_eq!(m.dof_id("nope"), None);
    assert_eq!(m.q_index("ball_qw"), Some(7));
    assert_eq!(m.neutral_q()[3], 1.0);
    assert!(!m.is_planar());
}

#[test]
fn samples_compile_with_documented_sizes() {
    for name in samples::NAMES {
        let m = samples::by_name(name).unwrap_or_else(|| panic!("{name}"));
        assert_eq!(m.name(), *name);
    }
    assert_eq!(samples::pendulum().nv(), 1);
    assert_eq!(samples::double_pendulum().nv(), 2);
    assert_eq!(samples::seven_segment().nv(), 7);
    let sw = samples::seven_segment_swing();
    assert_eq!(sw.nv(), 6);
    assert_eq!(sw.dof_names(), ["ankle_r", "knee_r", "hip_r", "hip_l", "knee_l", "ankle_l"]);
    let lb = samples::lower_body_3d();
    assert_eq!((lb.nq(), lb.nv()), (7 + 2 * (4 + 1 + 2), 6 + 2 * (3 + 1 + 2)));
    assert_eq!(samples::planar7().nv(), 7);
    assert_eq!(samples::spatial21().nv(), 21);
    assert!(samples::planar7().is_planar());
    assert!(samples::seven_segment().is_planar());
    assert!(samples::seven_segment_swing().is_planar());
    assert!(!samples::spatial21().is_planar());
    assert!(!samples::lower_body_3d().is_planar());
    let a = samples::SEED000;
    let total = a.m_h + 2.0 * (a.m_t + a.m_s + a.m_f);
    assert!((samples::seven_segment().total_mass() - total).abs() < 1e-12);
    assert!(samples::by_name("nope").is_none());
}
