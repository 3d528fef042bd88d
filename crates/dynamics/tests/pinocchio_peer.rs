//! Layer 5: peer reference values. `tests/data/pinocchio_{planar7,spatial21}.csv` hold
//! q, v, a, τ = RNEA(q, v, a) and M = CRBA(q) computed by Pinocchio 4.1.0 on chains built
//! exactly as `samples::planar7` and `samples::spatial21` (see tests/data/README.md for how).

use exodyn_dynamics::*;
use exodyn_model::samples;

fn rows(path: &str) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split(',').map(|x| x.trim().parse::<f64>().unwrap()).collect())
        .collect()
}

fn compare(model: &exodyn_model::Model, file: &str) {
    let n = model.nv();
    let mut ws = Workspace::new(model);
    let data = rows(&format!("{}/tests/data/{file}", env!("CARGO_MANIFEST_DIR")));
    assert_eq!(data.len(), 5);
    for r in data {
        assert_eq!(r.len(), 4 * n + n * n);
        let (q, v, a) = (&r[0..n], &r[n..2 * n], &r[2 * n..3 * n]);
        let tau_ref = &r[3 * n..4 * n];
        let tau = rnea(model, &mut ws, q, v, a, None).unwrap().to_vec();
        let tg = rnea_general(model, &mut ws, q, v, a, None).unwrap().to_vec();
        for k in 0..n {
            assert!(
                (tau[k] - tau_ref[k]).abs() < 1e-10 * (1.0 + tau_ref[k].abs()),
                "{file} tau[{k}] {} vs {}",
                tau[k],
                tau_ref[k]
            );
            assert!((tg[k] - tau_ref[k]).abs() < 1e-10 * (1.0 + tau_ref[k].abs()));
        }
        let m = crba(model, &mut ws, q).unwrap();
        for i in 0..n {
            for j in 0..n {
                let mr = r[4 * n + i * n + j];
                assert!((m[(i, j)] - mr).abs() < 1e-10 * (1.0 + mr.abs()), "{file} M[{i},{j}]");
            }
        }
    }
}

#[test]
fn planar7_matches_pinocchio() {
    compare(&samples::planar7(), "pinocchio_planar7.csv");
}

#[test]
fn spatial21_matches_pinocchio() {
    compare(&samples::spatial21(), "pinocchio_spatial21.csv");
}
