//! Pruning (seed 000 §4): find the two most similar membership functions of one input, merge
//! them, retrain, and repeat until the error rises beyond a tolerance.
//!
//! Similarity is Jaccard's on a grid over the input's data range (docs/theory/anfis.md
//! Eq. 15): S(A, B) = Σₖ min(μ_A(xₖ), μ_B(xₖ)) / Σₖ max(μ_A(xₖ), μ_B(xₖ)) (Setnes et al. 1998).
//! The merged function averages centres, widths and slopes. Rules that become identical in
//! their antecedents are merged into one (consequents averaged, then re-estimated by training).

use super::data::Dataset;
use super::error::AnfisError;
use super::membership::MembershipFunction;
use super::model::Anfis;
use super::train::{TrainOptions, train};
use serde::{Deserialize, Serialize};

/// Settings of [`prune`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PruneOptions {
    /// Only pairs at least this similar (Jaccard, 0–1) are merged.
    pub min_similarity: f64,
    /// Stop when the error (checking RMSE, or training RMSE without checking data) after
    /// retraining exceeds the unpruned model's by more than this fraction (0.1 = 10 %).
    pub tolerance: f64,
    /// Grid points over the input range for the similarity.
    pub grid_points: usize,
}

impl Default for PruneOptions {
    fn default() -> Self {
        PruneOptions { min_similarity: 0.3, tolerance: 0.1, grid_points: 201 }
    }
}

/// One accepted (or the final rejected) merge.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PruneStep {
    /// Input whose membership functions were merged.
    pub input: String,
    /// 0-based indices of the two MFs before the merge.
    pub merged: [usize; 2],
    /// Their Jaccard similarity.
    pub similarity: f64,
    /// Rules after the merge.
    pub rules: usize,
    /// Error after retraining, output unit.
    pub error: f64,
    /// Whether the merge was kept (the last step is the rejected one, if any).
    pub accepted: bool,
}

/// Jaccard similarity of two membership functions on `points` grid points over `[lo, hi]`.
pub fn jaccard(
    a: &MembershipFunction,
    b: &MembershipFunction,
    lo: f64,
    hi: f64,
    points: usize,
) -> f64 {
    let n = points.max(2);
    let (mut num, mut den) = (0.0, 0.0);
    for k in 0..n {
        let x = lo + (hi - lo) * k as f64 / (n - 1) as f64;
        let (ma, mb) = (a.eval(x), b.eval(x));
        num += ma.min(mb);
        den += ma.max(mb);
    }
    if den > 0.0 { num / den } else { 0.0 }
}

/// The most similar pair of MFs of one input over all inputs: (input, i, j, similarity).
pub fn most_similar_pair(model: &Anfis, grid_points: usize) -> Option<(usize, usize, usize, f64)> {
    let mut best: Option<(usize, usize, usize, f64)> = None;
    for (j, inp) in model.inputs().iter().enumerate() {
        let [lo, hi] = inp.range;
        for a in 0..inp.mfs.len() {
            for b in a + 1..inp.mfs.len() {
                if let (Some(ma), Some(mb)) = (inp.mfs.get(a), inp.mfs.get(b)) {
                    let s = jaccard(ma, mb, lo, hi, grid_points);
                    if best.is_none_or(|(_, _, _, bs)| s > bs) {
                        best = Some((j, a, b, s));
                    }
                }
            }
        }
    }
    best
}

