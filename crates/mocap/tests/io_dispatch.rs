//! Reading and writing by extension; corrupted real files give errors naming file and line.

use exodyn_mocap::io::{Format, Motion, markers_table, read_motion, write_table, write_trial};
use exodyn_mocap::sto::parse_sto;
use exodyn_mocap::trc::parse_trc;
use std::path::Path;

#[test]
fn extensions_choose_the_format() {
    assert_eq!(Format::from_path(Path::new("a/B.TRC")).unwrap(), Format::Trc);
    assert_eq!(Format::from_path(Path::new("x.mot")).unwrap(), Format::Mot);
    assert!(Format::from_path(Path::new("x.txt")).unwrap_err().to_string().contains(".c3d, .trc"));
    assert!(
        read_motion(Path::new("/nonexistent/x.c3d")).unwrap_err().to_string().contains("x.c3d")
    );
    assert!(
        read_motion(Path::new("/nonexistent/x.trc"))
            .unwrap_err()
            .to_string()
            .contains("cannot read")
    );
}

#[test]
fn trc_markers_to_csv_and_sto_keep_values() {
    let Some(p) = exodyn_testdata::require("opensim-gait2354/subject01_walk1.trc") else { return };
    let Motion::Trial(trial, meta) = read_motion(&p).unwrap() else { panic!("not a trial") };
    let sto =
        write_trial(Path::new("out.sto"), &trial, meta.as_ref(), &["exodyn_version=test".into()])
            .unwrap();
    let t = parse_sto(std::str::from_utf8(&sto).unwrap(), Path::new("out.sto")).unwrap();
    assert_eq!(t.columns[0], "R.ASIS_x");
    assert_eq!(t.n_columns(), 41 * 3);
    assert_eq!(t.get(0, 1), Some(1055.27502));
    assert_eq!(t.header_value("Units"), Some("mm"));
    let csv = write_table(Path::new("out.csv"), &markers_table(&trial, None), &[]).unwrap();
    assert!(std::str::from_utf8(&csv).unwrap().starts_with("time,R.ASIS_x,R.ASIS_y"));
    assert!(write_table(Path::new("out.trc"), &t, &[]).is_err());
}

#[test]
fn truncated_and_damaged_real_files_are_errors() {
    if let Some(p) = exodyn_testdata::require("opensim-gait2354/subject01_walk1.trc") {
        let text = std::fs::read_to_string(&p).unwrap();
        let cut: String = text.lines().take(100).map(|l| format!("{l}\n")).collect();
        let e = parse_trc(&cut, Path::new("walk1.trc")).unwrap_err().to_string();
        assert!(e.starts_with("walk1.trc:100:") && e.contains("NumFrames = 151"), "{e}");
        let damaged = text.replacen("617.247620", "617.2x7620", 1);
        let e = parse_trc(&damaged, Path::new("walk1.trc")).unwrap_err().to_string();
        assert!(e.starts_with("walk1.trc:7:") && e.contains("R.ASIS"), "{e}");
    }
    if let Some(p) = exodyn_testdata::require("opensim-gait2354/subject01_walk1_grf.mot") {
        let text = std::fs::read_to_string(&p).unwrap();
        let cut: String = text.lines().take(500).map(|l| format!("{l}\n")).collect();
        let e = parse_sto(&cut, Path::new("grf.mot")).unwrap_err().to_string();
        assert!(e.contains("grf.mot:") && e.contains("header says 1501 rows"), "{e}");
        let nan_time = text.replacen("\n0.0017\t", "\nabc\t", 1);
        let e = parse_sto(&nan_time, Path::new("grf.mot")).unwrap_err().to_string();
        assert!(e.starts_with("grf.mot:9:") && e.contains("not a number"), "{e}");
    }
}

#[test]
fn c3d_goes_to_trc_and_sto_and_back_to_c3d() {
    let Some(p) = exodyn_testdata::require("btkdata/Input/C3DSamples/others/Gait.c3d") else {
        return;
    };
    let Motion::C3d(f) = read_motion(&p).unwrap() else { panic!("not a C3D") };
    let trial = &f.trial;
    // Markers to TRC: same labels, same values (gaps stay gaps).
    let trc = write_trial(Path::new("g.trc"), trial, None, &[]).unwrap();
    let (back, _) = parse_trc(std::str::from_utf8(&trc).unwrap(), Path::new("g.trc")).unwrap();
    assert_eq!(back.markers.labels, trial.markers.labels);
    for (a, b) in back.markers.xyz.iter().zip(&trial.markers.xyz) {
        assert!(a == b || (a.is_nan() && b.is_nan()));
    }
    // Analogs to STO: 28 channels at 1000 Hz, units in the header.
    let sto = write_trial(Path::new("g.sto"), trial, None, &[]).unwrap();
    let t = parse_sto(std::str::from_utf8(&sto).unwrap(), Path::new("g.sto")).unwrap();
    let a = trial.analogs.as_ref().unwrap();
    assert_eq!(t.columns, a.labels);
    assert_eq!(t.n_rows(), a.n_samples);
    assert_eq!(t.data, a.values);
    assert_eq!(t.header_value("units.F1X"), Some("N"));
    // C3D → C3D keeps markers and analogs (to f32, the format's precision).
    let c3d =
        exodyn_mocap::io::write_trial_from(Path::new("g.c3d"), trial, None, Some(&f), &[]).unwrap();
    let again = exodyn_mocap::c3d::read_c3d_bytes(&c3d).unwrap();
    assert_eq!(again.trial.markers.labels, trial.markers.labels);
    for (x, y) in again.trial.markers.xyz.iter().zip(&trial.markers.xyz) {
        assert!(
            (x - y).abs() <= 1e-6 * y.abs().max(1.0) || (x.is_nan() && y.is_nan()),
            "{x} vs {y}"
        );
    }
}
