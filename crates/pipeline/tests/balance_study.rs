//! The balance study as a library call on seed 002's 5-link leg held still (states with
//! v = a = 0): the root joint carries the whole leg's weight, |F| = m g in every stage, and
//! no moment-free joint is loaded beyond it.

use exodyn_device::balance_stages::StageMethod;
use exodyn_kinetics::joint_reactions::ReactionFrame;
use exodyn_pipeline::device::balance_study::{
    BalanceStudyOptions, MotionSource, angle_lowpass, read_motion, run_study,
};

#[test]
fn a_still_leg_carries_its_weight_at_the_root() {
    let model = exodyn_model::samples::spec_by_name("balance_leg5").unwrap().compile().unwrap();
    let (nq, nv) = (model.nq(), model.nv());
    let d = std::env::temp_dir().join(format!("exodyn-pipeline-balance-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let p = d.join("still.csv");
    let mut s = String::from("time");
    for n in model.q_names() {
        s.push_str(&format!(",q:{n}"));
    }
    for p in ["v", "a"] {
        for n in model.dof_names() {
            s.push_str(&format!(",{p}:{n}"));
        }
    }
    s.push('\n');
    let q0 = model.neutral_q();
    for k in 0..21 {
        s.push_str(&format!("{}", k as f64 * 0.05));
        for x in &q0 {
            s.push_str(&format!(",{x}"));
        }
        for _ in 0..2 * nv {
            s.push_str(",0");
        }
        s.push('\n');
    }
    std::fs::write(&p, s).unwrap();
    let m = read_motion(&model, &MotionSource::States(p), &vec![true; nq]).unwrap();
    assert_eq!(m.time.len(), 21);
    let lowpass = angle_lowpass(&m, 6.0, false);
    assert_eq!(lowpass, None, "given states are not filtered");
    let r = run_study(
        &model,
        &m,
        &[],
        lowpass,
        &[],
        &BalanceStudyOptions {
            model_label: "sample:balance_leg5".into(),
            stages: vec![0.0, 0.5, 1.0],
            stage_point: None,
            stage_method: StageMethod::Threshold(None),
            frame: ReactionFrame::World,
            upper_body: "none".into(),
            reactions: true,
        },
    )
    .unwrap();
    let weight: f64 =
        model.segments().iter().map(|s| s.inertia.mass).sum::<f64>() * model.gravity().norm();
    let root = &model.joints()[0].name;
    let mut seen = 0;
    for line in r.csv.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        if f[1] == root && f[2] == "fmag" {
            let peak: f64 = f[5].parse().unwrap();
            assert!((peak - weight).abs() < 1e-9 * weight, "stage {}: {peak} vs {weight}", f[0]);
            seen += 1;
        }
        if f[2] == "fmag" {
            assert!(f[5].parse::<f64>().unwrap() <= weight * (1.0 + 1e-9), "{line}");
        }
    }
    assert_eq!(seen, 2);
    assert!(r.reactions_sto.unwrap().contains("endheader"));
}
