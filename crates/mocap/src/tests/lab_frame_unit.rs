//! Unit tests of `lab_frame`.

use super::*;
use crate::{LengthUnit, Markers};

fn walking(dir: [f64; 3]) -> Trial {
    let n = 50;
    let mut xyz = Vec::new();
    for f in 0..n {
        for off in [[0.0, 0.0, 1000.0], [100.0, 50.0, 900.0]] {
            for i in 0..3 {
                xyz.push(off[i] + dir[i] * f as f64 * 30.0);
            }
        }
    }
    Trial {
        rate_hz: 100.0,
        first_frame: 1,
        point_units: LengthUnit::Millimetre,
        markers: Markers {
            labels: vec!["A".into(), "B".into()],
            xyz,
            residuals: vec![],
            n_frames: n,
        },
        analogs: None,
        force_plates: vec![],
        events: vec![],
        subject: vec![],
    }
}

#[test]
fn detects_progression_and_builds_a_right_handed_frame() {
    let z = Axis::parse("z").unwrap();
    for (dir, fwd) in [([0.0, -1.0, 0.0], "-y"), ([1.0, 0.1, 0.0], "+x"), ([-0.2, 0.9, 0.0], "+y")]
    {
        let t = walking(dir);
        let f = opensim_frame(&t, z, None).unwrap();
        assert_eq!(f.forward.name(), fwd);
        // rows orthonormal, determinant +1
        let det = f.r[0][0] * (f.r[1][1] * f.r[2][2] - f.r[1][2] * f.r[2][1])
            - f.r[0][1] * (f.r[1][0] * f.r[2][2] - f.r[1][2] * f.r[2][0])
            + f.r[0][2] * (f.r[1][0] * f.r[2][1] - f.r[1][1] * f.r[2][0]);
        assert_eq!(det, 1.0);
        // up maps to y, forward to x
        assert_eq!(f.apply([0.0, 0.0, 1.0]), [0.0, 1.0, 0.0]);
        assert_eq!(f.apply(f.forward.vector()), [1.0, 0.0, 0.0]);
    }
    let standing = walking([0.0, 0.0, 0.0]);
    let e = opensim_frame(&standing, z, None).unwrap_err();
    assert!(e.contains("--forward"), "{e}");
    assert!(Axis::parse("w").is_err());
    assert!(OpenSimFrame::new(z, Axis::parse("-z").unwrap(), 0.0, String::new()).is_err());
}
