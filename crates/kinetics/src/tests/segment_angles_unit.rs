//! Unit tests of `segment_angles` (private items).

use super::*;
use crate::cardan::compose;

fn seg(p: &str, s: &str) -> SegmentDef {
    SegmentDef {
        name: "s".into(),
        origin: vec!["O".into()],
        axis_point: vec!["A".into()],
        plane_point: vec!["P".into()],
        primary: SignedAxis::parse(p).unwrap(),
        secondary: SignedAxis::parse(s).unwrap(),
    }
}

#[test]
fn signed_axes_flip_the_frame_and_stay_right_handed() {
    let o = Vector3::new(1.0, 2.0, 3.0);
    let a = o + Vector3::new(0.0, 0.0, 0.4);
    let p = o + Vector3::new(0.2, 0.0, 0.1);
    let r = frame_from_points(&seg("z", "x"), o, a, p).unwrap().unwrap();
    assert!((r - Matrix3::identity()).abs().max() < 1e-15);
    let r = frame_from_points(&seg("z", "-x"), o, a, p).unwrap().unwrap();
    assert!((r.column(0) + Vector3::x()).norm() < 1e-15);
    assert!((r.determinant() - 1.0).abs() < 1e-12);
    let r =
        frame_from_points(&seg("-y", "z"), o, o + Vector3::new(0.0, 0.3, 0.0), a).unwrap().unwrap();
    assert!((r.column(1) + Vector3::y()).norm() < 1e-15);
    assert!((r.determinant() - 1.0).abs() < 1e-12);
}

#[test]
fn collinear_and_missing_points() {
    let o = Vector3::zeros();
    let a = Vector3::new(0.0, 0.0, 1.0);
    let e = frame_from_points(&seg("z", "x"), o, a, Vector3::new(0.0, 0.0, 2.0)).unwrap_err();
    assert!(e.to_string().contains("collinear"), "{e}");
    let nan = Vector3::new(f64::NAN, 0.0, 0.0);
    assert_eq!(frame_from_points(&seg("z", "x"), o, a, nan).unwrap(), None);
}

#[test]
fn relative_angles_recover_a_composed_rotation() {
    let reference = compose(Sequence::ZXY, [0.4, -0.2, 1.0]);
    for s in Sequence::ALL {
        let want = if s.is_proper_euler() { [0.3, 0.7, -0.5] } else { [0.3, -0.4, 1.2] };
        let distal = reference * compose(s, want);
        let got = relative_angles(s, Some(&reference), Some(&distal));
        for k in 0..3 {
            assert!((got[k] - want[k]).abs() < 1e-12, "{s:?} {k}: {got:?} vs {want:?}");
        }
    }
}

#[test]
fn progression_follows_the_horizontal_path() {
    let path: Vec<Vector3<f64>> =
        (0..5).map(|i| Vector3::new(-(i as f64), 0.1 * i as f64, 1.0 + 0.01 * i as f64)).collect();
    let r = progression_frame(&path, Vector3::z()).unwrap();
    let x = Vector3::new(-1.0, 0.1, 0.0).normalize();
    assert!((r.column(0) - x).norm() < 1e-12);
    assert!((r.column(2) - Vector3::z()).norm() < 1e-15);
}
