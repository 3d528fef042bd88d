//! Grid partition (MATLAB genfis1; anfis-toolbox "grid"): n membership functions per input
//! spread evenly over the data range, one rule per combination (Πⱼ nⱼ rules).

use super::data::Dataset;
use super::error::AnfisError;
use super::membership::{MembershipFunction, MfKind};
use super::model::{Anfis, InputVariable, Rule};
use serde::{Deserialize, Serialize};

/// Settings of [`grid_partition`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GridOptions {
    /// Membership-function family.
    pub kind: MfKind,
    /// Fraction of the data range added on each side before placing centres (0.1 = 10 %).
    pub margin: f64,
    /// Overlap of neighbours: half-width = spacing · (1 + overlap) / 2, so 0 puts μ = 1/2
    /// midway between centres (genfis1) and 0.5 is anfis-toolbox's default.
    pub overlap: f64,
}

impl Default for GridOptions {
    fn default() -> Self {
        GridOptions { kind: MfKind::Bell, margin: 0.1, overlap: 0.5 }
    }
}

/// A model with `n_mfs[j]` membership functions on input j (a single value applies to all
/// inputs), centres evenly spaced over the padded data range, and zero consequents (train
/// it next). Rules enumerate all combinations, the last input varying fastest.
///
/// Errors: a constant input column, zero MFs, more rules than samples allow for least
/// squares (reported by training), a rule count above 100 000.
pub fn grid_partition(
    data: &Dataset,
    n_mfs: &[usize],
    opts: &GridOptions,
) -> Result<Anfis, AnfisError> {
    data.check_no_constant_column()?;
    let n = data.n_inputs();
    let counts: Vec<usize> = match n_mfs {
        [one] => vec![*one; n],
        v if v.len() == n => v.to_vec(),
        v => {
            return Err(AnfisError::Shape(format!(
                "{} membership-function counts for {} inputs",
                v.len(),
                n
            )));
        }
    };
    if let Some(&c) = counts.iter().find(|&&c| c == 0) {
        return Err(AnfisError::Setting {
            name: "mfs",
            value: c.to_string(),
            hint: "at least 1 membership function per input",
        });
    }
    if !(opts.margin >= 0.0 && opts.margin.is_finite() && opts.overlap > -1.0) {
        return Err(AnfisError::Setting {
            name: "grid margin/overlap",
            value: format!("{}/{}", opts.margin, opts.overlap),
            hint: "margin ≥ 0 and overlap > −1",
        });
    }
    let n_rules = counts.iter().try_fold(1usize, |acc, &c| acc.checked_mul(c));
    let n_rules = match n_rules {
        Some(r) if r <= 100_000 => r,
        _ => {
            return Err(AnfisError::Setting {
                name: "mfs",
                value: format!("{counts:?}"),
                hint: "the grid would have more than 100 000 rules; use fewer MFs or clustering",
            });
        }
    };
    let mut inputs = Vec::with_capacity(n);
    for (j, &nm) in counts.iter().enumerate() {
        let (lo, hi) = data.column_range(j).unwrap_or((0.0, 1.0));
        let pad = (hi - lo) * opts.margin;
        let (a, b) = (lo - pad, hi + pad);
        let mfs = if nm == 1 {
            vec![MembershipFunction::with_half_width(opts.kind, 0.5 * (a + b), 0.5 * (b - a))]
        } else {
            let spacing = (b - a) / (nm - 1) as f64;
            let hw = spacing * (1.0 + opts.overlap) / 2.0;
            (0..nm)
                .map(|k| MembershipFunction::with_half_width(opts.kind, a + spacing * k as f64, hw))
                .collect()
        };
        inputs.push(InputVariable {
            name: data.input_names().get(j).cloned().unwrap_or_default(),
            range: [lo, hi],
            mfs,
        });
    }
    let mut rules = Vec::with_capacity(n_rules);
    let mut idx = vec![0usize; n];
    for _ in 0..n_rules {
        rules.push(Rule { antecedent: idx.clone(), consequent: vec![0.0; n + 1] });
        // odometer increment, last input fastest
        for j in (0..n).rev() {
            let c = counts.get(j).copied().unwrap_or(1);
            if let Some(v) = idx.get_mut(j) {
                *v += 1;
                if *v < c {
                    break;
                }
                *v = 0;
            }
        }
    }
    Anfis::new(inputs, data.output_name().to_string(), rules)
}
