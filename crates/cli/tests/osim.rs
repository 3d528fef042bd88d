//! `exodyn id` and `exodyn model show` on the OpenSim examples of the shared data.

use std::process::Command;

fn exodyn() -> Command {
    Command::new(env!("CARGO_BIN_EXE_exodyn"))
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("exodyn-osim-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

#[test]
fn id_opensim_compat_reproduces_gait2354_and_refuses_to_overwrite() {
    let Some(d) = exodyn_testdata::require("opensim-gait2354") else { return };
    let out = tmp("id.sto");
    let _ = std::fs::remove_file(&out);
    let args = |o: &std::path::Path| {
        let mut c = exodyn();
        c.arg("id")
            .arg("--model")
            .arg(d.join("OutputReference/subject01_simbody.osim"))
            .arg("--coordinates")
            .arg(d.join("OutputReference/subject01_walk1_ik.mot"))
            .arg("--external-loads")
            .arg(d.join("subject01_walk1_grf.xml"))
            .args(["--lowpass-hz", "6", "--start", "0.4", "--end", "1.6", "--opensim-compat", "-o"])
            .arg(o);
        c
    };
    let r = args(&out).output().unwrap();
    assert_eq!(r.status.code(), Some(0), "{}", String::from_utf8_lossy(&r.stderr));
    let stdout = String::from_utf8_lossy(&r.stdout);
    assert!(stdout.contains("73 frames") && stdout.contains("54 Thelen2003Muscle"), "{stdout}");
    let ours = exodyn_mocap::read_sto(&out).unwrap();
    let theirs = exodyn_mocap::read_sto(
        &d.join("OutputReference/ResultsInverseDynamics/inverse_dynamics.sto"),
    )
    .unwrap();
    assert_eq!(ours.columns, theirs.columns);
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.contains("exodyn_version=")
            && text.contains("sha256=")
            && text.contains("units.moment=N m")
    );
    let worst = ours.data.iter().zip(&theirs.data).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(worst < 0.01, "max |diff| {worst}");
    // an existing output is not overwritten without --force
    let again = args(&out).output().unwrap();
    assert_eq!(again.status.code(), Some(1));
    assert!(args(&out).arg("--force").output().unwrap().status.success());
}

#[test]
fn id_rejects_bad_input_and_usage() {
    let Some(d) = exodyn_testdata::require("opensim-gait2354") else { return };
    let model = d.join("OutputReference/subject01_simbody.osim");
    let ik = d.join("OutputReference/subject01_walk1_ik.mot");
    // usage: a negative cut-off
    let r = exodyn()
        .args(["id", "--lowpass-hz", "-1", "-o"])
        .arg(tmp("x.sto"))
        .arg("--model")
        .arg(&model)
        .arg("--coordinates")
        .arg(&ik)
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(2), "{}", String::from_utf8_lossy(&r.stderr));
    // data: a malformed model names the element and line
    let bad = tmp("bad.osim");
    let text = std::fs::read_to_string(&model)
        .unwrap()
        .replacen("<CustomJoint name=\"knee_r\">", "<HingeJoint name=\"knee_r\">", 1)
        .replacen(
            "</CustomJoint>\n\t\t\t\t<CustomJoint name=\"ankle_r\">",
            "</HingeJoint>\n\t\t\t\t<CustomJoint name=\"ankle_r\">",
            1,
        );
    std::fs::write(&bad, text).unwrap();
    let r = exodyn()
        .arg("id")
        .arg("--model")
        .arg(&bad)
        .arg("--coordinates")
        .arg(&ik)
        .arg("-o")
        .arg(tmp("y.sto"))
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(1));
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(err.contains("<HingeJoint name=\"knee_r\">") && err.contains("bad.osim:974"), "{err}");
    // model show lists what was read and skipped
    let r = exodyn().args(["model", "show"]).arg(&model).output().unwrap();
    assert!(r.status.success());
    let s = String::from_utf8_lossy(&r.stdout);
    assert!(s.contains("23 coordinates") && s.contains("skipped") && s.contains("72.6"), "{s}");
}
