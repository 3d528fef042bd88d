//! `exodyn analyze` end to end on real trials, and what it does when parts are missing.

use std::process::Command;

fn exodyn() -> Command {
    Command::new(env!("CARGO_BIN_EXE_exodyn"))
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("exodyn-analyze-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn summary(dir: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

/// Motion Analysis Walk1.c3d (Helen Hayes markers, two plates): kinematics and kinetics, with
/// the signs and sizes of normal gait (Winter 2009; Schwartz et al. 2008): a plantarflexor
/// ankle moment in stance of 1–2.5 N·m/kg, ankle power generation at push-off of 2–5 W/kg,
/// knee flexion in swing of 55–75°.
#[test]
fn analyze_c3d_with_plates() {
    let Some(trial) =
        exodyn_testdata::require("c3d-org-samples/sample_00/Motion Analysis Corporation/Walk1.c3d")
    else {
        return;
    };
    let out = tmp("walk1");
    let r = exodyn()
        .arg("analyze")
        .arg(&trial)
        .args(["--mass", "70", "--height", "1.75", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(0), "{}", String::from_utf8_lossy(&r.stderr));
    for f in [
        "gait.json",
        "kinematics.sto",
        "moments.sto",
        "powers.sto",
        "cycles.csv",
        "cycles.csv.json",
        "summary.json",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let s = summary(&out);
    assert_eq!(s["kinetics"], true);
    let curve = |var: &str| {
        s["curves"].as_array().unwrap().iter().find(|c| c["variable"] == var).cloned().unwrap()
    };
    let ankle = curve("ankle_dorsiflexion_l_moment");
    let m = ankle["min_of_mean"].as_f64().unwrap();
    assert!((-2.5..-1.0).contains(&m), "ankle moment {m}");
    let p = curve("ankle_l_power")["max_of_mean"].as_f64().unwrap();
    assert!((2.0..5.0).contains(&p), "ankle power {p}");
    let k = curve("knee_flexion_l")["max_of_mean"].as_f64().unwrap();
    assert!((55.0..75.0).contains(&k), "knee flexion {k}");
    // Rerun without --force: refused, nothing replaced.
    let r = exodyn()
        .arg("analyze")
        .arg(&trial)
        .args(["--mass", "70", "--height", "1.75", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(1));
}

/// A trial without plates and without lateral knee/ankle markers (OpenSim example TRC): events
/// and spatio-temporal parameters, clear notes, no kinematics or kinetics, exit 0.
#[test]
fn analyze_without_plates_or_leg_markers_says_so() {
    let Some(trial) = exodyn_testdata::require("opensim-gait2354/subject01_walk1.trc") else {
        return;
    };
    let out = tmp("trc");
    let r = exodyn()
        .arg("analyze")
        .arg(&trial)
        .args(["--mass", "72.6", "--height", "1.80", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(0), "{}", String::from_utf8_lossy(&r.stderr));
    let stdout = String::from_utf8_lossy(&r.stdout);
    assert!(
        stdout.contains("no force plates")
            && stdout.contains("knee, ankle, heel or toe marker missing"),
        "{stdout}"
    );
    let s = summary(&out);
    assert_eq!(s["kinetics"], false);
    assert_eq!(s["kinematics"], false);
    assert!(!s["spatiotemporal"].as_array().unwrap().is_empty());
}

#[test]
fn analyze_usage_and_data_errors() {
    let Some(trial) = exodyn_testdata::require("c3d-org-samples/sample_02/pc_real.c3d") else {
        return;
    };
    let out = tmp("err");
    let r = exodyn()
        .arg("analyze")
        .arg(&trial)
        .args(["--mass", "-3", "--height", "1.7", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(2));
    let r = exodyn()
        .arg("analyze")
        .arg(&trial)
        .args(["--mass", "70", "--height", "1.7", "--model", "3d", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(2));
    // No heel markers under any known name: rejected with the labels tried.
    let r = exodyn()
        .arg("analyze")
        .arg(&trial)
        .args(["--mass", "70", "--height", "1.7", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&r.stderr).contains("--heel"));
}
