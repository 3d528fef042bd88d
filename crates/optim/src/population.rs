//! Evaluated designs and populations.

use crate::Problem;

/// One evaluated design.
#[derive(Debug, Clone, PartialEq)]
pub struct Individual {
    /// The design variables, in the caller's units (levels decoded).
    pub x: Vec<f64>,
    /// Objective values (minimised).
    pub f: Vec<f64>,
    /// Constraint values (`≤ 0` is satisfied).
    pub g: Vec<f64>,
    /// Total constraint violation `Σ max(0, g_j)`; infinite when an objective or constraint is NaN.
    pub violation: f64,
    /// Non-domination rank (0 = first front), under constraint domination.
    pub rank: usize,
    /// Crowding distance within its front (infinite at the front's extremes).
    pub crowding: f64,
    /// Search genes (level indices for Levels variables); internal to the search.
    pub(crate) genes: Vec<f64>,
}

impl Individual {
    /// True when every constraint is satisfied.
    pub fn feasible(&self) -> bool {
        self.violation == 0.0
    }

    /// Creates an unevaluated individual from repaired genes.
    pub(crate) fn from_genes<P: Problem + ?Sized>(problem: &P, genes: Vec<f64>) -> Self {
        let x = problem.variables().iter().zip(&genes).map(|(v, &g)| v.decode(g)).collect();
        Individual {
            x,
            f: vec![0.0; problem.n_obj()],
            g: vec![0.0; problem.n_con()],
            violation: 0.0,
            rank: 0,
            crowding: 0.0,
            genes,
        }
    }

    /// Evaluates the problem at `x` and sets `f`, `g` and `violation`.
    pub(crate) fn evaluate<P: Problem + ?Sized>(&mut self, problem: &P) {
        problem.evaluate(&self.x, &mut self.f, &mut self.g);
        let nan = self.f.iter().chain(&self.g).any(|v| v.is_nan());
        self.violation = if nan { f64::INFINITY } else { self.g.iter().map(|&g| g.max(0.0)).sum() };
    }
}

/// The result of a search: the members (for NSGA-II the final population, for enumeration
/// every grid point) with ranks and crowding distances set.
#[derive(Debug, Clone, PartialEq)]
pub struct Population {
    /// The members, sorted by rank, then by decreasing crowding distance.
    pub members: Vec<Individual>,
    /// Number of problem evaluations made.
    pub evaluations: usize,
    /// Number of generations run (0 for enumeration).
    pub generations: usize,
}

impl Population {
    /// The feasible members of the first front (the Pareto set found).
    pub fn pareto_front(&self) -> Vec<&Individual> {
        self.members.iter().filter(|m| m.rank == 0 && m.feasible()).collect()
    }

    /// Objective vectors of [`Population::pareto_front`].
    pub fn front_objectives(&self) -> Vec<Vec<f64>> {
        self.pareto_front().iter().map(|m| m.f.clone()).collect()
    }
}
