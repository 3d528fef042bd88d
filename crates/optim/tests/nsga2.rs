//! Tests of `exodyn_optim::nsga2` (moved from the unit-test module of `src/nsga2.rs`).

use exodyn_optim::OptimError;
use exodyn_optim::nsga2::*;
use exodyn_optim::problem::Problem;
use exodyn_optim::test_problems::Zdt1;

#[test]
fn same_seed_same_result_parallel_or_not() {
    let s = Nsga2Settings { pop_size: 20, generations: 10, seed: 7, ..Default::default() };
    let a = nsga2(&Zdt1::new(5), &s).unwrap();
    let b = nsga2(&Zdt1::new(5), &Nsga2Settings { parallel: false, ..s.clone() }).unwrap();
    assert_eq!(a, b);
    let c = nsga2(&Zdt1::new(5), &Nsga2Settings { seed: 8, ..s }).unwrap();
    assert_ne!(a, c);
    assert_eq!(a.evaluations, 20 * 11);
}

struct Mixed(Vec<exodyn_optim::Variable>);
impl Problem for Mixed {
    fn variables(&self) -> &[exodyn_optim::Variable] {
        &self.0
    }
    fn n_obj(&self) -> usize {
        1
    }
    fn n_con(&self) -> usize {
        1
    }
    // minimise (x0 − 3.3)² + (x1 − 7)² + (x2 − 0.6)² subject to x0 + x1 ≤ 9
    fn evaluate(&self, x: &[f64], f: &mut [f64], g: &mut [f64]) {
        f[0] = (x[0] - 3.3).powi(2) + (x[1] - 7.0).powi(2) + (x[2] - 0.6).powi(2);
        g[0] = x[0] + x[1] - 9.0;
    }
}

#[test]
fn integer_and_level_variables_stay_admissible_and_find_the_optimum() {
    let p = Mixed(vec![
        exodyn_optim::Variable::integer(-5, 10),
        exodyn_optim::Variable::levels(vec![2.0, 5.0, 6.5, 8.0]),
        exodyn_optim::Variable::real(0.0, 1.0),
    ]);
    let s = Nsga2Settings { pop_size: 40, generations: 100, seed: 3, ..Default::default() };
    let pop = nsga2(&p, &s).unwrap();
    for m in &pop.members {
        assert_eq!(m.x[0], m.x[0].round());
        assert!((-5.0..=10.0).contains(&m.x[0]));
        assert!([2.0, 5.0, 6.5, 8.0].contains(&m.x[1]), "{:?}", m.x);
    }
    // feasible (x0, x1) with x0 + x1 ≤ 9: (2, 6.5) costs 1.69 + 0.25 = 1.94, (1, 8) 5.29 + 1,
    // (3, 5) 0.09 + 4, (4, 5) 0.49 + 4: the optimum is (2, 6.5) with x2 = 0.6
    let best = &pop.members[0];
    assert!(best.feasible());
    assert_eq!(&best.x[..2], &[2.0, 6.5]);
    assert!((best.x[2] - 0.6).abs() < 1e-2);
}

#[test]
fn bad_settings_are_errors() {
    let s = Nsga2Settings { pop_size: 2, ..Default::default() };
    assert!(matches!(nsga2(&Zdt1::new(5), &s), Err(OptimError::BadSetting { .. })));
    let s = Nsga2Settings { crossover_probability: 1.5, ..Default::default() };
    assert!(nsga2(&Zdt1::new(5), &s).is_err());
}

/// A huge population (`exodyn linkage synth --population 4000000000` aborted allocating 480 GB)
/// is a BadSetting error before anything is allocated.
#[test]
fn huge_population_is_an_error_not_an_abort() {
    let s = Nsga2Settings { pop_size: 4_000_000_000, generations: 1, ..Default::default() };
    match nsga2(&Zdt1::new(5), &s) {
        Err(OptimError::BadSetting { name, value, .. }) => {
            assert_eq!((name, value.as_str()), ("pop_size", "4000000000"));
        }
        other => panic!("expected BadSetting, got {other:?}"),
    }
}
