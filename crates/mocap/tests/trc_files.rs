//! Every TRC file in the shared data is read, checked against SOURCES.md and the file's first
//! lines, and written back and re-read without loss (TRC → TRC).

use exodyn_mocap::LengthUnit;
use exodyn_mocap::trc::{parse_trc, read_trc, write_trc};
use std::path::Path;

/// (path under shared/data, frames, markers, rate Hz, first label).
const FILES: &[(&str, usize, usize, f64, &str)] = &[
    ("opensim-gait2354/subject01_walk1.trc", 151, 41, 60.0, "R.ASIS"),
    ("opensim-gait2354/subject01_static.trc", 300, 49, 60.0, "R.ASIS"),
    ("bmclab-opensim-running/Mod&Sim2018/ExpData/motion_capture_run.trc", 123, 78, 150.0, "RACR"),
    // Header NumMarkers = 66, but 105 markers of data (see known_values_and_gaps).
    ("btkdata/Input/TRCSamples/Gait.trc", 487, 105, 100.0, "R.Shoulder"),
];

#[test]
fn every_shared_trc_reads_and_round_trips() {
    for &(rel, frames, markers, rate, first) in FILES {
        let Some(path) = exodyn_testdata::require(rel) else { return };
        let (t, meta) = read_trc(&path).unwrap_or_else(|e| panic!("{rel}: {e}"));
        assert_eq!(t.markers.n_frames, frames, "{rel}");
        assert_eq!(t.markers.n_markers(), markers, "{rel}");
        assert_eq!(t.rate_hz, rate, "{rel}");
        assert_eq!(t.markers.labels[0], first, "{rel}");
        assert_eq!(t.point_units, LengthUnit::Millimetre, "{rel}");
        assert_eq!(t.first_frame, 1, "{rel}");
        let text = write_trc(&t, &meta).unwrap();
        let (back, meta2) = parse_trc(&text, Path::new(rel)).unwrap();
        assert_eq!(back.markers.labels, t.markers.labels, "{rel}");
        assert_eq!(back.rate_hz, t.rate_hz);
        assert_eq!(meta2.orig_num_frames, meta.orig_num_frames);
        assert_eq!(back.markers.xyz.len(), t.markers.xyz.len());
        for (a, b) in back.markers.xyz.iter().zip(&t.markers.xyz) {
            assert!(a == b || (a.is_nan() && b.is_nan()), "{rel}: {a} vs {b}");
        }
    }
}

#[test]
fn known_values_and_gaps() {
    if let Some(p) = exodyn_testdata::require("opensim-gait2354/subject01_walk1.trc") {
        let (t, _) = read_trc(&p).unwrap();
        // Frame 1: 617.247620  1055.275020  170.781980 (R.ASIS)
        assert_eq!(t.markers.get(0, 0), [617.24762, 1055.27502, 170.78198]);
        assert!(t.markers.xyz.iter().all(|v| v.is_finite()));
    }
    if let Some(p) = exodyn_testdata::require(
        "bmclab-opensim-running/Mod&Sim2018/ExpData/motion_capture_run.trc",
    ) {
        let (t, _) = read_trc(&p).unwrap();
        // Frame 1: RASH (5th marker) is empty in the file.
        assert!(t.markers.get(0, 4).iter().all(|v| v.is_nan()));
        assert_eq!(t.markers.get(0, 3), [75.12898, 1370.45752, -186.55106]);
    }
    if let Some(p) = exodyn_testdata::require("btkdata/Input/TRCSamples/Gait.trc") {
        let (t, meta) = read_trc(&p).unwrap();
        // CRLF line ends; frame 1 has no marker at all.
        assert!(t.markers.get(0, 0).iter().all(|v| v.is_nan()));
        assert!(t.markers.xyz.iter().any(|v| v.is_finite()));
        // 33 labels, NumMarkers = 66, data lines up to 317 fields = 105 markers: nothing is
        // dropped. Frame 1, fields 201–203 (1-based) are marker 67: 4012.05127 112.96879 1347.57288.
        assert_eq!(t.markers.n_markers(), 105);
        assert_eq!(t.markers.labels[32], "PX");
        assert_eq!(t.markers.labels[33], "unlabeled_34");
        assert_eq!(t.markers.get(0, 66), [4012.05127, 112.96879, 1347.57288]);
        assert_eq!(meta.warnings.len(), 1);
    }
}

/// OpenSim 4.6 read exodyn's TRC output of these two files (tests/data/opensim_reads_exodyn_trc.py):
/// rows, markers, missing points, sum of the present coordinates.
#[test]
fn opensim_reads_what_exodyn_writes() {
    let cases = [
        ("btkdata/Input/C3DSamples/others/Gait.c3d", 487, 33, 9682, 8766962.491577864),
        ("btkdata/Input/TRCSamples/Gait.trc", 487, 105, 39015, 10706212.381419973),
    ];
    for (rel, rows, markers, missing, sum) in cases {
        let Some(p) = exodyn_testdata::require(rel) else { return };
        let trial = exodyn_mocap::read_trial(&p).unwrap();
        let text = write_trc(&trial, &exodyn_mocap::TrcMeta::for_trial(&trial, "x.trc")).unwrap();
        // Every data line has 2 + 3·markers fields as OpenSim counts them (a trailing empty
        // field is dropped by its tokenizer, so exodyn adds one tab after a trailing gap).
        for line in text.lines().skip(6) {
            let mut fields: Vec<&str> = line.split('\t').collect();
            if fields.last() == Some(&"") {
                fields.pop();
            }
            assert_eq!(fields.len(), 2 + 3 * markers, "{rel}: {line:.60}");
        }
        let (t, _) = parse_trc(&text, Path::new(rel)).unwrap();
        assert_eq!(t.markers.n_frames, rows);
        assert_eq!(t.markers.n_markers(), markers);
        let m = &t.markers;
        let nan = (0..rows * markers).filter(|&k| m.xyz[3 * k].is_nan()).count();
        let s: f64 = m.xyz.iter().filter(|v| !v.is_nan()).sum();
        assert_eq!(nan, missing, "{rel}");
        assert!((s - sum).abs() < 1e-6 * sum.abs(), "{rel}: {s} vs OpenSim {sum}");
    }
}
