//! Scatter partition by subtractive clustering (Chiu 1994), as MATLAB's genfis2: one rule per
//! cluster centre found in the joint input–output space, one membership function per input
//! and rule (docs/theory/anfis.md Eqs. 16–17).
//!
//! Data are scaled to the unit hypercube per column. Potential Pᵢ = Σₖ exp(−4‖xᵢ − xₖ‖²/r_a²);
//! after accepting a centre x* of potential P*, Pᵢ ← Pᵢ − P* exp(−4‖xᵢ − x*‖²/r_b²) with
//! r_b = 1.25 r_a. Accept while P* > 0.5 P₁; stop below 0.15 P₁; in between accept when
//! d_min/r_a + P*/P₁ ≥ 1. MF widths σⱼ = r_a (maxⱼ − minⱼ)/√8.

use super::data::Dataset;
use super::error::AnfisError;
use super::membership::{MembershipFunction, MfKind};
use super::model::{Anfis, InputVariable, Rule};

/// Cluster centres of `data` (inputs and output) in data units, each of length
/// `n_inputs + 1`, for radius `radius` (fraction of each column's range, 0 < r ≤ 1).
pub fn subtractive_centres(data: &Dataset, radius: f64) -> Result<Vec<Vec<f64>>, AnfisError> {
    if !(radius > 0.0 && radius <= 1.0) {
        return Err(AnfisError::Setting {
            name: "cluster radius",
            value: radius.to_string(),
            hint: "a fraction of the data range in (0, 1], typically 0.2–0.5",
        });
    }
    data.check_no_constant_column()?;
    let n = data.n_inputs();
    let d = n + 1;
    let p = data.n_samples();
    if p == 0 {
        return Err(AnfisError::Shape("no samples".into()));
    }
    // scale every column (inputs and output) to [0, 1]
    let mut lo = vec![f64::INFINITY; d];
    let mut hi = vec![f64::NEG_INFINITY; d];
    for (x, y) in data.rows() {
        for (k, v) in x.iter().chain(std::iter::once(&y)).enumerate() {
            if let (Some(l), Some(h)) = (lo.get_mut(k), hi.get_mut(k)) {
                *l = l.min(*v);
                *h = h.max(*v);
            }
        }
    }
    let span: Vec<f64> = lo.iter().zip(&hi).map(|(l, h)| if h > l { h - l } else { 1.0 }).collect();
    let mut z = Vec::with_capacity(p * d);
    for (x, y) in data.rows() {
        for (k, v) in x.iter().chain(std::iter::once(&y)).enumerate() {
            z.push((v - lo.get(k).copied().unwrap_or(0.0)) / span.get(k).copied().unwrap_or(1.0));
        }
    }
    let dist2 = |i: usize, k: usize| -> f64 {
        let (a, b) = (&z[i * d..i * d + d], &z[k * d..k * d + d]); // ok: i, k < p
        a.iter().zip(b).map(|(u, v)| (u - v) * (u - v)).sum()
    };
    let alpha = 4.0 / (radius * radius);
    let rb = 1.25 * radius;
    let beta = 4.0 / (rb * rb);
    let mut pot: Vec<f64> =
        (0..p).map(|i| (0..p).map(|k| (-alpha * dist2(i, k)).exp()).sum()).collect();
    let mut centres: Vec<usize> = Vec::new();
    let mut first = 0.0;
    while let Some((best, &pmax)) = pot.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)) {
        if centres.is_empty() {
            first = pmax;
        }
        if pmax <= 0.0 {
            break;
        }
        let accept = if pmax > 0.5 * first {
            true
        } else if pmax < 0.15 * first {
            break;
        } else {
            let dmin = centres.iter().map(|&c| dist2(best, c).sqrt()).fold(f64::INFINITY, f64::min);
            if dmin / radius + pmax / first >= 1.0 {
                true
            } else {
                // reject this point and try the next highest potential
                if let Some(v) = pot.get_mut(best) {
                    *v = 0.0;
                }
                false
            }
        };
        if accept {
            centres.push(best);
            for (i, v) in pot.iter_mut().enumerate() {
                *v -= pmax * (-beta * dist2(i, best)).exp();
            }
            if centres.len() >= p {
                break;
            }
        }
    }
    Ok(centres
        .iter()
        .map(|&c| {
            data.x()[c * n..c * n + n] // ok: c < p
                .iter()
                .copied()
                .chain(std::iter::once(data.y()[c])) // ok: c < p
                .collect()
        })
        .collect())
}

/// genfis2: a model with one rule per subtractive-clustering centre. Membership function k
/// of input j is centred at centre k's j-th coordinate with σⱼ = r_a (maxⱼ − minⱼ)/√8
/// (a bell gets the same half-width at μ = ½ and b = 2). Consequents are zero (train next).
pub fn genfis2(data: &Dataset, radius: f64, kind: MfKind) -> Result<Anfis, AnfisError> {
    let centres = subtractive_centres(data, radius)?;
    let n = data.n_inputs();
    let mut inputs = Vec::with_capacity(n);
    for j in 0..n {
        let (lo, hi) = data.column_range(j).unwrap_or((0.0, 1.0));
        let sigma = radius * (hi - lo) / 8f64.sqrt();
        let hw = sigma * (2.0 * std::f64::consts::LN_2).sqrt();
        let mfs = centres
            .iter()
            .map(|c| MembershipFunction::with_half_width(kind, c.get(j).copied().unwrap_or(lo), hw))
            .collect();
        inputs.push(InputVariable {
            name: data.input_names().get(j).cloned().unwrap_or_default(),
            range: [lo, hi],
            mfs,
        });
    }
    let rules = (0..centres.len())
        .map(|k| Rule { antecedent: vec![k; n], consequent: vec![0.0; n + 1] })
        .collect();
    Anfis::new(inputs, data.output_name().to_string(), rules)
}
