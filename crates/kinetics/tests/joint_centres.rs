//! Tests of `exodyn_kinetics::joint_centres` (moved from the unit-test module of `src/joint_centres.rs`).

use exodyn_kinetics::cardan::{Sequence, compose};
use exodyn_kinetics::joint_centres::*;
use nalgebra::Vector3;

fn pelvis(rot: nalgebra::Matrix3<f64>, t: Vector3<f64>) -> Pelvis {
    // ISB local: ASIS at ±0.125 m on z, mid-PSIS 0.16 m behind.
    let p = |v: Vector3<f64>| rot * v + t;
    Pelvis {
        right_asis: p(Vector3::new(0.0, 0.0, 0.125)),
        left_asis: p(Vector3::new(0.0, 0.0, -0.125)),
        posterior: p(Vector3::new(-0.16, 0.0, 0.0)),
    }
}

#[test]
fn regressions_are_frame_invariant_and_symmetric() {
    let rot = compose(Sequence::YXZ, [1.2, 0.1, -0.2]);
    let t = Vector3::new(1.0, 0.95, 0.3);
    let pv = pelvis(rot, t);
    for m in [
        HipRegression::Bell,
        HipRegression::Harrington,
        HipRegression::Davis { leg_length: 0.9, marker_radius: 0.007 },
    ] {
        let local = hip_centre_local(m, 0.25, 0.16).unwrap();
        let h = hip_centres(m, &pv).unwrap();
        assert!((h.right - (rot * local + t)).norm() < 1e-12, "{m:?}");
        let lmirror = Vector3::new(local.x, local.y, -local.z);
        assert!((h.left - (rot * lmirror + t)).norm() < 1e-12, "{m:?}");
    }
    // Bell: inter-HJC distance 0.72 PW.
    let h = hip_centres(HipRegression::Bell, &pv).unwrap();
    assert!(((h.right - h.left).norm() - 0.72 * 0.25).abs() < 1e-12);
}

#[test]
fn the_three_regressions_agree_on_an_adult_pelvis() {
    // PW 0.25 m, PD 0.16 m, leg 0.90 m: published comparisons (Harrington 2007, Sangeux
    // 2014) put the methods within about 3 cm of each other.
    let b = hip_centre_local(HipRegression::Bell, 0.25, 0.16).unwrap();
    let h = hip_centre_local(HipRegression::Harrington, 0.25, 0.16).unwrap();
    let d = hip_centre_local(
        HipRegression::Davis { leg_length: 0.9, marker_radius: 0.007 },
        0.25,
        0.16,
    )
    .unwrap();
    assert!((b - h).norm() < 0.03, "{b} {h}");
    assert!((d - h).norm() < 0.035, "{d} {h}");
    // Harrington closed form: x = −0.0483, y = −0.0859, z = 0.0898.
    assert!((h - Vector3::new(-0.0483, -0.0859, 0.0898)).norm() < 1e-12);
    assert!(hip_centre_local(HipRegression::Harrington, 0.25, f64::NAN).is_err());
    assert!(hip_centre_local(HipRegression::Bell, 0.0, 0.1).is_err());
}

#[test]
fn midpoint_of_epicondyles() {
    let k = midpoint(&Vector3::new(0.1, 0.5, 0.05), &Vector3::new(0.1, 0.5, -0.05));
    assert!((k - Vector3::new(0.1, 0.5, 0.0)).norm() < 1e-15);
}