/// Merges MFs `a` < `b` of input `j` into one (parameters averaged; the result takes index
/// `a`, indices above `b` shift down) and merges rules whose antecedents became equal.
pub fn merge(model: &Anfis, j: usize, a: usize, b: usize) -> Result<Anfis, AnfisError> {
    let mut m = model.clone();
    let (inputs, rules) = m.parts_mut();
    let inp =
        inputs.get_mut(j).ok_or_else(|| AnfisError::InvalidModel(format!("no input {}", j + 1)))?;
    let (a, b) = (a.min(b), a.max(b));
    let (Some(ma), Some(mb)) = (inp.mfs.get(a).copied(), inp.mfs.get(b).copied()) else {
        return Err(AnfisError::InvalidModel(format!("input '{}' has no MF {}", inp.name, b + 1)));
    };
    if a == b {
        return Err(AnfisError::InvalidModel(
            "cannot merge a membership function with itself".into(),
        ));
    }
    let merged = match (ma, mb) {
        (
            MembershipFunction::Bell { a: a1, b: b1, c: c1 },
            MembershipFunction::Bell { a: a2, b: b2, c: c2 },
        ) => {
            MembershipFunction::Bell { a: 0.5 * (a1 + a2), b: 0.5 * (b1 + b2), c: 0.5 * (c1 + c2) }
        }
        (
            MembershipFunction::Gaussian { c: c1, sigma: s1 },
            MembershipFunction::Gaussian { c: c2, sigma: s2 },
        ) => MembershipFunction::Gaussian { c: 0.5 * (c1 + c2), sigma: 0.5 * (s1 + s2) },
        _ => {
            return Err(AnfisError::InvalidModel(
                "cannot merge membership functions of different kinds".into(),
            ));
        }
    };
    if let Some(slot) = inp.mfs.get_mut(a) {
        *slot = merged;
    }
    inp.mfs.remove(b);
    for rule in rules.iter_mut() {
        if let Some(m) = rule.antecedent.get_mut(j) {
            if *m == b {
                *m = a;
            } else if *m > b {
                *m -= 1;
            }
        }
    }
    // merge rules with equal antecedents: first occurrence kept, consequents averaged
    let mut kept: Vec<(super::model::Rule, usize)> = Vec::with_capacity(rules.len());
    for rule in rules.drain(..) {
        if let Some((k, n)) = kept.iter_mut().find(|(k, _)| k.antecedent == rule.antecedent) {
            for (c, v) in k.consequent.iter_mut().zip(&rule.consequent) {
                *c = (*c * *n as f64 + v) / (*n as f64 + 1.0);
            }
            *n += 1;
        } else {
            kept.push((rule, 1));
        }
    }
    rules.extend(kept.into_iter().map(|(r, _)| r));
    m.refresh();
    Anfis::new(m.inputs().to_vec(), m.output().to_string(), m.rules().to_vec())
}

/// Prunes a trained `model` in place: merge the most similar pair, retrain with `train_opts`,
/// keep the merge while the error stays within `(1 + tolerance)` × the unpruned error.
/// Returns the log of merges tried (the last may be the rejected one).
pub fn prune(
    model: &mut Anfis,
    train_data: &Dataset,
    check: Option<&Dataset>,
    train_opts: &TrainOptions,
    opts: &PruneOptions,
) -> Result<Vec<PruneStep>, AnfisError> {
    if !(opts.tolerance >= 0.0 && (0.0..=1.0).contains(&opts.min_similarity)) {
        return Err(AnfisError::Setting {
            name: "prune tolerance/min_similarity",
            value: format!("{}/{}", opts.tolerance, opts.min_similarity),
            hint: "tolerance ≥ 0 and similarity in [0, 1]",
        });
    }
    let score = |m: &Anfis| match check {
        Some(c) => m.rmse(c),
        None => m.rmse(train_data),
    };
    let limit = score(model) * (1.0 + opts.tolerance);
    let mut log = Vec::new();
    while let Some((j, a, b, s)) = most_similar_pair(model, opts.grid_points) {
        if s < opts.min_similarity {
            break;
        }
        let mut cand = merge(model, j, a, b)?;
        train(&mut cand, train_data, check, train_opts)?;
        let e = score(&cand);
        let accepted = e.is_finite() && e <= limit;
        log.push(PruneStep {
            input: model.inputs().get(j).map(|i| i.name.clone()).unwrap_or_default(),
            merged: [a, b],
            similarity: s,
            rules: cand.n_rules(),
            error: e,
            accepted,
        });
        if !accepted {
            break;
        }
        *model = cand;
    }
    Ok(log)
}
