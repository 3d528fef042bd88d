//! `inspect` as a library call: the frames each marker misses in a TRC written with known gaps,
//! and the refusal of a file that is not a marker file.

use std::path::Path;

use exodyn_mocap::{LengthUnit, Markers, TrcMeta, Trial};
use exodyn_pipeline::UsageError;
use exodyn_pipeline::inspect::inspect;

#[test]
fn the_gaps_written_are_the_gaps_counted() {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("pipeline-inspect");
    std::fs::create_dir_all(&d).unwrap();
    let n = 10;
    let mut xyz = Vec::new();
    for f in 0..n {
        // A misses frames 3 and 4 (one coordinate is enough), C misses frame 9, B none
        let a = if f == 3 || f == 4 { [f64::NAN, 1.0, 2.0] } else { [0.1 * f as f64, 1.0, 2.0] };
        let c = if f == 9 { [f64::NAN; 3] } else { [3.0, 3.0, 3.0] };
        xyz.extend(a);
        xyz.extend([5.0, 6.0, 7.0]);
        xyz.extend(c);
    }
    let trial = Trial {
        rate_hz: 50.0,
        first_frame: 1,
        point_units: LengthUnit::Millimetre,
        markers: Markers {
            labels: vec!["A".into(), "B".into(), "C".into()],
            xyz,
            residuals: Vec::new(),
            n_frames: n,
        },
        analogs: None,
        force_plates: Vec::new(),
        events: Vec::new(),
        subject: Vec::new(),
    };
    let meta = TrcMeta {
        file_name: "gaps.trc".into(),
        camera_rate_hz: 50.0,
        orig_data_rate_hz: 50.0,
        orig_data_start_frame: 1,
        orig_num_frames: n,
        start_time_s: 0.0,
        warnings: Vec::new(),
    };
    let p = d.join("gaps.trc");
    std::fs::write(&p, exodyn_mocap::write_trc(&trial, &meta).unwrap()).unwrap();
    let r = inspect(&p).unwrap();
    assert_eq!(r.gaps, vec![("A".to_string(), 2), ("B".to_string(), 0), ("C".to_string(), 1)]);
    assert!(r.c3d.is_none());
    assert_eq!((r.trial.markers.n_frames, r.trial.rate_hz), (n, 50.0));
    let e = inspect(&d.join("x.mot")).unwrap_err();
    assert!(e.downcast_ref::<UsageError>().is_some(), "{e}");
}
