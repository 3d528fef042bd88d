//! ANFIS: identities, finite differences, closed forms and bad input (issue 6 "Done when").

use exodyn_surrogate::Surrogate;
use exodyn_surrogate::anfis::backward::{GradWorkspace, premise_gradient};
use exodyn_surrogate::anfis::lse::{LseMethod, design_matrix, estimate_consequents};
use exodyn_surrogate::anfis::{
    AnfisError, Dataset, GridOptions, MembershipFunction, MfKind, TrainOptions, grid_partition,
    train,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn names(n: usize) -> Vec<String> {
    (1..=n).map(|j| format!("x{j}")).collect()
}

/// `n` random points in [−1, 2]^d with targets from `f`.
fn sample(n: usize, d: usize, seed: u64, f: impl Fn(&[f64]) -> f64) -> Dataset {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut x = Vec::with_capacity(n * d);
    let mut y = Vec::with_capacity(n);
    for _ in 0..n {
        let row: Vec<f64> = (0..d).map(|_| rng.random_range(-1.0..2.0)).collect();
        y.push(f(&row));
        x.extend(row);
    }
    Dataset::new(names(d), "y".into(), x, y).unwrap()
}

#[test]
fn exact_fit_of_a_tsk_function() {
    // Teacher: a grid model on the same inputs with arbitrary consequents; a TSK model with the
    // same premises represents it exactly, so least squares must recover it to round-off.
    let d = 3;
    let probe = sample(300, d, 1, |_| 0.0);
    let mut teacher = grid_partition(&probe, &[2], &GridOptions::default()).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let theta: Vec<f64> =
        (0..teacher.n_consequent_params()).map(|_| rng.random_range(-3.0..3.0)).collect();
    teacher.set_consequent_params(&theta).unwrap();
    let x = probe.x().to_vec();
    let y: Vec<f64> = x.chunks(d).map(|r| teacher.eval(r)).collect();
    let data = Dataset::new(names(d), "y".into(), x, y).unwrap();
    for lse in [LseMethod::Qr, LseMethod::NormalEquations] {
        let mut model = grid_partition(&data, &[2], &GridOptions::default()).unwrap();
        let opts = TrainOptions { epochs: 3, lse, ..Default::default() };
        let rep = train(&mut model, &data, None, &opts).unwrap();
        assert!(rep.best_train_rmse < 1e-9, "{lse:?}: rmse {}", rep.best_train_rmse);
        assert_eq!(rep.best_epoch, 0);
        for (a, b) in model.consequent_params().iter().zip(&theta) {
            assert!((a - b).abs() < 1e-7, "{lse:?}: {a} vs {b}");
        }
    }
    // a global linear function is a TSK function with equal consequents in every rule
    let lin = sample(200, 2, 3, |r| 1.5 * r[0] - 0.5 * r[1] + 4.0);
    let mut m = grid_partition(&lin, &[3], &GridOptions::default()).unwrap();
    let rep = train(&mut m, &lin, None, &TrainOptions { epochs: 2, ..Default::default() }).unwrap();
    assert!(rep.best_train_rmse < 1e-9, "{}", rep.best_train_rmse);
}

fn random_model(kind: MfKind, seed: u64, data: &Dataset) -> exodyn_surrogate::anfis::Anfis {
    let mut m = grid_partition(data, &[2, 3], &GridOptions { kind, ..Default::default() }).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut p = m.premise_params();
    for v in &mut p {
        *v *= rng.random_range(0.8..1.25);
        *v += rng.random_range(-0.05..0.05);
    }
    m.set_premise_params(&p).unwrap();
    let theta: Vec<f64> =
        (0..m.n_consequent_params()).map(|_| rng.random_range(-2.0..2.0)).collect();
    m.set_consequent_params(&theta).unwrap();
    m
}

#[test]
fn premise_gradient_matches_central_differences() {
    let data = sample(80, 2, 11, |r| (r[0] * 1.3).sin() + r[1] * r[1]);
    for kind in [MfKind::Bell, MfKind::Gaussian] {
        let model = random_model(kind, 5, &data);
        let sse = |m: &exodyn_surrogate::anfis::Anfis| {
            data.rows().map(|(x, y)| (y - m.eval(x)).powi(2)).sum::<f64>()
        };
        let mut ws = GradWorkspace::new(&model);
        let mut g = vec![0.0; model.n_premise_params()];
        let e = premise_gradient(&model, &data, &mut ws, &mut g).unwrap();
        assert!((e - sse(&model)).abs() < 1e-9 * e.max(1.0));
        let p = model.premise_params();
        let gmax = g.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        for k in 0..p.len() {
            let h = 1e-6 * p[k].abs().max(1e-2);
            let mut mp = model.clone();
            let mut mm = model.clone();
            let (mut pp, mut pm) = (p.clone(), p.clone());
            pp[k] += h;
            pm[k] -= h;
            mp.set_premise_params(&pp).unwrap();
            mm.set_premise_params(&pm).unwrap();
            let fd = (sse(&mp) - sse(&mm)) / (2.0 * h);
            assert!(
                (fd - g[k]).abs() < 1e-5 * gmax.max(1.0),
                "{kind:?} param {k}: analytic {} fd {fd}",
                g[k]
            );
        }
    }
}

#[test]
fn hybrid_rule_decreases_training_error_monotonically() {
    let data = sample(400, 2, 21, |r| (1.7 * r[0]).sin() * (0.9 * r[1]).cos() + 0.3 * r[0]);
    let mut model = grid_partition(&data, &[3], &GridOptions::default()).unwrap();
    // The hybrid rule moves the premises a distance k down the gradient, then least squares
    // re-solves the consequents (which can only lower E). With k small against the inputs'
    // spread (3 units) each step is a descent step, so E must fall every epoch. k is held
    // constant here: the adaptive rule (tested in step.rs) deliberately allows oscillation.
    let opts = TrainOptions {
        epochs: 60,
        step_size: 1e-3,
        step_increase: 1.0,
        step_decrease: 1.0,
        ..Default::default()
    };
    let rep = train(&mut model, &data, None, &opts).unwrap();
    let e = &rep.train_rmse;
    assert_eq!(e.len(), 60);
    for w in e.windows(2) {
        assert!(w[1] <= w[0] * (1.0 + 1e-12), "error rose: {} → {}", w[0], w[1]);
    }
    assert!(e[59] < 0.8 * e[0], "premise learning reduced the error too little: {e:?}");
}

#[test]
fn least_squares_step_equals_direct_solve() {
    let data = sample(150, 2, 31, |r| r[0].exp() - r[1]);
    let model = random_model(MfKind::Bell, 9, &data);
    let a = design_matrix(&model, &data).unwrap();
    // direct solve of the normal equations by LU
    let ata = a.tr_mul(&a);
    let atb = a.tr_mul(&nalgebra::DVector::from_column_slice(data.y()));
    let direct = ata.clone().lu().solve(&atb).unwrap();
    let scale = direct.amax();
    for (method, tol) in [(LseMethod::Qr, 1e-8), (LseMethod::NormalEquations, 1e-8)] {
        let theta = estimate_consequents(&model, &data, method).unwrap();
        let err = theta.iter().zip(direct.iter()).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(err < tol * scale.max(1.0), "{method:?}: max difference {err}");
    }
    // recursive LSE from S₀ = γI, θ₀ = 0 is exactly the ridge solution (AᵀA + I/γ)⁻¹Aᵀy
    let gamma = 1e4;
    let mut ridge = ata.clone();
    for k in 0..ridge.ncols() {
        ridge[(k, k)] += 1.0 / gamma;
    }
    let ridge = ridge.lu().solve(&atb).unwrap();
    let theta = estimate_consequents(&model, &data, LseMethod::Recursive { gamma }).unwrap();
    let err = theta.iter().zip(ridge.iter()).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(err < 1e-6 * ridge.amax().max(1.0), "recursive: max difference {err}");
}

#[test]
fn training_is_deterministic() {
    let data = sample(200, 3, 41, |r| r[0] * r[1] - r[2]);
    let run = || {
        let mut m = grid_partition(&data, &[2], &GridOptions::default()).unwrap();
        let rep =
            train(&mut m, &data, None, &TrainOptions { epochs: 20, ..Default::default() }).unwrap();
        (serde_json::to_string(&m).unwrap(), rep.train_rmse)
    };
    assert_eq!(run(), run());
}

#[test]
fn bad_input_names_column_and_row() {
    let x = vec![0.0, 1.0, 0.5, f64::NAN, 1.0, 2.0];
    let err = Dataset::new(
        vec!["angle".into(), "velocity".into()],
        "torque".into(),
        x,
        vec![1.0, 2.0, 3.0],
    )
    .unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, AnfisError::NonFinite { row: 2, .. }), "{msg}");
    assert!(msg.contains("'velocity'") && msg.contains("row 2"), "{msg}");

    let y_nan =
        Dataset::new(vec!["a".into()], "torque".into(), vec![0.0, 1.0], vec![1.0, f64::INFINITY]);
    assert!(y_nan.unwrap_err().to_string().contains("'torque', row 2"));

    let constant = sample(50, 2, 1, |r| r[0]);
    let x: Vec<f64> = constant.x().chunks(2).flat_map(|r| [r[0], 3.0]).collect();
    let constant =
        Dataset::new(vec!["a".into(), "flat".into()], "y".into(), x, constant.y().to_vec())
            .unwrap();
    let err = grid_partition(&constant, &[2], &GridOptions::default()).unwrap_err();
    assert!(matches!(err, AnfisError::ConstantColumn { .. }));
    assert!(err.to_string().contains("'flat' is constant"), "{err}");

    // 3 inputs × 3 MFs = 27 rules × 4 = 108 consequent parameters > 50 samples
    let few = sample(50, 3, 2, |r| r[0]);
    let mut m = grid_partition(&few, &[3], &GridOptions::default()).unwrap();
    let err = train(&mut m, &few, None, &TrainOptions::default()).unwrap_err();
    assert!(matches!(err, AnfisError::TooFewSamples { samples: 50, parameters: 108, .. }));
    assert!(err.to_string().contains("50 training samples but 108"), "{err}");
}

#[test]
fn predict_agrees_with_surrogate_trait_and_json_roundtrip() {
    let data = sample(100, 2, 51, |r| r[0] - r[1]);
    let m = random_model(MfKind::Gaussian, 3, &data);
    let s: &dyn Surrogate = &m;
    assert_eq!(s.n_inputs(), 2);
    assert_eq!(s.input_names(), ["x1", "x2"]);
    let back: exodyn_surrogate::anfis::Anfis =
        serde_json::from_str(&serde_json::to_string(&m).unwrap()).unwrap();
    for (x, _) in data.rows() {
        assert_eq!(s.predict(x), back.eval(x));
    }
    // a model whose rule refers to a missing MF is rejected on load
    let bad =
        serde_json::to_string(&m).unwrap().replacen("\"antecedent\":[0,", "\"antecedent\":[9,", 1);
    let err = serde_json::from_str::<exodyn_surrogate::anfis::Anfis>(&bad).unwrap_err();
    assert!(err.to_string().contains("does not exist"), "{err}");
    let _ = MembershipFunction::Bell { a: 1.0, b: 2.0, c: 0.0 };
}
