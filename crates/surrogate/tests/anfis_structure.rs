//! ANFIS structure identification, pruning, model files and export.

use exodyn_surrogate::anfis::export::{Lang, export};
use exodyn_surrogate::anfis::fcm::genfis3;
use exodyn_surrogate::anfis::file::{ModelFile, TrainingInfo};
use exodyn_surrogate::anfis::prune::{PruneOptions, jaccard, merge, most_similar_pair, prune};
use exodyn_surrogate::anfis::subclust::{genfis2, subtractive_centres};
use exodyn_surrogate::anfis::{
    Anfis, Dataset, GridOptions, InputVariable, MembershipFunction, MfKind, Rule, TrainOptions,
    grid_partition, train,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::process::Command;

fn sample(n: usize, seed: u64, f: impl Fn(f64, f64) -> f64) -> Dataset {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut x, mut y) = (vec![], vec![]);
    for _ in 0..n {
        let (a, b) = (rng.random_range(-1.0..1.0), rng.random_range(0.0..3.0));
        x.extend([a, b]);
        y.push(f(a, b));
    }
    Dataset::new(vec!["a".into(), "b".into()], "y".into(), x, y).unwrap()
}

#[test]
fn pruning_merges_two_identical_mfs_into_one() {
    let data = sample(200, 1, |a, b| a * b + 0.5 * a);
    let bell = |c| MembershipFunction::Bell { a: 0.6, b: 2.0, c };
    // input a: three MFs, the last two identical; input b: two MFs; 3 × 2 rules
    let inputs = vec![
        InputVariable {
            name: "a".into(),
            range: [-1.0, 1.0],
            mfs: vec![bell(-1.0), bell(1.0), bell(1.0)],
        },
        InputVariable {
            name: "b".into(),
            range: [0.0, 3.0],
            mfs: vec![
                MembershipFunction::Bell { a: 1.5, b: 2.0, c: 0.0 },
                MembershipFunction::Bell { a: 1.5, b: 2.0, c: 3.0 },
            ],
        },
    ];
    let mut rules = vec![];
    for i in 0..3 {
        for j in 0..2 {
            rules.push(Rule { antecedent: vec![i, j], consequent: vec![0.0; 3] });
        }
    }
    let model = Anfis::new(inputs, "y".into(), rules).unwrap();
    let (j, a, b, s) = most_similar_pair(&model, 201).unwrap();
    assert_eq!((j, a, b), (0, 1, 2));
    assert!((s - 1.0).abs() < 1e-15, "identical MFs have similarity {s}");
    let merged = merge(&model, j, a, b).unwrap();
    assert_eq!(merged.inputs()[0].mfs, vec![bell(-1.0), bell(1.0)]);
    assert_eq!(merged.n_rules(), 4, "rules (1,j) and (2,j) became one");
    // the pruning loop merges them and keeps the merge: the function class is unchanged
    let opts = TrainOptions { epochs: 10, ..Default::default() };
    let mut trained = model.clone();
    train(&mut trained, &data, None, &opts).unwrap();
    let before = trained.rmse(&data);
    let log = prune(
        &mut trained,
        &data,
        None,
        &opts,
        &PruneOptions { min_similarity: 0.99, ..Default::default() },
    )
    .unwrap();
    eprintln!(
        "{:?} {}",
        most_similar_pair(&trained, 201),
        exodyn_surrogate::anfis::describe::describe(&trained)
    );
    assert!(log[0].accepted, "{log:?}");
    assert_eq!(trained.inputs()[0].mfs.len(), 2);
    assert!(trained.rmse(&data) <= before * 1.1);
    // Jaccard of disjoint-ish functions is small, of a function with itself 1
    let g = MembershipFunction::Gaussian { c: 0.0, sigma: 0.1 };
    let h = MembershipFunction::Gaussian { c: 2.0, sigma: 0.1 };
    assert!(jaccard(&g, &h, -1.0, 3.0, 401) < 1e-6);
}

