//! Tests of `exodyn_mocap::trc` (moved from the unit-test module of `src/trc.rs`).

use exodyn_mocap::trc::*;
use exodyn_mocap::trial::LengthUnit;
use std::path::Path;

const SMALL: &str = "PathFileType\t4\t(X/Y/Z)\tsmall.trc\n\
DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n\
100.00\t100.00\t3\t2\tmm\t100.00\t1\t3\n\
Frame#\tTime\tA\t\t\tB\t\t\n\
\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n\
\n\
1\t0.000\t1\t2\t3\t4\t5\t6\n\
2\t0.010\t\t\t\t7\t8\t9\n\
3\t0.020\t1.5\t2.5\t3.5\n";

#[test]
fn reads_gaps_and_short_lines_as_nan_and_writes_them_back_empty() {
    let (t, meta) = parse_trc(SMALL, Path::new("small.trc")).unwrap();
    assert_eq!(t.markers.labels, ["A", "B"]);
    assert_eq!(t.markers.n_frames, 3);
    assert_eq!(t.rate_hz, 100.0);
    assert_eq!(t.point_units, LengthUnit::Millimetre);
    assert_eq!(t.markers.get(0, 1), [4.0, 5.0, 6.0]);
    assert!(t.markers.get(1, 0).iter().all(|v| v.is_nan()));
    assert!(t.markers.get(2, 1).iter().all(|v| v.is_nan()));
    let text = write_trc(&t, &meta).unwrap();
    assert!(text.contains("\n2\t0.01\t\t\t\t7\t8\t9\n"), "{text}");
    assert!(text.contains("\n3\t0.02\t1.5\t2.5\t3.5\t\t\t\t\n"), "trailing gap + one tab: {text}");
    let (back, _) = parse_trc(&text, Path::new("again.trc")).unwrap();
    assert_eq!(back.markers.labels, t.markers.labels);
    for (a, b) in back.markers.xyz.iter().zip(&t.markers.xyz) {
        assert!(a == b || (a.is_nan() && b.is_nan()));
    }
}

#[test]
fn corrupted_files_name_the_line() {
    let cases: Vec<(String, usize, &str)> = vec![
        (SMALL.replace("PathFileType", "Path"), 1, "PathFileType"),
        (SMALL.replace("\t3\t2\tmm", "\t3\t1\tmm"), 4, "NumMarkers"),
        (SMALL.replace("\t3\t2\tmm", "\t4\t2\tmm"), 9, "NumFrames"),
        (SMALL.replace("mm\t100", "inch\t100"), 3, "Units"),
        (SMALL.replace("100.00\t100.00", "abc\t100.00"), 3, "DataRate"),
        (SMALL.replace("\t7\t8", "\t7\tx8"), 8, "Y of marker B"),
        (SMALL.replace("3\t0.020", "three\t0.020"), 9, "Frame#"),
    ];
    for (text, line, needle) in cases {
        let e = parse_trc(&text, Path::new("bad.trc")).unwrap_err().to_string();
        assert!(e.starts_with(&format!("bad.trc:{line}:")), "{e}");
        assert!(e.contains(needle), "{e}");
    }
    assert!(parse_trc("", Path::new("empty.trc")).is_err());
}
