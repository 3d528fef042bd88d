//! Corrupted C3D files made here: each must give a clear error (never a panic).

use exodyn_mocap::c3d::{C3dError, read_c3d_bytes, write_c3d_bytes};
use exodyn_mocap::{Analogs, ForcePlate, LengthUnit, Markers, Trial};

/// A small valid trial: 3 markers, 10 frames at 100 Hz, 7 analog channels at 1000 Hz
/// (a type-2 plate on channels 1–6 plus one EMG).
fn sample_trial() -> Trial {
    let (nf, nm, nch, spf) = (10, 3, 7, 10);
    let xyz = (0..nf * nm * 3).map(|i| i as f64 * 1.5 - 20.0).collect();
    let values = (0..nf * spf * nch).map(|i| (i % 97) as f64 * 0.25).collect();
    Trial {
        rate_hz: 100.0,
        first_frame: 1,
        point_units: LengthUnit::Millimetre,
        markers: Markers {
            labels: vec!["A".into(), "B".into(), "C".into()],
            xyz,
            residuals: vec![0.5; nf * nm],
            n_frames: nf,
        },
        analogs: Some(Analogs {
            labels: (1..=nch).map(|i| format!("ch{i}")).collect(),
            units: vec![
                "N".into(),
                "N".into(),
                "N".into(),
                "Nmm".into(),
                "Nmm".into(),
                "Nmm".into(),
                "V".into(),
            ],
            rate_hz: 1000.0,
            values,
            n_samples: nf * spf,
        }),
        force_plates: vec![ForcePlate {
            plate_type: 2,
            corners: [
                [200.0, 300.0, 0.0],
                [-200.0, 300.0, 0.0],
                [-200.0, -300.0, 0.0],
                [200.0, -300.0, 0.0],
            ],
            origin: [0.0, 0.0, -40.0],
            channels: (0..6).collect(),
            cal_matrix: vec![],
            zero: None,
        }],
        events: vec![],
        subject: vec![],
    }
}

fn good() -> Vec<u8> {
    write_c3d_bytes(&sample_trial(), None).unwrap()
}

fn err_of(bytes: &[u8]) -> String {
    match read_c3d_bytes(bytes) {
        Ok(_) => panic!("corrupt file was accepted"),
        Err(e) => e.to_string(),
    }
}

/// Byte offset of the record named `name` (first match) in the parameter section.
fn record_offset(bytes: &[u8], name: &str) -> usize {
    let n = name.len();
    (512..bytes.len() - n)
        .find(|&i| bytes[i] as usize == n && &bytes[i + 2..i + 2 + n] == name.as_bytes())
        .unwrap()
}

#[test]
fn the_sample_itself_reads_back() {
    let f = read_c3d_bytes(&good()).unwrap();
    let (a, b) = (&f.trial.markers, &sample_trial().markers);
    assert_eq!((&a.labels, &a.xyz), (&b.labels, &b.xyz));
    // Residuals are stored as a byte × |POINT:SCALE| (scale chosen as 0.5/255 here).
    assert!(a.residuals.iter().all(|r| (r - 0.5).abs() < 1e-6));
    assert!(f.warnings.is_empty(), "{:?}", f.warnings);
}

#[test]
fn every_truncation_is_an_error_naming_what_is_missing() {
    let b = good();
    for cut in (0..b.len()).step_by(37) {
        let msg = match read_c3d_bytes(&b[..cut]) {
            Ok(_) => continue, // cut inside the final padding
            Err(e) => e.to_string(),
        };
        assert!(msg.contains("truncated") || msg.contains("past the end"), "cut {cut}: {msg}");
    }
    assert!(err_of(&b[..100]).contains("the header block"));
    let data_start = (u16::from_le_bytes([b[16], b[17]]) as usize - 1) * 512;
    let msg = err_of(&b[..data_start + 100]);
    assert!(msg.contains("data section") && msg.contains("only 0 whole frames"), "{msg}");
}

#[test]
fn wrong_parameter_block_pointer() {
    let mut b = good();
    b[0] = 0;
    assert!(err_of(&b).contains("parameter block pointer at byte 0 is 0"));
    b[0] = 200;
    assert!(err_of(&b).contains("past the end of the file"));
    // Pointing at the data block: the processor byte is then garbage.
    let mut b = good();
    b[0] = b[16];
    let msg = err_of(&b);
    assert!(msg.contains("processor type") || msg.contains("parameter"), "{msg}");
}

#[test]
fn unknown_processor_type() {
    let mut b = good();
    b[512 + 3] = 99;
    let msg = err_of(&b);
    assert!(msg.contains("processor type at byte 515 is 99"), "{msg}");
}

#[test]
fn absurd_frame_counts() {
    let mut b = good();
    b[8..10].copy_from_slice(&60000u16.to_le_bytes());
    let msg = err_of(&b);
    assert!(msg.contains("60000 frames") && msg.contains("only 10 whole frames"), "{msg}");
    // Huge analog count per frame.
    let mut b = good();
    b[4..6].copy_from_slice(&65530u16.to_le_bytes());
    b[18..20].copy_from_slice(&10u16.to_le_bytes());
    assert!(err_of(&b).contains("analog samples per frame") || err_of(&b).contains("truncated"));
    // Samples per frame 0 with analog values.
    let mut b = good();
    b[18..20].copy_from_slice(&0u16.to_le_bytes());
    assert!(err_of(&b).contains("must be at least 1"));
}

