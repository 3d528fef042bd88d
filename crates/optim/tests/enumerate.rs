//! Tests of `exodyn_optim::enumerate` (moved from the unit-test module of `src/enumerate.rs`).

use exodyn_optim::OptimError;
use exodyn_optim::enumerate::*;
use exodyn_optim::problem::{Problem, Variable};

struct Corners(Vec<Variable>);
impl Problem for Corners {
    fn variables(&self) -> &[Variable] {
        &self.0
    }
    fn n_obj(&self) -> usize {
        2
    }
    fn n_con(&self) -> usize {
        1
    }
    fn evaluate(&self, x: &[f64], f: &mut [f64], g: &mut [f64]) {
        f[0] = x[0] + x[1];
        f[1] = x[2] - x[0];
        g[0] = x[1] - 4.0; // x1 ≤ 4
    }
}

#[test]
fn enumerates_every_combination_once() {
    let p = Corners(vec![
        Variable::levels(vec![1.0, 2.0]),
        Variable::integer(3, 5),
        Variable::levels(vec![0.0, 10.0]),
    ]);
    assert_eq!(grid_size(p.variables()), Some(12));
    let pop = enumerate_levels(&p, 100, true).unwrap();
    assert_eq!(pop.members.len(), 12);
    let mut xs: Vec<Vec<f64>> = pop.members.iter().map(|m| m.x.clone()).collect();
    xs.sort_by(|a, b| a.partial_cmp(b).unwrap());
    xs.dedup();
    assert_eq!(xs.len(), 12);
    // x1 = 5 violates the constraint: those 4 designs are ranked behind all feasible ones
    let infeasible: Vec<_> = pop.members.iter().filter(|m| !m.feasible()).collect();
    assert_eq!(infeasible.len(), 4);
    assert!(pop.members[..8].iter().all(|m| m.feasible()));
    // the front: min x0+x1 vs min x2−x0 → (1,3,0) gives (4,−1), (2,3,0) gives (5,−2)
    let front: Vec<Vec<f64>> = pop.pareto_front().iter().map(|m| m.x.clone()).collect();
    assert_eq!(front.len(), 2);
    assert!(front.contains(&vec![1.0, 3.0, 0.0]) && front.contains(&vec![2.0, 3.0, 0.0]));
    assert!(matches!(
        enumerate_levels(&p, 10, false),
        Err(OptimError::GridTooLarge { size: 12, .. })
    ));
}
