//! `exodyn ik` on a Plug-in-Gait trial, and its refusals.

use std::process::Command;

fn exodyn() -> Command {
    Command::new(env!("CARGO_BIN_EXE_exodyn"))
}

#[test]
fn ik_on_a_plug_in_gait_trial() {
    let Some(trial) = exodyn_testdata::require(
        "c3d-org-samples/sample_00/Vicon Motion Systems/pyCGM2 lower limb CGM24 Walking01.c3d",
    ) else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("exodyn-ik-cli-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("ik.mot");
    let r = exodyn().arg("ik").arg(&trial).arg("--z-up").arg("-o").arg(&out).output().unwrap();
    assert_eq!(r.status.code(), Some(0), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(String::from_utf8_lossy(&r.stdout).contains("493 of 493 frames solved"));
    let text = std::fs::read_to_string(&out).unwrap();
    let body = text.split("endheader").nth(1).unwrap();
    let mut lines = body.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<&str> = lines.next().unwrap().split('\t').collect();
    let rms_col = header.iter().position(|h| *h == "marker_rms_m").unwrap();
    let rms: Vec<f64> =
        lines.map(|l| l.split('\t').nth(rms_col).unwrap().parse().unwrap()).collect();
    assert_eq!(rms.len(), 493);
    // The unscaled generic preset fits this subject to a few centimetres.
    assert!(rms.iter().all(|r| *r < 0.05), "max rms {}", rms.iter().fold(0.0f64, |m, r| m.max(*r)));
    let r = exodyn()
        .arg("ik")
        .arg(&trial)
        .args(["--model", "gait2354", "-o"])
        .arg(dir.join("x.mot"))
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(2));
}

#[test]
fn ik_refuses_a_trial_without_the_model_markers() {
    let Some(trial) = exodyn_testdata::require("opensim-gait2354/subject01_walk1.trc") else {
        return;
    };
    let out = std::env::temp_dir().join(format!("exodyn-ik-cli-{}-none.mot", std::process::id()));
    let r = exodyn().arg("ik").arg(&trial).arg("-o").arg(&out).output().unwrap();
    assert_eq!(r.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&r.stderr).contains("missing"));
}
