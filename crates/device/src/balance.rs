//! Balance-recovery analysis (seed 002 §III–IV): a recovery motion split into stages
//! (I beginning forward unbalance, II swing of the leg, III striding), and the peak joint
//! forces and moments of each stage (the paper finds the largest in stage II, the second
//! highest in stage III).

use crate::DeviceError;
use crate::actuator::check_time;
use crate::error::{check_finite, check_len};

/// Extremes of one series within one stage.
#[derive(Debug, Clone, PartialEq)]
pub struct StagePeak {
    /// Stage number, 1-based (stage k spans `boundaries[k−1]..=boundaries[k]`).
    pub stage: usize,
    /// The series' name (column).
    pub column: String,
    /// Stage start and end [s].
    pub span: (f64, f64),
    /// Largest value and its time [s].
    pub max: (f64, f64),
    /// Smallest value and its time [s].
    pub min: (f64, f64),
    /// Value of largest magnitude (signed) and its time [s].
    pub peak: (f64, f64),
}

/// Peaks per stage and series. `boundaries` (s, strictly increasing, at least two) delimit
/// the stages; a sample on a boundary belongs to both stages it separates. Every stage must
/// hold at least one sample. Results are stage-major, series in the given order.
pub fn stage_peaks(
    time: &[f64],
    series: &[(&str, &[f64])],
    boundaries: &[f64],
) -> Result<Vec<StagePeak>, DeviceError> {
    check_time(time, 1)?;
    for (name, x) in series {
        check_len(name, x, time.len())?;
        check_finite(name, x)?;
    }
    if boundaries.len() < 2
        || boundaries.iter().any(|b| !b.is_finite())
        || boundaries.windows(2).any(|w| w[1] <= w[0])
    {
        return Err(DeviceError::InvalidInput {
            what: format!("stage boundaries {boundaries:?}"),
            hint: "give at least two strictly increasing times, e.g. t0,t1,t2,t3 for three stages"
                .into(),
        });
    }
    let mut out = Vec::with_capacity((boundaries.len() - 1) * series.len());
    for (k, w) in boundaries.windows(2).enumerate() {
        let (t0, t1) = (w[0], w[1]);
        let idx: Vec<usize> = (0..time.len()).filter(|&i| time[i] >= t0 && time[i] <= t1).collect();
        if idx.is_empty() {
            return Err(DeviceError::TooFewSamples {
                found: 0,
                needed: 1,
                context: format!(", stage {} ({t0} s to {t1} s)", k + 1),
            });
        }
        for (name, x) in series {
            let pick = |better: &dyn Fn(f64, f64) -> bool| {
                idx.iter().fold((x[idx[0]], time[idx[0]]), |b, &i| {
                    if better(x[i], b.0) { (x[i], time[i]) } else { b }
                })
            };
            out.push(StagePeak {
                stage: k + 1,
                column: name.to_string(),
                span: (t0, t1),
                max: pick(&|a, b| a > b),
                min: pick(&|a, b| a < b),
                peak: pick(&|a, b| a.abs() > b.abs()),
            });
        }
    }
    Ok(out)
}
