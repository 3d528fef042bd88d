//! The optimisation problem a caller hands to NSGA-II or to enumeration.

use crate::OptimError;

/// How a variable's value is restricted.
#[derive(Debug, Clone, PartialEq)]
pub enum VarKind {
    /// Any real value in `[lower, upper]`.
    Real,
    /// Whole numbers in `[lower, upper]` (NSGA-II rounds after crossover and mutation).
    Integer,
    /// Only the listed values (sorted ascending when validated); `lower`/`upper` are ignored
    /// and taken as the smallest and largest level. NSGA-II searches the level index.
    Levels(Vec<f64>),
}

/// One design variable: bounds (in the caller's units) and its kind.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// Real, integer or listed levels.
    pub kind: VarKind,
}

impl Variable {
    /// A real variable in `[lower, upper]`.
    pub fn real(lower: f64, upper: f64) -> Self {
        Variable { lower, upper, kind: VarKind::Real }
    }
    /// An integer variable in `[lower, upper]`.
    pub fn integer(lower: i64, upper: i64) -> Self {
        Variable { lower: lower as f64, upper: upper as f64, kind: VarKind::Integer }
    }
    /// A variable taking only the given levels.
    pub fn levels(mut levels: Vec<f64>) -> Self {
        levels.sort_by(f64::total_cmp);
        levels.dedup();
        let lower = levels.first().copied().unwrap_or(f64::NAN);
        let upper = levels.last().copied().unwrap_or(f64::NAN);
        Variable { lower, upper, kind: VarKind::Levels(levels) }
    }

    /// Checks bounds and levels; `index` is used in the error.
    pub fn validate(&self, index: usize) -> Result<(), OptimError> {
        let bad = |reason: &str| Err(OptimError::BadVariable { index, reason: reason.into() });
        match &self.kind {
            VarKind::Levels(l) => {
                if l.is_empty() {
                    return bad("no levels");
                }
                if l.iter().any(|v| !v.is_finite()) {
                    return bad("a level is not finite");
                }
                if l.windows(2).any(|w| w[0] >= w[1]) {
                    return bad(
                        "levels are not sorted and distinct (build them with Variable::levels)",
                    );
                }
            }
            VarKind::Real | VarKind::Integer => {
                if !(self.lower.is_finite() && self.upper.is_finite()) {
                    return bad("a bound is not finite");
                }
                if self.lower > self.upper {
                    return bad("lower bound above upper bound");
                }
                if self.kind == VarKind::Integer && self.lower.ceil() > self.upper.floor() {
                    return bad("no integer between the bounds");
                }
            }
        }
        Ok(())
    }

    /// Range of the search gene: the bounds for Real/Integer, `[0, levels−1]` for Levels.
    pub(crate) fn gene_range(&self) -> (f64, f64) {
        match &self.kind {
            VarKind::Levels(l) => (0.0, l.len().saturating_sub(1) as f64),
            VarKind::Integer => (self.lower.ceil(), self.upper.floor()),
            VarKind::Real => (self.lower, self.upper),
        }
    }

    /// Snaps a gene to its admissible set (rounding for Integer and Levels, clamping).
    pub(crate) fn repair_gene(&self, gene: f64) -> f64 {
        let (lo, hi) = self.gene_range();
        let g = if gene.is_nan() { lo } else { gene.clamp(lo, hi) };
        match self.kind {
            VarKind::Real => g,
            VarKind::Integer | VarKind::Levels(_) => g.round().clamp(lo, hi),
        }
    }

    /// The variable's value (caller's units) for a repaired gene.
    pub(crate) fn decode(&self, gene: f64) -> f64 {
        match &self.kind {
            VarKind::Levels(l) => {
                let i = gene.round().max(0.0) as usize;
                l.get(i.min(l.len().saturating_sub(1))).copied().unwrap_or(f64::NAN)
            }
            _ => gene,
        }
    }
}

/// A multi-objective problem: minimise `f(x)` (length [`Problem::n_obj`]) subject to
/// `g(x) ≤ 0` (length [`Problem::n_con`]), with `x` inside [`Problem::variables`].
///
/// `evaluate` is called from several threads at once (rayon) and must be a pure function
/// of `x`: the result of a run then depends only on the seed, not on the thread count.
/// A design that cannot be evaluated (e.g. a linkage that does not close) should return a
/// positive constraint value; NaN objectives or constraints make a design infeasible.
pub trait Problem: Sync {
    /// The design variables, in order.
    fn variables(&self) -> &[Variable];
    /// Number of objectives (all minimised; negate one to maximise it).
    fn n_obj(&self) -> usize;
    /// Number of inequality constraints `g_j(x) ≤ 0`.
    fn n_con(&self) -> usize {
        0
    }
    /// Writes the objectives into `f` (length `n_obj`) and the constraint values into `g`
    /// (length `n_con`) for the design `x` (length `variables().len()`, in the caller's units).
    fn evaluate(&self, x: &[f64], f: &mut [f64], g: &mut [f64]);
}

/// Validates a problem's declaration.
pub(crate) fn validate_generic<P: Problem + ?Sized>(problem: &P) -> Result<(), OptimError> {
    let vars = problem.variables();
    if vars.is_empty() || problem.n_obj() == 0 {
        return Err(OptimError::EmptyProblem { n_var: vars.len(), n_obj: problem.n_obj() });
    }
    vars.iter().enumerate().try_for_each(|(i, v)| v.validate(i))
}
