//! `fk_compare` as a library call: markers made from the ARGO model's own forward kinematics
//! over the example swing (examples/argo/swing.sto), one moved 12 mm along x, give an RMSE of
//! 12 mm in x for that marker and 0 for the others; a 0.3 m shift of the whole trial in y is
//! removed by the per-frame pelvis alignment.

use exodyn_dynamics::{Workspace, fk_positions, frame_pose};
use exodyn_model::{FrameId, FrameKind};
use exodyn_pipeline::effort::read_states;
use exodyn_pipeline::fk_compare::{FkCompareOptions, fk_compare};

#[test]
fn a_known_marker_offset_is_recovered_and_the_pelvis_alignment_removes_a_shift() {
    let model = exodyn_model::samples::spec_by_name("argo").unwrap().compile().unwrap();
    let swing = std::path::PathBuf::from(format!(
        "{}/../../examples/argo/swing.sto",
        env!("CARGO_MANIFEST_DIR")
    ));
    let states = read_states(&swing, &model, false).unwrap();
    let markers: Vec<(String, usize)> = model
        .frames()
        .iter()
        .enumerate()
        .filter(|(_, f)| f.kind == FrameKind::Marker)
        .map(|(i, f)| (f.name.clone(), i))
        .collect();
    assert!(markers.iter().any(|m| m.0 == "C7"));
    let mut ws = Workspace::new(&model);
    let d = std::env::temp_dir().join(format!("exodyn-pipeline-fk-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let rate = 1.0 / (states.time[1] - states.time[0]);
    let write = |path: &std::path::Path, shift: [f64; 3], ws: &mut Workspace| {
        let mut t = format!(
            "PathFileType\t4\t(X/Y/Z)\tfk.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n{rate}\t{rate}\t{n}\t{m}\tmm\t{rate}\t1\t{n}\nFrame#\tTime",
            n = states.q.len(),
            m = markers.len()
        );
        for (n, _) in &markers {
            t.push_str(&format!("\t{n}\t\t"));
        }
        t.push_str("\n\t");
        for i in 0..markers.len() {
            t.push_str(&format!("\tX{0}\tY{0}\tZ{0}", i + 1));
        }
        t.push('\n');
        for (f, q) in states.q.iter().enumerate() {
            fk_positions(&model, ws, q).unwrap();
            t.push_str(&format!("{}\t{}", f + 1, f as f64 / rate));
            for (n, fi) in &markers {
                let p = frame_pose(&model, ws, FrameId(*fi)).unwrap().trans;
                let dx = if n == "C7" { 0.012 } else { 0.0 };
                let v = [p.x - dx + shift[0], p.y + shift[1], p.z + shift[2]];
                t.push_str(&format!("\t{}\t{}\t{}", 1e3 * v[0], 1e3 * v[1], 1e3 * v[2]));
            }
            t.push('\n');
        }
        std::fs::write(path, t).unwrap();
    };
    let opts = |trial: &std::path::Path, reference: Option<&str>| FkCompareOptions {
        model_label: "sample:argo".into(),
        trial: trial.to_path_buf(),
        states: swing.clone(),
        markers: None,
        reference: reference.map(String::from),
        filter_hz: None,
    };
    let trc = d.join("fk.trc");
    write(&trc, [0.0; 3], &mut ws);
    let (trial, _) = exodyn_pipeline::gait_step::read_any_trial(&trc).unwrap();
    let r = fk_compare(&model, &states, &trial, &opts(&trc, None)).unwrap();
    assert_eq!(r.unmatched, 0);
    assert_eq!(r.markers.len(), markers.len());
    for m in &r.markers {
        assert_eq!(m.frames, states.q.len());
        if m.name == "C7" {
            assert!((m.rmse[0] - 0.012).abs() < 1e-6 && (m.total - 0.012).abs() < 1e-6, "{m:?}");
        } else {
            assert!(m.total < 1e-6, "{m:?}");
        }
    }
    // the whole trial 0.3 m higher: the lab comparison sees it, the pelvis alignment removes it
    let moved = d.join("moved.trc");
    write(&moved, [0.0, 0.3, 0.0], &mut ws);
    let (trial, _) = exodyn_pipeline::gait_step::read_any_trial(&moved).unwrap();
    let lab = fk_compare(&model, &states, &trial, &opts(&moved, None)).unwrap();
    let hip = lab.markers.iter().find(|m| m.name != "C7").unwrap();
    assert!((hip.rmse[1] - 0.3).abs() < 1e-6, "{hip:?}");
    let r = fk_compare(&model, &states, &trial, &opts(&moved, Some("pelvis"))).unwrap();
    for m in r.markers.iter().filter(|m| m.name != "C7") {
        assert!(m.total < 1e-6, "{m:?}");
    }
}