#[test]
fn data_block_pointer_inside_the_parameters() {
    let mut b = good();
    b[16..18].copy_from_slice(&1u16.to_le_bytes());
    assert!(err_of(&b).contains("data block pointer"));
    b[16..18].copy_from_slice(&0u16.to_le_bytes());
    assert!(err_of(&b).contains("data block pointer at byte 16 is 0"));
}

#[test]
fn nan_rate_and_scale_are_rejected() {
    // POINT:RATE NaN and the header rate NaN.
    let mut b = good();
    let r = record_offset(&b, "RATE");
    let data = r + 2 + 4 + 2 + 2; // name_len, gid, name, next, type, ndims(0)
    b[data..data + 4].copy_from_slice(&f32::NAN.to_le_bytes());
    b[20..24].copy_from_slice(&f32::NAN.to_le_bytes());
    let msg = err_of(&b);
    assert!(msg.contains("frame rate") && msg.contains("NaN"), "{msg}");
    // ANALOG:GEN_SCALE NaN.
    let mut b = good();
    let g = record_offset(&b, "GEN_SCALE");
    let data = g + 2 + 9 + 2 + 2;
    b[data..data + 4].copy_from_slice(&f32::NAN.to_le_bytes());
    let msg = err_of(&b);
    assert!(msg.contains("ANALOG:GEN_SCALE") && msg.contains("not a finite number"), "{msg}");
}

#[test]
fn nan_analog_sample_is_rejected_with_its_frame() {
    let mut b = good();
    let data_start = (u16::from_le_bytes([b[16], b[17]]) as usize - 1) * 512;
    let frame_bytes = (3 * 4 + 70) * 4;
    let at = data_start + 4 * frame_bytes + 3 * 16 + 8; // frame 5, analog value 3
    b[at..at + 4].copy_from_slice(&f32::NAN.to_le_bytes());
    let msg = err_of(&b);
    assert!(msg.contains("analog channel 3 at frame 5") && msg.contains("NaN"), "{msg}");
}

#[test]
fn nan_marker_coordinates_become_gaps_with_a_warning() {
    let mut b = good();
    let data_start = (u16::from_le_bytes([b[16], b[17]]) as usize - 1) * 512;
    b[data_start..data_start + 4].copy_from_slice(&f32::NAN.to_le_bytes());
    let f = read_c3d_bytes(&b).unwrap();
    assert!(f.trial.markers.get(0, 0)[0].is_nan());
    assert!(f.trial.markers.residuals[0] < 0.0);
    assert!(f.warnings.iter().any(|w| w.contains("NaN")));
}

#[test]
fn bad_parameter_records() {
    // Unknown data type.
    let mut b = good();
    let r = record_offset(&b, "USED");
    b[r + 2 + 4 + 2] = 7;
    let msg = err_of(&b);
    assert!(msg.contains("bad C3D parameter USED") && msg.contains("data type 7"), "{msg}");
    // Absurd dimensions: 3 dims of 255 (16 MB of chars) in a small file.
    let mut b = good();
    let r = record_offset(&b, "LABELS");
    let t = r + 2 + 6 + 2;
    b[t] = (-1i8) as u8;
    b[t + 1] = 3;
    b[t + 2..t + 5].copy_from_slice(&[255, 255, 255]);
    let msg = err_of(&b);
    assert!(msg.contains("LABELS") && msg.contains("truncated parameter section"), "{msg}");
    // Offset to the next record past the parameter section: repaired from the record's own
    // size (as the c3d.org SGI samples need), with a warning.
    let mut b = good();
    let r = record_offset(&b, "POINT");
    b[r + 2 + 5..r + 2 + 5 + 2].copy_from_slice(&32000u16.to_le_bytes());
    let f = read_c3d_bytes(&b).unwrap();
    assert!(f.warnings.iter().any(|w| w.contains("continued right after")), "{:?}", f.warnings);
    assert_eq!(f.trial.markers.labels, ["A", "B", "C"]);
}

#[test]
fn plate_channel_out_of_range_is_skipped_with_a_warning() {
    let mut t = sample_trial();
    t.force_plates[0].channels = vec![0, 1, 2, 3, 4, 40];
    let b = write_c3d_bytes(&t, None).unwrap();
    let f = read_c3d_bytes(&b).unwrap();
    assert!(f.trial.force_plates.is_empty());
    assert!(f.warnings.iter().any(|w| w.contains("analog channel 41")));
}

#[test]
fn errors_carry_the_file_name() {
    let dir = std::env::temp_dir().join(format!("exodyn-c3d-corrupt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("cut.c3d");
    std::fs::write(&p, &good()[..700]).unwrap();
    let e = exodyn_mocap::c3d::read_c3d(&p).unwrap_err();
    assert!(matches!(e, C3dError::InFile { .. }));
    assert!(e.to_string().contains("cut.c3d"));
    std::fs::remove_dir_all(&dir).unwrap();
}
