//! The `.osim` writer is the inverse of the reader: each OpenSim model of the shared data, read,
//! written and read again, has the same bodies, joints (kinds, axes, functions, frames to
//! 1e-15), coordinates, markers and couplings. That OpenSim itself opens the written files and
//! gives the same marker positions is checked in `crates/cli/tests/osim_roundtrip.rs` against an
//! OpenSim 4.6 fixture.

use exodyn_model::osim::{self, WriteOptions};
use exodyn_model::{JointKind, ModelSpec, Pose, Rot3, Vec3};

fn close_pose(a: &Pose, b: &Pose, what: &str) {
    let dr = (a.rot.m - b.rot.m).abs().max();
    let dt = (a.trans - b.trans).abs().max();
    assert!(dr < 1e-15 && dt == 0.0, "{what}: rotation differs by {dr:e}, translation by {dt:e}");
}

fn same_model(a: &ModelSpec, b: &ModelSpec) {
    assert_eq!(a.name, b.name);
    assert_eq!(a.gravity, b.gravity);
    assert_eq!(a.segments.len(), b.segments.len());
    for (x, y) in a.segments.iter().zip(&b.segments) {
        assert_eq!(x.name, y.name);
        assert_eq!(x.parent, y.parent, "{}", x.name);
        assert_eq!((x.mass, x.com, x.inertia), (y.mass, y.com, y.inertia), "{}", x.name);
        assert_eq!(x.joint.name, y.joint.name);
        assert_eq!(x.joint.coordinates, y.joint.coordinates, "{}", x.joint.name);
        match (&x.joint.kind, &y.joint.kind) {
            (JointKind::Custom(p), JointKind::Custom(q)) => {
                for (s, t) in p
                    .rotations
                    .iter()
                    .chain(&p.translations)
                    .zip(q.rotations.iter().chain(&q.translations))
                {
                    assert_eq!(s.coordinate, t.coordinate, "{}", x.joint.name);
                    assert_eq!(s.function, t.function, "{}", x.joint.name);
                    // constant-zero axes may be any independent direction
                    if !s.function.is_constant() {
                        assert_eq!(s.axis, t.axis, "{}", x.joint.name);
                    }
                }
            }
            (p, q) => assert_eq!(p, q, "{}", x.joint.name),
        }
        close_pose(&x.joint.parent_to_joint, &y.joint.parent_to_joint, &x.joint.name);
        close_pose(&x.joint.child_to_joint, &y.joint.child_to_joint, &x.joint.name);
    }
    assert_eq!(a.frames, b.frames);
}

fn round_trip(rel: &str) {
    let Some(path) = exodyn_testdata::require(rel) else { return };
    let m = osim::read(&path).unwrap();
    let fixed = vec!["RASI".to_string()];
    let w = osim::write(
        &m.spec,
        &WriteOptions {
            coordinates: &m.coordinates,
            couplings: &m.couplings,
            fixed_markers: &fixed,
            comment_lines: &["made by -- a test".into()],
        },
    )
    .unwrap();
    let back = osim::parse(&w.text, "written").unwrap_or_else(|e| panic!("{rel}: {e}"));
    same_model(&m.spec, &back.spec);
    assert_eq!(m.coordinates, back.coordinates, "{rel}");
    assert_eq!(m.couplings, back.couplings, "{rel}");
    assert_eq!(back.version, 40000);
    assert!(back.skipped.is_empty(), "{:?}", back.skipped);
}

#[test]
fn gait2354_round_trips() {
    round_trip("opensim-gait2354/OutputReference/subject01_simbody.osim");
    round_trip("opensim-gait2354/Models/gait2354_simbody.osim");
}

#[test]
fn gait10dof18musc_round_trips() {
    round_trip("opensim-gait10dof18musc/OutputReference/subject01.osim");
}

#[test]
fn rajagopal_opensim3_round_trips_as_opensim4() {
    round_trip("bmclab-opensim-running/Mod&Sim2018/Scale/Rajagopal2015_scaled.osim");
}

/// Body-fixed X–Y–Z angles: R(angles(R)) = R, also at gimbal lock.
#[test]
fn euler_angles_invert_the_orientation() {
    for (a, b, c) in [
        (0.3, -1.1, 2.9),
        (-3.0, 0.2, -0.7),
        (0.4, std::f64::consts::FRAC_PI_2, 0.0),
        (1.0, -std::f64::consts::FRAC_PI_2, 0.0),
    ] {
        let r = Rot3::rot_x(a) * Rot3::rot_y(b) * Rot3::rot_z(c);
        let v = osim::xyz_body_fixed_angles(&r);
        let back = Rot3::rot_x(v.x) * Rot3::rot_y(v.y) * Rot3::rot_z(v.z);
        assert!((back.m - r.m).abs().max() < 1e-15, "{a} {b} {c}: {v:?}");
    }
}

/// Exodyn-native joints without an OpenSim counterpart are refused with the joint's name;
/// revolute axes other than z become custom joints that read back to the same motion.
#[test]
fn native_joints() {
    let mut s = ModelSpec::new("m", Vec3::new(0.0, 0.0, -9.81));
    s.segment(
        "a",
        None,
        exodyn_model::JointSpec::new(
            "hinge",
            JointKind::Revolute { axis: Vec3::new(1.0, 2.0, 0.5) },
        ),
        2.0,
        Vec3::new(0.1, 0.0, 0.0),
        exodyn_model::Mat3::identity() * 0.01,
    );
    let w = osim::write(&s, &WriteOptions::default()).unwrap();
    let back = osim::parse(&w.text, "w").unwrap();
    let JointKind::Custom(c) = &back.spec.segments[0].joint.kind else { panic!("custom expected") };
    assert_eq!(c.rotations[0].coordinate, Some(0));
    assert!((c.rotations[0].axis - Vec3::new(1.0, 2.0, 0.5).normalize()).norm() < 1e-15);
    assert_eq!(back.coordinates[0].name, "hinge");
    assert!(w.notes.iter().any(|n| n.contains("hinge")), "{:?}", w.notes);
    s.segments[0].joint.kind = JointKind::Spherical;
    let e = osim::write(&s, &WriteOptions::default()).unwrap_err().to_string();
    assert!(e.contains("joint `hinge`") && e.contains("quaternion"), "{e}");
}
