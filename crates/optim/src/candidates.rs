//! Candidate selection after a search, as ANSYS DesignXplorer's decision support does it:
//! constraints are strict (an infeasible design is never a candidate), and the feasible designs
//! are ranked by a weighted sum of their normalised distances to each objective's goal, the
//! weights set by importance. docs/theory/rsm-nsga2.md, Eq. (16).

/// What an objective asks of an output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ObjectiveKind {
    /// As small as possible.
    Minimize,
    /// As large as possible.
    Maximize,
    /// As close as possible to the target value.
    Seek(f64),
}

/// Relative importance of an objective (DesignXplorer's Higher / Default / Lower).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Importance {
    /// Weight 1.5.
    Higher,
    /// Weight 1.
    #[default]
    Default,
    /// Weight 0.5.
    Lower,
}

impl Importance {
    /// The weight in the candidate score.
    pub fn weight(self) -> f64 {
        match self {
            Importance::Higher => 1.5,
            Importance::Default => 1.0,
            Importance::Lower => 0.5,
        }
    }
}

/// One objective on column `column` of the value rows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Goal {
    /// Index of the output in each row.
    pub column: usize,
    /// Minimise, maximise or seek a target.
    pub kind: ObjectiveKind,
    /// Importance (weight).
    pub importance: Importance,
}

/// A selected candidate: its row index and score (0 = at every goal; lower is better).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ranked {
    /// Index into the rows given to [`select_candidates`].
    pub index: usize,
    /// Weighted mean normalised distance to the goals, in [0, 1] for Minimize/Maximize.
    pub score: f64,
}

/// Ranks the feasible rows and returns the best `n`, best first.
///
/// For each goal the output's range `[lo, hi]` is taken over all rows (feasible or not, as
/// DesignXplorer normalises by the range of all evaluated points), and a row's distance is
/// `(y − lo)/(hi − lo)` (Minimize), `(hi − y)/(hi − lo)` (Maximize) or `|y − t|/(hi − lo)`
/// (Seek t); the score is `Σ w_k d_k / Σ w_k`. Rows with equal output vectors (duplicates of a
/// design) count once; ties keep the order of the rows. With no goals the feasible rows are
/// returned in their order with score 0.
pub fn select_candidates<F: AsRef<[f64]>>(
    rows: &[F],
    feasible: &[bool],
    goals: &[Goal],
    n: usize,
) -> Vec<Ranked> {
    let ranges: Vec<(f64, f64)> = goals
        .iter()
        .map(|g| {
            rows.iter()
                .filter_map(|r| r.as_ref().get(g.column).copied())
                .filter(|v| v.is_finite())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)))
        })
        .collect();
    let wsum: f64 = goals.iter().map(|g| g.importance.weight()).sum();
    let mut scored: Vec<Ranked> = rows
        .iter()
        .enumerate()
        .filter(|(i, _)| feasible.get(*i).copied().unwrap_or(false))
        .filter_map(|(i, r)| {
            let r = r.as_ref();
            let mut s = 0.0;
            for (g, &(lo, hi)) in goals.iter().zip(&ranges) {
                let y = *r.get(g.column)?;
                if !y.is_finite() {
                    return None;
                }
                let span = if hi > lo { hi - lo } else { 1.0 };
                let d = match g.kind {
                    ObjectiveKind::Minimize => (y - lo) / span,
                    ObjectiveKind::Maximize => (hi - y) / span,
                    ObjectiveKind::Seek(t) => (y - t).abs() / span,
                };
                s += g.importance.weight() * d;
            }
            Some(Ranked { index: i, score: if wsum > 0.0 { s / wsum } else { 0.0 } })
        })
        .collect();
    scored.sort_by(|a, b| a.score.total_cmp(&b.score).then(a.index.cmp(&b.index)));
    let mut out: Vec<Ranked> = Vec::with_capacity(n);
    for c in scored {
        if out.len() == n {
            break;
        }
        if out.iter().any(|o| rows[o.index].as_ref() == rows[c.index].as_ref()) {
            continue;
        }
        out.push(c);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strict_constraints_and_weighted_goals() {
        // rows: (mass, stress)
        let rows =
            vec![vec![1.0, 10.0], vec![2.0, 0.0], vec![0.5, 20.0], vec![1.0, 10.0], vec![3.0, 5.0]];
        let feasible = vec![true, true, false, true, true];
        let min_mass =
            Goal { column: 0, kind: ObjectiveKind::Minimize, importance: Importance::Default };
        let c = select_candidates(&rows, &feasible, &[min_mass], 3);
        // row 2 is lightest but infeasible; row 3 duplicates row 0
        assert_eq!(c.iter().map(|r| r.index).collect::<Vec<_>>(), vec![0, 1, 4]);
        // mass range over all rows is [0.5, 3]: row 0 scores (1−0.5)/2.5 = 0.2
        assert!((c[0].score - 0.2).abs() < 1e-12);
        let seek =
            Goal { column: 1, kind: ObjectiveKind::Seek(0.0), importance: Importance::Higher };
        let c = select_candidates(&rows, &feasible, &[min_mass, seek], 1);
        // row 1: (1·0.6 + 1.5·0) / 2.5 = 0.24; row 0: (1·0.2 + 1.5·0.5)/2.5 = 0.38
        assert_eq!(c[0].index, 1);
        assert!((c[0].score - 0.24).abs() < 1e-12);
    }
}
