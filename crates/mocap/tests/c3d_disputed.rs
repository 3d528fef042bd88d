//! Files on which independent readers disagree: which reading is right, decided from the bytes.

use exodyn_mocap::c3d::read_c3d;
use std::path::PathBuf;

fn fixture(name: &str) -> serde_json::Value {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/c3d_reference").join(name);
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// Largest jump of any marker between consecutive frames where both are valid (file units).
fn max_jump(t: &exodyn_mocap::Trial) -> f64 {
    let m = &t.markers;
    let mut worst = 0.0f64;
    for f in 1..m.n_frames {
        for k in 0..m.n_markers() {
            let (a, b) = (m.get(f - 1, k), m.get(f, k));
            if a[0].is_finite() && b[0].is_finite() {
                let d =
                    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
                worst = worst.max(d);
            }
        }
    }
    worst
}

/// kyowadengyo.c3d: the header says 11 points per frame, POINT:USED says 12. ezc3d uses 12 and
/// reads 145 frames; the c3d package refuses the file. The bytes decide for the header:
/// 152 frames (33–184) × (11·4 + 24 analog) words × 2 bytes = 20 672 bytes, which ends in
/// the file's last 512-byte block (data start 10 240 + 20 672 → 31 232 = file length after
/// padding), while 12 points would need 21 888 bytes, more than the 20 992 the file holds.
/// Read with 11 points the trajectories are smooth; read with ezc3d's 12-point stride the
/// samples drift by 8 bytes per frame and the largest frame-to-frame jump is over 5× larger.
#[test]
fn kyowadengyo_has_11_points_and_152_frames() {
    let Some(path) = exodyn_testdata::require("c3d-org-samples/sample_27/kyowadengyo.c3d") else {
        return;
    };
    let len = std::fs::metadata(&path).unwrap().len() as usize;
    let f = read_c3d(&path).unwrap();
    let t = &f.trial;
    assert_eq!(t.markers.n_markers(), 11);
    assert_eq!(t.markers.n_frames, 152);
    assert_eq!(t.first_frame, 33);
    let data_start = (usize::from(f.header.data_block) - 1) * 512;
    assert_eq!(data_start, 10240);
    let eleven = 152 * (11 * 4 + 24) * 2;
    let twelve = 152 * (12 * 4 + 24) * 2;
    assert_eq!((data_start + eleven).div_ceil(512) * 512, len);
    assert!(data_start + twelve > len);
    assert!(f.warnings.iter().any(|w| w.contains("POINT:USED is 12")));
    // The same bytes read with ezc3d's layout (12 points, 145 frames: header patched).
    let mut bytes = std::fs::read(&path).unwrap();
    bytes[2] = 12;
    bytes[8..10].copy_from_slice(&(33u16 + 145 - 1).to_le_bytes());
    let wrong = exodyn_mocap::c3d::read_c3d_bytes(&bytes).unwrap();
    let (jump, wrong_jump) = (max_jump(t), max_jump(&wrong.trial));
    assert!(jump * 5.0 < wrong_jump, "largest jump {jump} mm (11 points), {wrong_jump} mm (12)");
    // ezc3d agrees on the first frame (same stride until the 12th point) ...
    let r = fixture("c3d-org-samples__sample_27__kyowadengyo.c3d.json");
    assert_eq!(r["frames"], 145);
    for m in 0..11 {
        for (i, v) in t.markers.get(0, m).iter().enumerate() {
            let e = r["markers"][0][m][i].as_f64().unwrap();
            assert!((v - e).abs() < 1e-3 * e.abs().max(1.0), "marker {m}: {v} vs {e}");
        }
    }
    // ... and not on its middle frame, where its stride has drifted.
    let mid = r["marker_frames"][1].as_u64().unwrap() as usize;
    let p = t.markers.get(mid, 0);
    let e = r["markers"][1][0][0].as_f64().unwrap();
    assert!((p[0] - e).abs() > 1.0, "ezc3d frame {mid} unexpectedly equal");
}

/// type1.C3D: the header stores 6 analog values per frame (1 sample × 6 channels of the type-1
/// plate) but the file has no ANALOG:RATE. ezc3d then takes 0 analog channels and steps
/// through the data in 448-byte frames instead of 472, so its frames drift by 24 bytes each
/// and its last frames are garbage (largest frame-to-frame jump
/// over 5× that of the right layout). The layout with the analogs
/// fits the file exactly (3 584 + 296 × 472 = 143 296 ≤ 143 360 bytes, the rest padding),
/// markers move smoothly, and the c3d package reads the same values as exodyn (compared in
/// c3d_reference.rs). exodyn warns that ANALOG:RATE is missing and assumes the point rate.
#[test]
fn type1_keeps_its_six_analog_values_per_frame() {
    let Some(path) = exodyn_testdata::require("c3d-org-samples/sample_28/type1.C3D") else {
        return;
    };
    let len = std::fs::metadata(&path).unwrap().len() as usize;
    let f = read_c3d(&path).unwrap();
    let t = &f.trial;
    let a = t.analogs.as_ref().unwrap();
    assert_eq!(a.labels.len(), 6);
    assert_eq!(a.rate_hz, 100.0);
    assert!(f.warnings.iter().any(|w| w.contains("ANALOG:RATE missing")));
    let data_start = (usize::from(f.header.data_block) - 1) * 512;
    assert!(data_start + 296 * (28 * 4 + 6) * 4 <= len);
    assert!(len - (data_start + 296 * (28 * 4 + 6) * 4) < 512);
    // The same bytes read with ezc3d's layout (no analog values: header patched).
    let mut bytes = std::fs::read(&path).unwrap();
    bytes[4..6].copy_from_slice(&0u16.to_le_bytes());
    let wrong = exodyn_mocap::c3d::read_c3d_bytes(&bytes).unwrap();
    let (jump, wrong_jump) = (max_jump(t), max_jump(&wrong.trial));
    assert!(
        jump * 5.0 < wrong_jump,
        "largest jump {jump} mm (with analogs), {wrong_jump} mm (without)"
    );
    let r = fixture("c3d-org-samples__sample_28__type1.C3D.json");
    // ezc3d's last frame is far from the smooth trajectories exodyn and the c3d package read.
    let last = r["markers"][2].as_array().unwrap();
    let worst = last
        .iter()
        .enumerate()
        .filter_map(|(m, p)| {
            let ours = t.markers.get(295, m);
            let e: Vec<f64> =
                p.as_array()?.iter().map(|v| v.as_f64().unwrap_or(f64::NAN)).collect();
            ours[0].is_finite().then(|| (0..3).map(|i| (ours[i] - e[i]).abs()).fold(0.0, f64::max))
        })
        .fold(0.0f64, |a, b| if b.is_nan() { a } else { a.max(b) });
    assert!(worst > 50.0, "ezc3d's last frame within {worst} mm of ours");
    // The single type-1 plate: its vertical-force channel is finite everywhere.
    assert_eq!(t.force_plates[0].plate_type, 1);
    let fz = t.force_plates[0].channels[2];
    assert!((0..a.n_samples).all(|s| a.values[s * 6 + fz].is_finite()));
}

/// Analysis.c3d (DEC, reals): every analog sample is the VAX real 32 768 (bytes 00 48 00 00)
/// with ANALOG:OFFSET −32 768, SCALE 1, GEN_SCALE 1. The C3D formula
/// (raw − offset) · scale · gen_scale gives 65 536, as the c3d package reads; ezc3d reports 0,
/// i.e. raw + offset. exodyn follows the specification.
#[test]
fn analysis_c3d_analog_offset() {
    let Some(path) = exodyn_testdata::require("btkdata/Input/C3DSamples/others/Analysis.c3d")
    else {
        return;
    };
    let bytes = std::fs::read(&path).unwrap();
    let f = read_c3d(&path).unwrap();
    let a = f.trial.analogs.as_ref().unwrap();
    let start = (usize::from(f.header.data_block) - 1) * 512 + 24 * 16;
    assert_eq!(&bytes[start..start + 4], &[0x00, 0x48, 0x00, 0x00]);
    assert_eq!(f.parameters.get("ANALOG", "OFFSET").unwrap().ints()[0], -32768);
    assert!(a.values.iter().all(|&v| v == 65536.0));
    let r = fixture("btkdata__Input__C3DSamples__others__Analysis.c3d.json");
    assert_eq!(r["analogs"][0][0].as_f64(), Some(0.0));
    assert_eq!(r["c3dpkg"]["analogs"][0][0].as_f64(), Some(65536.0));
}
