//! Exhaustive evaluation of a small grid of levels: the discrete mode. When each variable
//! takes only a few listed values (e.g. its two bounds, 2⁶ = 64 designs for six inputs, as the
//! MOGA of seed 003 §4.5 "converged after 64 evaluations, because all permutations have been
//! evaluated"), every combination is evaluated and the exact Pareto set is known.

use crate::OptimError;
use crate::nsga2::{evaluate_all, survive};
use crate::population::{Individual, Population};
use crate::problem::{self, Problem, VarKind, Variable};

/// Number of grid points of the discrete variables (saturating), or `None` when a variable is
/// continuous. Integer variables count every whole number between their bounds.
pub fn grid_size(vars: &[Variable]) -> Option<usize> {
    vars.iter().try_fold(1usize, |acc, v| level_count(v).map(|c| acc.saturating_mul(c)))
}

fn level_count(v: &Variable) -> Option<usize> {
    match &v.kind {
        VarKind::Real => None,
        VarKind::Levels(l) => Some(l.len()),
        VarKind::Integer => {
            let (lo, hi) = v.gene_range();
            Some(((hi - lo).max(-1.0) + 1.0).min(usize::MAX as f64) as usize)
        }
    }
}

/// Evaluates every combination of levels (at most `limit` of them; the ranking needs `limit²`
/// bytes, so keep it to a few thousand) and returns them all,
/// ranked by constrained non-dominated sorting and sorted by rank and crowding distance.
/// The first index varies slowest (row-major order) before sorting.
pub fn enumerate_levels<P: Problem + ?Sized>(
    problem: &P,
    limit: usize,
    parallel: bool,
) -> Result<Population, OptimError> {
    problem::validate_generic(problem)?;
    let vars = problem.variables();
    let counts: Vec<usize> = vars
        .iter()
        .enumerate()
        .map(|(i, v)| level_count(v).ok_or(OptimError::NotDiscrete { index: i }))
        .collect::<Result<_, _>>()?;
    let size = counts.iter().fold(1usize, |a, &c| a.saturating_mul(c));
    if size > limit {
        return Err(OptimError::GridTooLarge { size, limit });
    }
    let mut idx = vec![0usize; vars.len()];
    let mut members = Vec::with_capacity(size);
    for _ in 0..size {
        let genes = vars.iter().zip(&idx).map(|(v, &k)| v.gene_range().0 + k as f64).collect();
        members.push(Individual::from_genes(problem, genes));
        // mixed-radix increment, last variable fastest
        for j in (0..idx.len()).rev() {
            idx[j] += 1;
            if idx[j] < counts[j] {
                break;
            }
            idx[j] = 0;
        }
    }
    evaluate_all(problem, &mut members, parallel);
    survive(&mut members, size);
    Ok(Population { members, evaluations: size, generations: 0 })
}
