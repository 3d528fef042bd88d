//! Group statistics of a study, from its table's values: per subject × condition and per
//! condition (all subjects, subject `*`), the mean ± sample SD curve of each side's variable
//! over every cycle of the group's trials (each cycle one sample), and the mean ± SD over the
//! group's trials of each spatio-temporal parameter's per-trial mean. Welford's update keeps
//! the sums accurate over thousands of cycles.

use std::collections::BTreeMap;

use crate::trial_run::TrialRecord;

/// Running mean and sum of squared deviations (Welford).
#[derive(Debug, Clone, Default)]
struct Welford {
    n: usize,
    mean: f64,
    m2: f64,
}

impl Welford {
    fn push(&mut self, x: f64) {
        self.n += 1;
        let d = x - self.mean;
        self.mean += d / self.n as f64;
        self.m2 += d * (x - self.mean);
    }
    fn sd(&self) -> f64 {
        if self.n > 1 { (self.m2 / (self.n - 1) as f64).sqrt() } else { 0.0 }
    }
}

/// (subject or `*`, condition, side, variable, unit).
type CurveKey = (String, String, String, String, String);

/// The curves' accumulators: per key, 101 points, and the cycles and trials counted.
#[derive(Debug, Default)]
pub struct CurveStats {
    groups: BTreeMap<CurveKey, (Vec<Welford>, usize, usize, String)>,
}

/// One group mean ± SD curve.
#[derive(Debug, Clone, PartialEq)]
pub struct GroupCurve {
    /// Subject id, or `*` for every subject of the condition.
    pub subject: String,
    /// Condition.
    pub condition: String,
    /// `Left` or `Right`.
    pub side: String,
    /// Variable, e.g. `knee_flexion_r`.
    pub variable: String,
    /// Unit (deg, N m/kg, W/kg).
    pub unit: String,
    /// Mean at 0, 1, …, 100 % of the cycle [unit].
    pub mean: Vec<f64>,
    /// Sample SD over the cycles [unit] (0 for one cycle).
    pub sd: Vec<f64>,
    /// Cycles averaged.
    pub n_cycles: usize,
    /// Trials they come from.
    pub n_trials: usize,
}

impl CurveStats {
    /// Adds the rows of one trial's `rows.csv` (columns of [`crate::trial_run::TABLE_HEADER`]).
    pub fn add_rows(&mut self, rows: &str, source: &str) -> anyhow::Result<()> {
        for (k, line) in rows.lines().enumerate() {
            let f: Vec<&str> = line.split(',').collect();
            anyhow::ensure!(f.len() == 9, "{source}: line {}: 9 fields expected", k + 1);
            let (trial, subject, condition, side, variable, unit) =
                (f[0], f[1], f[2], f[3], f[5], f[6]);
            let percent: usize = f[7]
                .parse()
                .map_err(|_| anyhow::anyhow!("{source}: line {}: percent {:?}", k + 1, f[7]))?;
            let value: f64 = f[8]
                .parse()
                .map_err(|_| anyhow::anyhow!("{source}: line {}: value {:?}", k + 1, f[8]))?;
            anyhow::ensure!(percent <= 100, "{source}: line {}: percent {percent}", k + 1);
            for s in [subject, "*"] {
                let key = (s.into(), condition.into(), side.into(), variable.into(), unit.into());
                let g = self
                    .groups
                    .entry(key)
                    .or_insert_with(|| (vec![Welford::default(); 101], 0, 0, String::new()));
                g.0[percent].push(value);
                if percent == 0 {
                    g.1 += 1;
                    if g.3 != trial {
                        g.2 += 1;
                        g.3 = trial.to_string();
                    }
                }
            }
        }
        Ok(())
    }

    /// The group curves, sorted by subject (`*` first), condition, side, variable.
    pub fn curves(&self) -> Vec<GroupCurve> {
        self.groups
            .iter()
            .map(|((s, c, side, v, u), (w, nc, nt, _))| GroupCurve {
                subject: s.clone(),
                condition: c.clone(),
                side: side.clone(),
                variable: v.clone(),
                unit: u.clone(),
                mean: w.iter().map(|x| x.mean).collect(),
                sd: w.iter().map(Welford::sd).collect(),
                n_cycles: *nc,
                n_trials: *nt,
            })
            .collect()
    }
}

/// One group mean ± SD of a spatio-temporal parameter over trials.
#[derive(Debug, Clone, PartialEq)]
pub struct GroupParameter {
    /// Subject id, or `*`.
    pub subject: String,
    /// Condition.
    pub condition: String,
    /// `Left`, `Right` or `Both`.
    pub side: String,
    /// Name, e.g. `cadence`.
    pub quantity: String,
    /// Unit.
    pub unit: String,
    /// Mean of the trials' means [unit].
    pub mean: f64,
    /// Sample SD over the trials [unit].
    pub sd: f64,
    /// Trials with a finite value.
    pub n_trials: usize,
}

/// The spatio-temporal group means of the successful trials `records`.
pub fn group_parameters(records: &[&TrialRecord]) -> Vec<GroupParameter> {
    let mut g: BTreeMap<CurveKey, Welford> = BTreeMap::new();
    for r in records {
        for p in r.parameters.iter().filter(|p| p.mean.is_finite()) {
            for s in [r.subject.as_str(), "*"] {
                g.entry((
                    s.into(),
                    r.condition.clone(),
                    p.side.clone(),
                    p.quantity.clone(),
                    p.unit.clone(),
                ))
                .or_default()
                .push(p.mean);
            }
        }
    }
    g.into_iter()
        .map(|((subject, condition, side, quantity, unit), w)| GroupParameter {
            subject,
            condition,
            side,
            quantity,
            unit,
            mean: w.mean,
            sd: w.sd(),
            n_trials: w.n,
        })
        .collect()
}

#[cfg(test)]
#[path = "tests/group_unit.rs"]
mod tests;
