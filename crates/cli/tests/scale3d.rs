//! `exodyn analyze --model lower_body_3d` scales the preset to the subject: from a static
//! calibration trial with `--static`, otherwise from the walking trial; the scaled lengths and
//! masses are in the summary's provenance; a static trial lacking a marker the scaling needs
//! is rejected (exit 1) with the marker named; `--static` without the 3-D model is a usage
//! error (exit 2).

use std::process::Command;

fn exodyn() -> Command {
    Command::new(env!("CARGO_BIN_EXE_exodyn"))
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("exodyn-scale3d-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn summary(dir: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

fn setting<'a>(s: &'a serde_json::Value, name: &str) -> Option<&'a str> {
    s["provenance"]["settings"]
        .as_array()?
        .iter()
        .find(|kv| kv[0] == name)
        .and_then(|kv| kv[1].as_str())
}

/// Mean of the `marker_error_RMS` column of `ik_errors.sto` [m].
fn mean_ik_rms(dir: &std::path::Path) -> f64 {
    let text = std::fs::read_to_string(dir.join("ik_errors.sto")).unwrap();
    let mut lines = text.lines().skip_while(|l| !l.starts_with("endheader")).skip(1);
    let header: Vec<&str> = lines.next().unwrap().split('\t').collect();
    let col = header.iter().position(|h| *h == "marker_error_RMS").unwrap();
    let v: Vec<f64> = lines
        .filter_map(|l| l.split('\t').nth(col).and_then(|v| v.trim().parse().ok()))
        .filter(|v: &f64| v.is_finite())
        .collect();
    v.iter().sum::<f64>() / v.len() as f64
}

/// BTK's Plug-in Gait walk scaled from its own static calibration trial (knee and ankle widths
/// from its PROCESSING group): the IK fits within 13 mm RMS on average (measured 9.5 mm; the
/// unscaled preset: 60 mm, tests/preset_scaling_pig.rs), and the summary records the lengths,
/// the masses and the widths used.
#[test]
fn static_trial_scales_the_preset() {
    let (Some(motion), Some(stat)) = (
        exodyn_testdata::require("btkdata/Input/C3DSamples/PiG/PiG_Motion3_FF.c3d"),
        exodyn_testdata::require("btkdata/Input/C3DSamples/PiG/PiG_Calibration3_FF.c3d"),
    ) else {
        return;
    };
    let out = tmp("pig-static");
    let r = exodyn()
        .arg("analyze")
        .arg(&motion)
        .args(["--model", "lower_body_3d", "--mass", "74", "--height", "1.76", "--static"])
        .arg(&stat)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&r.stdout);
    assert_eq!(r.status.code(), Some(0), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(stdout.contains("scaled to the subject from the static trial"), "{stdout}");
    let s = summary(&out);
    let lengths = setting(&s, "scaled_segment_lengths_mm").unwrap();
    let masses = setting(&s, "scaled_segment_masses_kg").unwrap();
    assert!(lengths.contains("thigh left") && masses.contains("thigh_r"), "{lengths} {masses}");
    assert!(lengths.contains("knee offset left 58.0"), "(102 + 14) / 2 mm: {lengths}");
    let notes = s["messages"].to_string();
    assert!(notes.contains("knee width 102.0 mm (C3D PROCESSING)"), "{notes}");
    // The masses add up to the body mass.
    let total: f64 =
        masses.split(", ").map(|kv| kv.rsplit(' ').next().unwrap().parse::<f64>().unwrap()).sum();
    assert!((total - 74.0).abs() < 0.01, "{total}");
    let inputs = s["provenance"]["inputs"].to_string();
    assert!(inputs.contains("PiG_Calibration3_FF"), "{inputs}");
    let rms = mean_ik_rms(&out);
    eprintln!("PiG_Motion3_FF with --static: mean IK marker RMS {:.1} mm", 1e3 * rms);
    assert!(rms < 0.013, "{rms}");
}

/// A static trial without RKNE: exit 1 and the message names RKNE and the static trial.
#[test]
fn a_static_trial_missing_a_marker_is_rejected() {
    let d = tmp("demo");
    let r = exodyn().args(["demo", "-o"]).arg(&d).output().unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let walk = d.join("synthetic_walk.trc");
    let text = std::fs::read_to_string(&walk).unwrap();
    let stat = d.join("static_without_rkne.trc");
    std::fs::write(&stat, text.replacen("\tRKNE\t", "\tRXXX\t", 1)).unwrap();
    let analyze_with_static = |stat: &std::path::Path, out: &std::path::Path| {
        exodyn()
            .arg("analyze")
            .arg(&walk)
            .arg("--grf")
            .arg(d.join("synthetic_walk_grf.mot"))
            .args(["--model", "lower_body_3d", "--mass", "70", "--height", "1.75", "--static"])
            .arg(stat)
            .arg("-o")
            .arg(out)
            .output()
            .unwrap()
    };
    let r = analyze_with_static(&stat, &tmp("missing"));
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(1), "{err}");
    assert!(err.contains("RKNE") && err.contains("static"), "{err}");

    // The same trial as its own static one is accepted.
    let out = tmp("self-static");
    let r = analyze_with_static(&walk, &out);
    assert_eq!(r.status.code(), Some(0), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(mean_ik_rms(&out) < 1e-4);
    // The subject's model is written and reads back as a model file with the body mass.
    let model = out.join("lower_body_3d_scaled.toml");
    let text = std::fs::read_to_string(&model).unwrap();
    assert!(text.starts_with("# ") && text.contains("thigh_r"), "{}", &text[..200.min(text.len())]);
    let file = exodyn_model::format::load(&model).unwrap();
    let total: f64 = file.spec.segments.iter().map(|s| s.mass).sum();
    assert!((total - 70.0).abs() < 1e-6, "{total}");
}

/// `--static` with the sagittal model: usage error.
#[test]
fn static_needs_the_3d_model() {
    let r = exodyn()
        .args(["analyze", "x.c3d", "--mass", "70", "--height", "1.75", "--static", "s.c3d", "-o"])
        .arg(tmp("usage"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{err}");
    assert!(err.contains("--static"), "{err}");
}
