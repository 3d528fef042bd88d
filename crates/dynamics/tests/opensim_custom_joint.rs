//! Layer 5: the custom joint's convention against OpenSim 4.6 (fixture and script in
//! tests/data: an OpenSim CustomJoint with non-orthogonal rotation axes, linear functions).

use exodyn_dynamics::*;
use exodyn_model::*;

#[test]
fn custom_joint_pose_matches_opensim() {
    let text = include_str!("data/opensim_custom_joint.txt");
    let line = |key: &str| -> Vec<f64> {
        let l = text.lines().find(|l| l.starts_with(key)).unwrap();
        l.split_whitespace().skip(1).map(|x| x.parse().unwrap()).collect()
    };
    let (q, r, p) = (line("q "), line("R "), line("p "));
    let axes = [
        Vec3::new(0.3, 0.5, 0.8),
        Vec3::new(1.0, 0.0, 0.2),
        Vec3::new(0.0, 1.0, 0.1),
        Vec3::x(),
        Vec3::y(),
        Vec3::z(),
    ];
    let ta = |k: usize| TransformAxis::coordinate(axes[k], k);
    let custom =
        CustomJoint { rotations: [ta(0), ta(1), ta(2)], translations: [ta(3), ta(4), ta(5)] };
    let mut s = ModelSpec::new("osim", Vec3::new(0.0, -9.80665, 0.0));
    let names = ["c0", "c1", "c2", "c3", "c4", "c5"];
    s.segment(
        "b",
        None,
        JointSpec::new("j", JointKind::Custom(custom)).with_coordinates(names),
        1.0,
        Vec3::zeros(),
        Mat3::identity() * 0.1,
    );
    let m = s.compile().unwrap();
    let mut ws = Workspace::new(&m);
    fk_positions(&m, &mut ws, &q).unwrap();
    let x = ws.pose_world()[0];
    for i in 0..3 {
        for j in 0..3 {
            assert!((x.rot.m[(i, j)] - r[3 * i + j]).abs() < 1e-14, "R[{i}{j}]");
        }
        assert!((x.trans[i] - p[i]).abs() < 1e-15);
    }
}