#[test]
fn pruning_stops_when_the_error_rises() {
    let data = sample(400, 2, |a, b| (3.0 * a).sin() + (b - 1.5).powi(2));
    let check = sample(200, 3, |a, b| (3.0 * a).sin() + (b - 1.5).powi(2));
    let mut m = grid_partition(&data, &[4], &GridOptions::default()).unwrap();
    let opts = TrainOptions { epochs: 20, ..Default::default() };
    train(&mut m, &data, Some(&check), &opts).unwrap();
    let e0 = m.rmse(&check);
    let log = prune(&mut m, &data, Some(&check), &opts, &PruneOptions::default()).unwrap();
    assert!(!log.is_empty());
    assert!(m.rmse(&check) <= e0 * 1.1 + 1e-15);
    if let Some(last) = log.last().filter(|l| !l.accepted) {
        assert!(last.error > e0 * 1.1, "{log:?}");
    }
}

#[test]
fn subtractive_clustering_finds_separated_clusters() {
    // three tight blobs in (a, b, y)
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let blobs = [[0.0, 0.0, 0.0], [1.0, 3.0, 5.0], [-1.0, 2.0, -4.0]];
    let (mut x, mut y) = (vec![], vec![]);
    for k in 0..90 {
        let c = blobs[k % 3];
        x.extend([c[0] + rng.random_range(-0.02..0.02), c[1] + rng.random_range(-0.05..0.05)]);
        y.push(c[2] + rng.random_range(-0.1..0.1));
    }
    let data = Dataset::new(vec!["a".into(), "b".into()], "y".into(), x, y).unwrap();
    let centres = subtractive_centres(&data, 0.5).unwrap();
    assert_eq!(centres.len(), 3, "{centres:?}");
    for b in blobs {
        assert!(
            centres.iter().any(|c| (c[0] - b[0]).abs() < 0.05 && (c[1] - b[1]).abs() < 0.1),
            "no centre near {b:?}: {centres:?}"
        );
    }
    let m = genfis2(&data, 0.5, MfKind::Gaussian).unwrap();
    assert_eq!(m.n_rules(), 3);
    // σ = r (max − min)/√8 on input a (range ≈ 2)
    if let MembershipFunction::Gaussian { sigma, .. } = m.inputs()[0].mfs[0] {
        let (lo, hi) = data.column_range(0).unwrap();
        assert!((sigma - 0.5 * (hi - lo) / 8f64.sqrt()).abs() < 1e-12);
    } else {
        panic!("expected Gaussian");
    }
}

#[test]
fn fcm_is_deterministic_for_a_seed_and_trains() {
    let data = sample(300, 5, |a, b| a * a - b);
    let m1 = genfis3(&data, 4, MfKind::Bell, 42).unwrap();
    let m2 = genfis3(&data, 4, MfKind::Bell, 42).unwrap();
    assert_eq!(serde_json::to_string(&m1).unwrap(), serde_json::to_string(&m2).unwrap());
    let mut m = m1.clone();
    let rep =
        train(&mut m, &data, None, &TrainOptions { epochs: 30, ..Default::default() }).unwrap();
    let spread = {
        let mean = data.y().iter().sum::<f64>() / 300.0;
        (data.y().iter().map(|v| (v - mean).powi(2)).sum::<f64>() / 300.0).sqrt()
    };
    assert!(rep.best_train_rmse < 0.1 * spread, "{} vs spread {spread}", rep.best_train_rmse);
}

