//! Layer 1 (identities between algorithms) and layer 6 (proptest over random models):
//! RNEA∘ABA = id, CRBA columns = RNEA differences, RNEA(a = 0) = bias, τ = Y π, M SPD,
//! planar fast path = general path. Random trees and chains use every joint kind (revolute,
//! prismatic, spherical, planar, free, universal, custom with splines, fixed).

mod common;
use common::*;
use exodyn_dynamics::*;
use exodyn_model::{Model, samples};
use proptest::prelude::*;

fn random_forces(model: &Model, seed: u64) -> Vec<Force> {
    let mut g = Gen::new(seed ^ 0xABCD);
    (0..model.n_segments()).map(|_| Force::new(g.vec3(5.0), g.vec3(20.0))).collect()
}

/// All identities at one model and state; tolerances relative to the magnitudes involved.
fn check_identities(model: &Model, seed: u64) {
    let mut ws = Workspace::new(model);
    let (q, v, a) = random_state(model, seed);
    let fext = random_forces(model, seed);
    let nv = model.nv();

    // RNEA then ABA returns a
    let tau = rnea(model, &mut ws, &q, &v, &a, Some(&fext)).unwrap().to_vec();
    let a2 = aba(model, &mut ws, &q, &v, &tau, Some(&fext)).unwrap().to_vec();
    let tol = 1e-8 * scale(&a) * scale(&tau);
    assert!(max_abs_diff(&a, &a2) < tol, "ABA(RNEA) {:?} vs {:?}", a2, a);

    // M a + h = τ (no external load) and CRBA columns = RNEA(q, 0, e_k) − g
    let tau0 = rnea(model, &mut ws, &q, &v, &a, None).unwrap().to_vec();
    let h = bias_forces(model, &mut ws, &q, &v).unwrap().to_vec();
    let g = gravity_forces(model, &mut ws, &q).unwrap().to_vec();
    let c = coriolis_forces(model, &mut ws, &q, &v).unwrap().to_vec();
    for k in 0..nv {
        assert!((h[k] - g[k] - c[k]).abs() < 1e-9 * scale(&h), "bias = coriolis + gravity");
    }
    let m = crba(model, &mut ws, &q).unwrap().clone();
    let ma = &m * nalgebra::DVector::from_column_slice(&a);
    for k in 0..nv {
        assert!((ma[k] + h[k] - tau0[k]).abs() < 1e-9 * scale(&tau0), "M a + h = tau at {k}");
    }
    let zeros = vec![0.0; nv];
    for k in 0..nv {
        let mut e = zeros.clone();
        e[k] = 1.0;
        let col = rnea(model, &mut ws, &q, &zeros, &e, None).unwrap().to_vec();
        for r in 0..nv {
            assert!(
                (col[r] - g[r] - m[(r, k)]).abs() < 1e-9 * scale(&col),
                "CRBA column {k} row {r}"
            );
        }
    }
    // symmetric positive definite
    assert!((&m - m.transpose()).abs().max() < 1e-12 * m.abs().max());
    assert!(m.clone().cholesky().is_some(), "M not positive definite");
    let eig = m.clone().symmetric_eigenvalues();
    assert!(eig.min() > 0.0);

    // τ = Y π
    let mut pi = vec![0.0; 10 * model.n_segments()];
    assert!(inertial_parameters(model, &mut pi));
    let y = regressor(model, &mut ws, &q, &v, &a).unwrap().clone();
    let ypi = &y * nalgebra::DVector::from_column_slice(&pi);
    for k in 0..nv {
        assert!((ypi[k] - tau0[k]).abs() < 1e-9 * scale(&tau0), "Y pi = tau at {k}");
    }

    // general path = planar path (when the model is planar)
    if model.is_planar() {
        let tp = rnea(model, &mut ws, &q, &v, &a, Some(&fext)).unwrap().to_vec();
        let tg = rnea_general(model, &mut ws, &q, &v, &a, Some(&fext)).unwrap().to_vec();
        assert!(max_abs_diff(&tp, &tg) < 1e-10 * scale(&tg), "planar {tp:?} vs general {tg:?}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn identities_on_random_trees(seed in any::<u64>(), n in 1usize..9) {
        check_identities(&random_model(seed, n, false), seed);
    }

    #[test]
    fn identities_on_random_chains(seed in any::<u64>(), n in 1usize..9) {
        check_identities(&random_model(seed, n, true), seed);
    }

    #[test]
    fn identities_on_random_planar_models(seed in any::<u64>(), n in 1usize..9) {
        let m = random_planar_model(seed, n);
        prop_assert!(m.is_planar());
        check_identities(&m, seed);
    }
}

#[test]
fn every_joint_kind_in_one_tree() {
    for seed in 0..8 {
        let m = every_kind_model(seed);
        check_identities(&m, seed);
    }
}

#[test]
fn samples_satisfy_identities() {
    for name in samples::NAMES {
        let m = samples::by_name(name).unwrap();
        for seed in 0..3 {
            check_identities(&m, seed);
        }
    }
}

#[test]
fn planar_path_agrees_with_general_on_planar_samples() {
    for m in [
        samples::planar7(),
        samples::seven_segment(),
        samples::seven_segment_swing(),
        samples::pendulum(),
        samples::double_pendulum(),
    ] {
        assert!(m.is_planar(), "{}", m.name());
        let mut ws = Workspace::new(&m);
        for seed in 0..20 {
            let (q, v, a) = random_state(&m, seed);
            let tp = rnea(&m, &mut ws, &q, &v, &a, None).unwrap().to_vec();
            let tg = rnea_general(&m, &mut ws, &q, &v, &a, None).unwrap().to_vec();
            assert!(max_abs_diff(&tp, &tg) < 1e-11 * scale(&tg), "{}: {tp:?} vs {tg:?}", m.name());
        }
    }
}

#[test]
fn wrong_sizes_are_errors() {
    let m = samples::double_pendulum();
    let mut ws = Workspace::new(&m);
    let e = rnea(&m, &mut ws, &[0.0], &[0.0, 0.0], &[0.0, 0.0], None).unwrap_err();
    assert_eq!(e, DynamicsError::Dimension { what: "q", expected: 2, got: 1 });
    assert!(aba(&m, &mut ws, &[0.0; 2], &[0.0; 2], &[0.0; 3], None).is_err());
    assert!(crba(&m, &mut ws, &[0.0; 3]).is_err());
    let other = samples::planar7();
    assert!(rnea(&other, &mut ws, &[0.0; 7], &[0.0; 7], &[0.0; 7], None).is_err());
    assert!(rnea(&m, &mut ws, &[0.0; 2], &[0.0; 2], &[0.0; 2], Some(&[Force::zero()])).is_err());
}
