//! `exodyn inspect` and `exodyn grf` on shared C3D samples, through the built binary.

use std::process::Command;

fn exodyn() -> Command {
    Command::new(env!("CARGO_BIN_EXE_exodyn"))
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("exodyn-cli-c3d-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

#[test]
fn inspect_json_has_the_documented_keys() {
    let Some(p) = exodyn_testdata::require("c3d-org-samples/sample_01/Eb015pi.c3d") else { return };
    let out = exodyn().args(["inspect", "--json"]).arg(&p).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["frames"], 450);
    assert_eq!(v["rate_hz"], 50.0);
    assert_eq!(v["first_frame"], 1);
    assert_eq!(v["units"], "mm");
    assert_eq!(v["markers"].as_array().unwrap().len(), 26);
    assert_eq!(v["markers"][0], "RFT1");
    assert_eq!(v["analog_channels"].as_array().unwrap().len(), 16);
    assert_eq!(v["analog_rate_hz"], 200.0);
    let fp = v["force_plates"].as_array().unwrap();
    assert_eq!(fp.len(), 2);
    assert_eq!(fp[0]["type"], 2);
    assert_eq!(fp[0]["channels"], serde_json::json!([1, 2, 3, 4, 5, 6]));
    assert_eq!(fp[1]["channels"], serde_json::json!([9, 10, 11, 12, 13, 14]));
    assert_eq!(fp[0]["corners"].as_array().unwrap().len(), 4);
    assert_eq!(fp[0]["origin"].as_array().unwrap().len(), 3);
    // No EVENT group: the header's three events (c3d package: RIC, RHS, RTO).
    let ev = v["events"].as_array().unwrap();
    assert_eq!(
        ev.iter().map(|e| e["label"].as_str().unwrap()).collect::<Vec<_>>(),
        ["RIC", "RHS", "RTO"]
    );
    assert!((ev[0]["time_s"].as_f64().unwrap() - 2.72).abs() < 1e-6);
    // Gaps: frames with NaN coordinates (invalid points) per marker.
    assert_eq!(v["gaps"]["PV2"], 59);
    assert_eq!(v["gaps"]["RFT1"], 0);
    assert_eq!(v["processor"], "Intel");
}

#[test]
fn inspect_text_summary_and_events() {
    let Some(p) = exodyn_testdata::require("c3d-org-samples/sample_03/gait-pig.c3d") else {
        return;
    };
    let out = exodyn().arg("inspect").arg(&p).output().unwrap();
    assert!(out.status.success());
    let s = String::from_utf8(out.stdout).unwrap();
    assert!(s.contains("DEC processor, integer data"), "{s}");
    assert!(s.contains("frames: 142 from frame"), "{s}");
    assert!(s.contains("force plate 2: type 2"), "{s}");
    assert!(s.matches("event ").count() == 9, "{s}");
    let out = exodyn().args(["inspect", "--json", "--parameters"]).arg(&p).output().unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["events"].as_array().unwrap().len(), 9);
    assert!(v["parameters"]["POINT"]["LABELS"]["value"].is_array());
}

#[test]
fn inspect_rejects_a_truncated_file_with_exit_1() {
    let Some(p) = exodyn_testdata::require("c3d-org-samples/sample_02/pc_int.c3d") else { return };
    let bytes = std::fs::read(&p).unwrap();
    let cut = tmp("cut.c3d");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let out = exodyn().arg("inspect").arg(&cut).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("truncated") && err.contains("cut.c3d"), "{err}");
    // Another extension is a usage error.
    let other = tmp("notes.txt");
    std::fs::write(&other, "x").unwrap();
    let out = exodyn().arg("inspect").arg(&other).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}

/// The MOT columns, SI units and the reaction at the peak: vertical up, COP on the plate.
#[test]
fn grf_writes_opensim_external_loads() {
    let Some(p) = exodyn_testdata::require("c3d-org-samples/sample_10/TYPE-4.C3D") else { return };
    let out_path = tmp("type4_grf.mot");
    let _ = std::fs::remove_file(&out_path);
    let out = exodyn().arg("grf").arg(&p).arg("-o").arg(&out_path).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&out_path).unwrap();
    let (head, body) = text.split_once("endheader\n").unwrap();
    assert!(
        head.contains("inDegrees=no") && head.contains("units.force=N") && head.contains("sha256=")
    );
    let mut lines = body.lines();
    let cols: Vec<&str> = lines.next().unwrap().split('\t').collect();
    let expect = [
        "time",
        "plate1_force_vx",
        "plate1_force_vy",
        "plate1_force_vz",
        "plate1_force_px",
        "plate1_force_py",
        "plate1_force_pz",
        "plate1_torque_x",
        "plate1_torque_y",
        "plate1_torque_z",
    ];
    assert_eq!(cols, expect);
    let rows: Vec<Vec<f64>> =
        lines.map(|l| l.split('\t').map(|x| x.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 199 * 20);
    assert!((rows[1][0] - rows[0][0] - 1.0 / 1200.0).abs() < 1e-12);
    let peak = rows.iter().max_by(|a, b| a[3].abs().total_cmp(&b[3].abs())).unwrap();
    assert!(peak[3] > 300.0, "vertical reaction {}", peak[3]);
    // COP in metres, on the plate (corners from inspect, in mm).
    let inspect = exodyn().args(["inspect", "--json"]).arg(&p).output().unwrap();
    let v: serde_json::Value = serde_json::from_slice(&inspect.stdout).unwrap();
    let c = &v["force_plates"][0]["corners"];
    let xs: Vec<f64> = (0..4).map(|i| c[i][0].as_f64().unwrap() / 1000.0).collect();
    let ys: Vec<f64> = (0..4).map(|i| c[i][1].as_f64().unwrap() / 1000.0).collect();
    let inside = |x: f64, lo: &[f64]| {
        x >= lo.iter().cloned().fold(f64::INFINITY, f64::min) - 0.02
            && x <= lo.iter().cloned().fold(f64::NEG_INFINITY, f64::max) + 0.02
    };
    assert!(inside(peak[4], &xs) && inside(peak[5], &ys), "COP {:?}", &peak[4..7]);
    // Torque about the COP is along the plate normal: nearly vertical (plate tilt < 3°).
    assert!(peak[7].hypot(peak[8]) <= 0.05 * peak[9].abs() + 1e-9, "torque {:?}", &peak[7..10]);
    // No overwrite without --force (exit 1), and a bad threshold is a usage error (exit 2).
    let again = exodyn().arg("grf").arg(&p).arg("-o").arg(&out_path).output().unwrap();
    assert_eq!(again.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&again.stderr).contains("--force"));
    let bad = exodyn()
        .arg("grf")
        .arg(&p)
        .arg("-o")
        .arg(&out_path)
        .args(["--threshold=-5", "--force"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn grf_on_a_file_without_plates_is_rejected() {
    let Some(p) = exodyn_testdata::require("btkdata/Input/C3DSamples/PiG/PiG_Calibration3_FF.c3d")
    else {
        return;
    };
    let out = exodyn().arg("grf").arg(&p).arg("-o").arg(tmp("none.mot")).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no force plates"));
}
