//! CLI tests of `exodyn exo` (built binary) on OpenSim's gait2354 trial: all phases, outputs in
//! OpenSim names, validation figures in the summary, and bad input exiting 1 with the file and
//! column named.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn exodyn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_exodyn")).args(args).output().expect("runs the binary")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("exodyn-exo-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

const EVENTS: &str =
    "time,side,event\n0.633,r,heel_strike\n0.79,l,toe_off\n1.25,l,heel_strike\n1.41,r,toe_off\n";

#[test]
fn gait2354_with_plates_writes_every_output() {
    let Some(dir) = exodyn_testdata::require("opensim-gait2354") else { return };
    let out = tmp("plates");
    let ik = dir.join("OutputReference/subject01_walk1_ik.mot");
    let grf = dir.join("subject01_walk1_grf.mot");
    let id = dir.join("OutputReference/ResultsInverseDynamics/inverse_dynamics.sto");
    let o = exodyn(&[
        "exo",
        "--coordinates",
        s(&ik),
        "--grf",
        s(&grf),
        "--mass",
        "72.6",
        "--height",
        "1.8034",
        "--opensim-kinematics",
        "--monte-carlo",
        "5000",
        "--seed",
        "3",
        "--reference",
        s(&id),
        "-o",
        s(&out.join("r")),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let r = out.join("r");
    let sto = std::fs::read_to_string(r.join("torques.sto")).unwrap();
    let header = sto.lines().find(|l| l.starts_with("time")).unwrap();
    for s in ["r", "l"] {
        for j in ["hip_flexion", "knee_angle", "ankle_angle"] {
            assert!(header.contains(&format!("{j}_{s}_moment")), "{header}");
        }
    }
    let phases = std::fs::read_to_string(r.join("phases.csv")).unwrap();
    for p in [
        "single_support_r",
        "single_support_l",
        "double_support",
        "terminal_stance_r",
        "terminal_stance_l",
    ] {
        assert!(phases.contains(p), "phase {p} missing");
    }
    let cf = std::fs::read_to_string(r.join("correction_factors.csv")).unwrap();
    assert!(cf.starts_with("joint,fraction,peak_ratio,envelope_factor\n"));
    assert_eq!(cf.lines().count(), 1 + 6 * 3);
    for j in ["hip_flexion_r", "knee_angle_l"] {
        let a = std::fs::read_to_string(r.join(format!("anfis_{j}.csv"))).unwrap();
        assert!(a.starts_with(&format!("{j}_angle,{j}_velocity,{j}_acceleration,{j}_moment\n")));
        let b = std::fs::read_to_string(r.join(format!("anfis_{j}_upper.csv"))).unwrap();
        assert_eq!(b.lines().count(), 1 + 1272);
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(r.join("summary.json")).unwrap()).unwrap();
    let st = &summary["validation"]["measured_grf_id"]["single_support_stance_leg"];
    for j in ["hip", "knee", "ankle"] {
        assert!(st[j].as_f64().unwrap() < 0.5, "{st}");
    }
    for c in summary["monte_carlo"]["check"].as_array().unwrap() {
        let x = c["mc_over_first_order"].as_f64().unwrap();
        assert!((x - 1.0).abs() < 0.05, "{c}");
    }
}

#[test]
fn bad_input_exits_1_naming_the_file_and_column() {
    let Some(dir) = exodyn_testdata::require("opensim-gait2354") else { return };
    let out = tmp("bad");
    let ik = dir.join("OutputReference/subject01_walk1_ik.mot");
    // a coordinates file without knee_angle_l
    let text_ik = std::fs::read_to_string(&ik).unwrap().replace("knee_angle_l", "knee_l_renamed");
    let bad_ik = out.join("no_knee.mot");
    std::fs::write(&bad_ik, text_ik).unwrap();
    let ev = out.join("events.csv");
    std::fs::write(&ev, EVENTS).unwrap();
    let o = exodyn(&[
        "exo",
        "--coordinates",
        s(&bad_ik),
        "--events",
        s(&ev),
        "--weighting",
        "least-norm",
        "--mass",
        "72.6",
        "--height",
        "1.8",
        "-o",
        s(&out.join("a")),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("no_knee.mot") && text(&o).contains("knee_angle_l"), "{}", text(&o));
    // a driven torso without lumbar_extension in the file
    let text_ik = std::fs::read_to_string(&ik).unwrap().replace("lumbar_extension", "lumbar_x");
    let no_lumbar = out.join("no_lumbar.mot");
    std::fs::write(&no_lumbar, text_ik).unwrap();
    let o = exodyn(&[
        "exo",
        "--coordinates",
        s(&no_lumbar),
        "--events",
        s(&ev),
        "--weighting",
        "least-norm",
        "--driven-torso",
        "--mass",
        "72.6",
        "--height",
        "1.8",
        "-o",
        s(&out.join("t")),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(
        text(&o).contains("no_lumbar.mot") && text(&o).contains("lumbar_extension"),
        "{}",
        text(&o)
    );
    // events that leave single support empty
    let ev2 = out.join("both_down.csv");
    std::fs::write(&ev2, "time,side,event\n0.3,r,heel_strike\n0.3,l,heel_strike\n").unwrap();
    let o = exodyn(&[
        "exo",
        "--coordinates",
        s(&ik),
        "--events",
        s(&ev2),
        "--weighting",
        "least-norm",
        "--mass",
        "72.6",
        "--height",
        "1.8",
        "-o",
        s(&out.join("b")),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(
        text(&o).contains("both_down.csv") && text(&o).contains("single support"),
        "{}",
        text(&o)
    );
    // an indeterminate phase without a weighting (events, no plates)
    let o = exodyn(&[
        "exo",
        "--coordinates",
        s(&ik),
        "--events",
        s(&ev),
        "--mass",
        "72.6",
        "--height",
        "1.8",
        "-o",
        s(&out.join("c")),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let t = text(&o);
    assert!(
        t.contains("subject01_walk1_ik.mot")
            && t.contains("events.csv")
            && t.contains("indeterminate")
            && t.contains("double_support"),
        "{t}"
    );
    // with least norm it runs through all phases
    let o = exodyn(&[
        "exo",
        "--coordinates",
        s(&ik),
        "--events",
        s(&ev),
        "--weighting",
        "least-norm",
        "--mass",
        "72.6",
        "--height",
        "1.8",
        "-o",
        s(&out.join("d")),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    // a bad events row names the line and column
    let ev3 = out.join("bad_side.csv");
    std::fs::write(&ev3, "time,side,event\n0.6,x,heel_strike\n").unwrap();
    let o = exodyn(&[
        "exo",
        "--coordinates",
        s(&ik),
        "--events",
        s(&ev3),
        "--mass",
        "72.6",
        "--height",
        "1.8",
        "-o",
        s(&out.join("e")),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).contains("bad_side.csv:2") && text(&o).contains("side"), "{}", text(&o));
    // usage: neither plates nor events
    let o = exodyn(&[
        "exo",
        "--coordinates",
        s(&ik),
        "--mass",
        "72.6",
        "--height",
        "1.8",
        "-o",
        s(&out.join("f")),
    ]);
    assert_eq!(o.status.code(), Some(2));
}
