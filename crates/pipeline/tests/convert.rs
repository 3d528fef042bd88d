//! `convert` as a library call against closed forms: a gap in a straight line is filled back
//! onto the line (a cubic spline reproduces linear data), a constant column stays constant
//! through the low-pass filter, and millimetres become metres by a factor 1000.

use std::path::{Path, PathBuf};

use exodyn_mocap::LengthUnit;
use exodyn_pipeline::UsageError;
use exodyn_pipeline::convert::{ConvertOptions, convert};

fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("pipeline-convert").join(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn gaps_in_a_line_are_filled_onto_it_and_constants_survive_the_filter() {
    let d = dir("table");
    let mut t = exodyn_mocap::Table::new("t", vec!["line".into(), "flat".into()], false);
    for i in 0..200 {
        let s = i as f64 / 100.0;
        let line = if (50..53).contains(&i) { f64::NAN } else { 2.0 * s + 1.0 };
        t.push_row(s, &[line, 7.5]).unwrap();
    }
    let input = d.join("in.sto");
    std::fs::write(&input, exodyn_mocap::write_sto(&t, &[]).unwrap()).unwrap();
    let r = convert(&ConvertOptions {
        input: input.clone(),
        output: d.join("out.sto"),
        fill_gaps: Some(5),
        filter_hz: Some(10.0),
        ..ConvertOptions::default()
    })
    .unwrap();
    let text = String::from_utf8(r.bytes).unwrap();
    let back = exodyn_mocap::sto::parse_sto(&text, Path::new("out.sto")).unwrap();
    let (line, flat) = (back.column_by_name("line").unwrap(), back.column_by_name("flat").unwrap());
    // a 4th-order zero-lag low-pass keeps a line (away from the ends) and a constant
    for (i, (l, f)) in line.iter().zip(&flat).enumerate().skip(20).take(160) {
        let s = i as f64 / 100.0;
        assert!((l - (2.0 * s + 1.0)).abs() < 1e-6, "row {i}: {l}");
        assert!((f - 7.5).abs() < 1e-9, "row {i}: {f}");
    }
    assert!(r.summary.iter().any(|l| l.contains("filled 1 gaps (3 samples)")), "{:?}", r.summary);
    // a table has no markers or units to convert: a usage error
    let e = convert(&ConvertOptions {
        input,
        output: d.join("x.sto"),
        units: Some(LengthUnit::Metre),
        ..ConvertOptions::default()
    })
    .err()
    .unwrap();
    assert!(e.downcast_ref::<UsageError>().is_some(), "{e}");
}

#[test]
fn millimetres_become_metres() {
    let d = dir("units");
    let trial = exodyn_mocap::Trial {
        rate_hz: 100.0,
        first_frame: 1,
        point_units: LengthUnit::Millimetre,
        markers: exodyn_mocap::Markers {
            labels: vec!["A".into(), "B".into()],
            xyz: vec![1000.0, 250.0, -40.0, 3.0, 0.5, 12.0, 1001.0, 251.0, -41.0, 4.0, 1.5, 13.0],
            residuals: Vec::new(),
            n_frames: 2,
        },
        analogs: None,
        force_plates: Vec::new(),
        events: Vec::new(),
        subject: Vec::new(),
    };
    let meta = exodyn_mocap::TrcMeta {
        file_name: "in.trc".into(),
        camera_rate_hz: 100.0,
        orig_data_rate_hz: 100.0,
        orig_data_start_frame: 1,
        orig_num_frames: 2,
        start_time_s: 0.0,
        warnings: Vec::new(),
    };
    let input = d.join("in.trc");
    std::fs::write(&input, exodyn_mocap::write_trc(&trial, &meta).unwrap()).unwrap();
    let out = d.join("out.trc");
    let r = convert(&ConvertOptions {
        input,
        output: out.clone(),
        units: Some(LengthUnit::Metre),
        markers: Some(vec!["B".into()]),
        ..ConvertOptions::default()
    })
    .unwrap();
    std::fs::write(&out, &r.bytes).unwrap();
    let (back, _) = exodyn_mocap::read_trc(&out).unwrap();
    assert_eq!(back.markers.labels, vec!["B".to_string()]);
    assert_eq!(back.point_units, LengthUnit::Metre);
    let want = [0.003, 0.0005, 0.012, 0.004, 0.0015, 0.013];
    for (g, w) in back.markers.xyz.iter().zip(want) {
        assert!((g - w).abs() < 1e-12, "{g} vs {w}");
    }
}