#[test]
fn model_file_roundtrips_and_rejects_other_versions() {
    let data = sample(100, 6, |a, b| a + b);
    let mut m = grid_partition(&data, &[2], &GridOptions::default()).unwrap();
    train(&mut m, &data, None, &TrainOptions { epochs: 3, ..Default::default() }).unwrap();
    let f = ModelFile::new(m.clone(), Some(TrainingInfo { epochs: 3, ..Default::default() }));
    let text = f.to_json();
    let back = ModelFile::from_json(&text).unwrap();
    assert_eq!(back, f);
    let v2 = text.replace("\"version\": 1", "\"version\": 2");
    assert!(ModelFile::from_json(&v2).unwrap_err().to_string().contains("version Some(2)"));
    assert!(
        ModelFile::from_json("{\"format\":\"x\"}")
            .unwrap_err()
            .to_string()
            .contains("exodyn-anfis")
    );
}

fn trained_model() -> (Anfis, Vec<[f64; 2]>) {
    let data = sample(200, 7, |a, b| (2.0 * a).sin() * b);
    let mut m = grid_partition(&data, &[3, 2], &GridOptions::default()).unwrap();
    train(&mut m, &data, None, &TrainOptions { epochs: 10, ..Default::default() }).unwrap();
    let pts = vec![[0.1, 0.2], [-0.9, 2.5], [0.73, 1.1], [5.0, -3.0]];
    (m, pts)
}

#[test]
fn exported_rust_source_compiles_and_matches() {
    let (m, pts) = trained_model();
    let dir = std::env::temp_dir().join(format!("exodyn-anfis-export-rs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("model.rs"), export(&m, Lang::Rust, "y")).unwrap();
    let calls: String = pts
        .iter()
        .map(|p| format!("    println!(\"{{:?}}\", model::predict(&[{:?}, {:?}]));\n", p[0], p[1]))
        .collect();
    std::fs::write(dir.join("main.rs"), format!("mod model;\nfn main() {{\n{calls}}}\n")).unwrap();
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let st = Command::new(rustc)
        .args(["--edition", "2024", "-O", "-o"])
        .arg(dir.join("prog"))
        .arg(dir.join("main.rs"))
        .status()
        .unwrap();
    assert!(st.success());
    let out = Command::new(dir.join("prog")).output().unwrap();
    let got: Vec<f64> =
        String::from_utf8(out.stdout).unwrap().lines().map(|l| l.parse().unwrap()).collect();
    for (p, g) in pts.iter().zip(&got) {
        let want = m.eval(p);
        assert!((g - want).abs() <= 1e-12 * want.abs().max(1.0), "{p:?}: {g} vs {want}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn exported_c_source_compiles_and_matches() {
    let (m, pts) = trained_model();
    let Ok(cc) = Command::new("cc").arg("--version").output() else {
        eprintln!("skipped: no C compiler (cc) on PATH");
        return;
    };
    assert!(cc.status.success());
    let dir = std::env::temp_dir().join(format!("exodyn-anfis-export-c-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("model.c"), export(&m, Lang::C, "knee")).unwrap();
    let calls: String = pts
        .iter()
        .map(|p| {
            format!(
                "  {{ double x[2] = {{{:?}, {:?}}}; printf(\"%.17g\\n\", knee_predict(x)); }}\n",
                p[0], p[1]
            )
        })
        .collect();
    std::fs::write(
        dir.join("main.c"),
        format!(
            "#include <stdio.h>\n#include \"model.c\"\nint main(void) {{\n{calls}  return 0;\n}}\n"
        ),
    )
    .unwrap();
    let st = Command::new("cc")
        .args(["-std=c99", "-O2", "-Wall", "-Werror", "-o"])
        .arg(dir.join("prog"))
        .arg(dir.join("main.c"))
        .arg("-lm")
        .status()
        .unwrap();
    assert!(st.success());
    let out = Command::new(dir.join("prog")).output().unwrap();
    let got: Vec<f64> =
        String::from_utf8(out.stdout).unwrap().lines().map(|l| l.parse().unwrap()).collect();
    assert_eq!(got.len(), pts.len());
    for (p, g) in pts.iter().zip(&got) {
        let want = m.eval(p);
        assert!((g - want).abs() <= 1e-12 * want.abs().max(1.0), "{p:?}: {g} vs {want}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
