//! ANFIS speed: 10 hybrid epochs for 1272 samples × 3 inputs × 3 MFs (27 rules), predict per
//! sample, and 100 epochs on each Winter joint (the anfis-toolbox comparison of
//! docs/performance.md, "ANFIS"). Run: `cargo bench -p exodyn-surrogate --bench anfis`.

#[path = "../examples/winter_gait_csv.rs"]
#[allow(dead_code)]
mod winter;

use criterion::{Criterion, criterion_group, criterion_main};
use exodyn_surrogate::anfis::{
    Anfis, Dataset, GridOptions, LseMethod, TrainOptions, grid_partition, train,
};
use std::hint::black_box;

/// Joint-torque-like data filling the input box: θ ∈ [−1, 1] rad, ω ∈ [−10, 10] rad/s,
/// α ∈ [−100, 100] rad/s² from the R3 low-discrepancy sequence uᵢₖ = frac(0.5 + i/φ₃ᵏ),
/// torque = 0.3 α + 2.943 sin θ + 0.5 ω + 0.05 ω|ω| [N m]. (The pendulum's samples lie on a
/// curve, which makes a 27-rule design matrix nearly rank-deficient.)
fn box_samples(n: usize) -> Dataset {
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for i in 0..n {
        let fr = |a: f64| (0.5 + i as f64 * a).fract();
        let th = -1.0 + 2.0 * fr(0.819_172_513_396_164_5);
        let om = -10.0 + 20.0 * fr(0.671_043_606_703_789_3);
        let al = -100.0 + 200.0 * fr(0.549_700_477_901_970_3);
        x.extend([th, om, al]);
        y.push(0.3 * al + 2.943 * th.sin() + 0.5 * om + 0.05 * om * om.abs());
    }
    let names = vec!["angle".into(), "velocity".into(), "acceleration".into()];
    Dataset::new(names, "torque".into(), x, y).expect("finite data")
}

fn epoch(c: &mut Criterion) {
    let data = box_samples(1272);
    let init = grid_partition(&data, &[3], &GridOptions::default()).expect("grid");
    for (name, lse) in [("normal", LseMethod::NormalEquations), ("qr", LseMethod::Qr)] {
        let opts = TrainOptions { epochs: 10, lse, ..Default::default() };
        c.bench_function(&format!("anfis/10_epochs_1272x3x3_{name}"), |b| {
            b.iter(|| {
                let mut m = init.clone();
                black_box(train(&mut m, &data, None, &opts).expect("train"));
            })
        });
    }
}

fn predict(c: &mut Criterion) {
    let data = box_samples(1272);
    let mut m: Anfis = grid_partition(&data, &[3], &GridOptions::default()).expect("grid");
    train(&mut m, &data, None, &TrainOptions { epochs: 5, ..Default::default() }).expect("train");
    let rows: Vec<[f64; 3]> = data.x().chunks_exact(3).map(|r| [r[0], r[1], r[2]]).collect();
    let mut i = 0;
    c.bench_function("anfis/predict_27_rules", |b| {
        b.iter(|| {
            i = (i + 1) % rows.len();
            black_box(m.eval(black_box(&rows[i])))
        })
    });
}

fn winter_joints(c: &mut Criterion) {
    let Some(a4) = exodyn_testdata::require("winter/csv/A4.RelJointAngularKinematics.csv") else {
        return;
    };
    let Some(dir) = a4.parent() else { return };
    let text = winter::convert_dir(dir).expect("Winter tables");
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().expect("header").split(',').collect();
    let rows: Vec<Vec<f64>> =
        lines.map(|l| l.split(',').map(|v| v.parse().expect("number")).collect()).collect();
    for joint in ["ankle", "knee", "hip"] {
        let col = |q: &str| head.iter().position(|h| *h == format!("{joint}_{q}")).expect("column");
        let idx = [col("angle"), col("velocity"), col("acceleration")];
        let ycol = col("moment");
        let pick = |odd: bool| {
            let sel: Vec<&Vec<f64>> = rows
                .iter()
                .enumerate()
                .filter(|(i, _)| (i % 2 == 0) == odd)
                .map(|(_, r)| r)
                .collect();
            let x = sel.iter().flat_map(|r| idx.map(|k| r[k])).collect();
            let y = sel.iter().map(|r| r[ycol]).collect();
            let names =
                ["angle", "velocity", "acceleration"].map(|q| format!("{joint}_{q}")).to_vec();
            Dataset::new(names, format!("{joint}_moment"), x, y).expect("finite")
        };
        let (tr, ck) = (pick(true), pick(false));
        let init = grid_partition(&tr, &[2], &GridOptions::default()).expect("grid");
        let opts = TrainOptions { epochs: 100, ..Default::default() };
        c.bench_function(&format!("anfis/winter_{joint}_100_epochs"), |b| {
            b.iter(|| {
                let mut m = init.clone();
                black_box(train(&mut m, &tr, Some(&ck), &opts).expect("train"));
            })
        });
    }
}

criterion_group!(benches, epoch, predict, winter_joints);
criterion_main!(benches);
