//! ANFIS joint-torque surrogates on Winter's normal-gait stride (seed 000 §4), compared with
//! anfis-toolbox 0.2.2 on the same data (fixture tests/data/anfis_toolbox_winter.json).
//!
//! Data: examples/winter_gait_csv.rs turns Tables A.4 (angle, velocity, acceleration) and A.5
//! (moments) into one CSV. Split: training = odd frames (1, 3, …, 105), checking = even frames
//! (2, 4, …, 106), i.e. two interleaved bands of the same stride (the paper trains and checks
//! on the upper and lower CGA bands, which Winter's single stride does not have).

#[path = "../examples/winter_gait_csv.rs"]
mod winter;

use exodyn_surrogate::anfis::describe::describe;
use exodyn_surrogate::anfis::prune::{PruneOptions, prune};
use exodyn_surrogate::anfis::{Dataset, GridOptions, TrainOptions, grid_partition, train};

/// (header, rows) of the converted CSV.
fn table() -> Option<(Vec<String>, Vec<Vec<f64>>)> {
    let a4 = exodyn_testdata::require("winter/csv/A4.RelJointAngularKinematics.csv")?;
    let text = winter::convert_dir(a4.parent()?).unwrap();
    let mut lines = text.lines();
    let head = lines.next().unwrap().split(',').map(str::to_string).collect();
    let rows = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    Some((head, rows))
}

fn joint_data(head: &[String], rows: &[Vec<f64>], joint: &str) -> Dataset {
    let col = |n: &str| head.iter().position(|h| h == n).unwrap();
    let inputs: Vec<String> =
        ["angle", "velocity", "acceleration"].iter().map(|q| format!("{joint}_{q}")).collect();
    let idx: Vec<usize> = inputs.iter().map(|n| col(n)).collect();
    let y_idx = col(&format!("{joint}_moment"));
    let x = rows.iter().flat_map(|r| idx.iter().map(|&k| r[k]).collect::<Vec<_>>()).collect();
    let y = rows.iter().map(|r| r[y_idx]).collect();
    Dataset::new(inputs, format!("{joint}_moment"), x, y).unwrap()
}

/// Checking RMSE bounds [N m] stated in docs/validation.md ("ANFIS"), a little above the
/// figures measured when this test was written (ankle 6.52, knee 6.13, hip 6.82).
const BOUNDS: [(&str, f64); 3] = [("ankle", 7.0), ("knee", 6.6), ("hip", 7.3)];

#[test]
fn winter_joint_torque_surrogates_meet_bounds_and_beat_anfis_toolbox() {
    let Some((head, rows)) = table() else { return };
    assert_eq!(rows.len(), 106);
    let peer: serde_json::Value =
        serde_json::from_str(include_str!("data/anfis_toolbox_winter.json")).unwrap();
    for (joint, bound) in BOUNDS {
        let all = joint_data(&head, &rows, joint);
        // frame = row + 1: odd frames are even row indices
        let train_set = all.select(|i| i % 2 == 0);
        let check_set = all.select(|i| i % 2 == 1);
        assert_eq!((train_set.n_samples(), check_set.n_samples()), (53, 53));
        let mut model = grid_partition(&train_set, &[2], &GridOptions::default()).unwrap();
        let opts = TrainOptions { epochs: 100, ..Default::default() };
        let rep = train(&mut model, &train_set, Some(&check_set), &opts).unwrap();
        let (tr, ck) = (rep.best_train_rmse, rep.best_check_rmse);
        let p = &peer["gait"][joint];
        let (p_tr, p_ck, p_best) = (
            p["train_rmse"].as_f64().unwrap(),
            p["check_rmse"].as_f64().unwrap(),
            p["best_check_rmse"].as_f64().unwrap(),
        );
        eprintln!(
            "{joint}: exodyn train {tr:.3} check {ck:.3} (epoch {}), anfis-toolbox train {p_tr:.3} \
             check {p_ck:.3} best check {p_best:.3} N m",
            rep.best_epoch + 1
        );
        assert!(ck < bound, "{joint}: checking RMSE {ck} ≥ {bound}");
        assert!(
            ck <= p_best,
            "{joint}: exodyn checking RMSE {ck} worse than anfis-toolbox {p_best}"
        );
        assert!(tr <= p_tr, "{joint}: exodyn training RMSE {tr} worse than anfis-toolbox {p_tr}");
        // the final model is the one of least checking error
        let min_ck = rep.check_rmse.iter().copied().fold(f64::INFINITY, f64::min);
        assert!((ck - min_ck).abs() < 1e-12);

        // pruning as the paper does: merge overlapping MFs, retrain, stop when the checking
        // error rises by more than 10 %
        let log = prune(&mut model, &train_set, Some(&check_set), &opts, &PruneOptions::default())
            .unwrap();
        let pruned = model.rmse(&check_set);
        eprintln!(
            "{joint}: pruned to {} rules, checking RMSE {pruned:.3} N m; merges {:?}\n{}",
            model.n_rules(),
            log.iter().map(|s| (s.input.as_str(), s.accepted)).collect::<Vec<_>>(),
            describe(&model)
        );
        assert!(pruned <= ck * 1.1 + 1e-12);
    }
}

/// The speed benchmark's data (benches/anfis.rs `box_samples`): 1272 samples, 27 rules, 10
/// epochs. exodyn's training error must be no worse than anfis-toolbox's on the same run.
#[test]
fn benchmark_problem_error_no_worse_than_anfis_toolbox() {
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for i in 0..1272 {
        let fr = |a: f64| (0.5 + i as f64 * a).fract();
        let th = -1.0 + 2.0 * fr(0.819_172_513_396_164_5);
        let om = -10.0 + 20.0 * fr(0.671_043_606_703_789_3);
        let al = -100.0 + 200.0 * fr(0.549_700_477_901_970_3);
        x.extend([th, om, al]);
        y.push(0.3 * al + 2.943 * th.sin() + 0.5 * om + 0.05 * om * om.abs());
    }
    let names = vec!["angle".into(), "velocity".into(), "acceleration".into()];
    let data = Dataset::new(names, "torque".into(), x, y).unwrap();
    let mut m = grid_partition(&data, &[3], &GridOptions::default()).unwrap();
    assert_eq!(m.n_rules(), 27);
    let rep =
        train(&mut m, &data, None, &TrainOptions { epochs: 10, ..Default::default() }).unwrap();
    let peer: serde_json::Value =
        serde_json::from_str(include_str!("data/anfis_toolbox_winter.json")).unwrap();
    let p = peer["speed"]["train_rmse_after_10_epochs"].as_f64().unwrap();
    eprintln!(
        "box 1272 × 27 rules, 10 epochs: exodyn {:.5}, anfis-toolbox {p:.5} N m",
        rep.best_train_rmse
    );
    assert!(rep.best_train_rmse <= p, "{} vs anfis-toolbox {p}", rep.best_train_rmse);
}
