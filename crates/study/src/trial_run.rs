//! One trial of a study: analysed by [`exodyn_pipeline::analyze::analyze`] and written as a
//! crash-consistent output set `trials/SUBJECT/STEM/` ([`exodyn_report::OutputSet::folder`]):
//! the analysis's files, `rows.csv` (the trial's rows of the study table: one per cycle ×
//! variable × point) and `trial.json` ([`TrialRecord`]: who, which condition, the input key,
//! the status and spatio-temporal means). A failed trial's set has `trial.json` alone, with
//! the error. [`committed_record`] trusts a folder only when its commit manifest checks out.

use std::path::{Path, PathBuf};

use exodyn_pipeline::analyze::{Analysis, analyze};
use exodyn_report::{OutputSet, check_committed, read_committed};
use serde::{Deserialize, Serialize};

use crate::manifest::TrialJob;

/// Per-trial record file name in its output set.
pub const RECORD: &str = "trial.json";
/// Per-trial study-table rows (no header) in its output set.
pub const ROWS: &str = "rows.csv";

/// Header of the study table (and the columns of every `rows.csv`).
pub const TABLE_HEADER: &str = "trial,subject,condition,side,cycle,variable,unit,percent,value";

/// One spatio-temporal parameter of a trial: the mean over its cycles.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Parameter {
    /// `Left`, `Right` or `Both`.
    pub side: String,
    /// Name, e.g. `cadence`.
    pub quantity: String,
    /// Unit, e.g. `steps/min`.
    pub unit: String,
    /// Mean over the trial's cycles [unit].
    pub mean: f64,
    /// Number of cycles with a value.
    pub n: usize,
}

/// What a trial's output set records about it (`trial.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrialRecord {
    /// Trial id (`SUBJECT/STEM`).
    pub id: String,
    /// Subject id.
    pub subject: String,
    /// Condition.
    pub condition: String,
    /// Trial file relative to the manifest's folder.
    pub file: String,
    /// The input key ([`crate::hash::trial_key`]) the outputs were made from.
    pub key: String,
    /// `ok` or `failed`.
    pub status: String,
    /// The error of a failed trial (the whole chain of causes).
    pub error: Option<String>,
    /// Complete cycles in the study table (left + right).
    pub cycles: usize,
    /// Spatio-temporal means.
    pub parameters: Vec<Parameter>,
}

/// What happened to a trial in a run.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Its committed outputs match its key: not analysed again.
    Skipped,
    /// Analysed and written.
    Done,
    /// Analysis failed (the error is in its `trial.json`).
    Failed(String),
}

/// The trial's output folder below the study output folder `out`.
pub fn trial_dir(out: &Path, id: &str) -> PathBuf {
    id.split('/').fold(out.join("trials"), |p, c| p.join(c))
}

/// The record of the committed set in `dir` (every file checked against its manifest), or
/// `None` when there is no committed set there.
pub fn committed_record(dir: &Path) -> Option<TrialRecord> {
    check_committed(dir).ok()?;
    let bytes = read_committed(dir, RECORD).ok()?;
    serde_json::from_slice(&bytes).ok()
}

/// A number as the study table writes it: 6 decimals (as `cycles.csv`).
fn fmt6(v: f64) -> String {
    format!("{v:.6}")
}

/// The trial's rows of the study table: for each per-cycle curve of the analysis, each of its
/// side's complete cycles (numbered 1, 2, … in time order among those with every value finite,
/// the cycles `cycles.csv` averages) at 0–100 % in 101 points, in the units of `cycles.csv`
/// (angles deg, moments N·m/kg in `cycles.csv`'s sign convention, powers W/kg), from the
/// full-precision time series.
pub fn table_rows(job: &TrialJob, a: &Analysis) -> anyhow::Result<(String, usize)> {
    let mut rows = String::new();
    let mut sides_cycles = [0usize; 2];
    for c in &a.cycles {
        let (file, scale) = match c.unit {
            "deg" => ("kinematics.sto", 1.0),
            // moments in the sign convention of `cycles.csv` (clinical by default; moments.sto
            // keeps OpenSim's)
            "N m/kg" => (
                "moments.sto",
                job.options.moment_convention.factor(&c.variable) / job.options.mass,
            ),
            "W/kg" => ("powers.sto", 1.0 / job.options.mass),
            other => {
                anyhow::bail!("curve {} has unit {other}, not one of the study table's", c.variable)
            }
        };
        let table = a
            .table(file)
            .ok_or_else(|| anyhow::anyhow!("the analysis has no {file} for {}", c.variable))?;
        let values = table
            .column_by_name(&c.variable)
            .ok_or_else(|| anyhow::anyhow!("{file} has no column {}", c.variable))?;
        let n = values.len();
        // the trial's frame rate, from the series' evenly spaced times
        anyhow::ensure!(table.time.len() > 1, "{file} has fewer than 2 rows");
        let rate = (n - 1) as f64 / (table.time[n - 1] - table.time[0]);
        let mut k = 0usize;
        for cyc in a.report.cycles.iter().filter(|x| x.side == c.side) {
            let (lo, hi) = (
                (cyc.start * rate).round() as usize,
                ((cyc.end * rate).round() as usize).min(n.saturating_sub(1)),
            );
            let Some(seg) = values.get(lo..=hi) else { continue };
            if seg.len() < 3 || !seg.iter().all(|v| v.is_finite()) {
                continue;
            }
            let Ok(curve) = exodyn_signal::normalize_cycle(seg, 101) else { continue };
            k += 1;
            for (i, v) in curve.iter().enumerate() {
                rows.push_str(&format!(
                    "{},{},{},{},{k},{},{},{i},{}\n",
                    job.id,
                    job.subject,
                    job.condition,
                    c.side.name(),
                    c.variable,
                    c.unit,
                    fmt6(v * scale)
                ));
            }
        }
        anyhow::ensure!(
            k == c.n_cycles,
            "{}: {} cycles of {} in the time series, the analysis averaged {}",
            job.id,
            k,
            c.variable,
            c.n_cycles
        );
        let s = usize::from(c.side.name() == "Right");
        sides_cycles[s] = sides_cycles[s].max(k);
    }
    Ok((rows, sides_cycles[0] + sides_cycles[1]))
}

/// Analyses `job` and writes its output set below `out` (replacing an older set of the trial),
/// with `key` its input key. A failed analysis writes a set with its error record instead and
/// returns [`Outcome::Failed`]; an error is returned only when the outputs cannot be written.
pub fn run_trial(job: &TrialJob, key: &str, out: &Path) -> anyhow::Result<Outcome> {
    let dir = trial_dir(out, &job.id);
    if let Some(parent) = dir.parent() {
        std::fs::create_dir_all(parent)
            .map_err(|e| anyhow::anyhow!("creating {}: {e}", parent.display()))?;
    }
    let mut record = TrialRecord {
        id: job.id.clone(),
        subject: job.subject.clone(),
        condition: job.condition.clone(),
        file: job.file.clone(),
        key: key.to_string(),
        status: "ok".into(),
        error: None,
        cycles: 0,
        parameters: Vec::new(),
    };
    // A panic in the analysis is a bug, but it must not stop the study: it fails this trial.
    let result = std::panic::catch_unwind(|| -> anyhow::Result<(Analysis, String, usize)> {
        let a = analyze(&job.options)?;
        let (rows, cycles) = table_rows(job, &a)?;
        Ok((a, rows, cycles))
    })
    .unwrap_or_else(|_| Err(anyhow::anyhow!("internal error: the analysis panicked")));
    let (mut set, outcome) = match result {
        Ok((a, rows, cycles)) => {
            record.cycles = cycles;
            record.parameters = a
                .report
                .summary
                .iter()
                .map(|r| Parameter {
                    side: r.side.clone(),
                    quantity: r.quantity.clone(),
                    unit: r.unit.clone(),
                    mean: r.mean,
                    n: r.n,
                })
                .collect();
            let mut set = a.output_set(&dir, true)?;
            set.add(dir.join(ROWS), rows)?;
            (set, Outcome::Done)
        }
        Err(e) => {
            let why = format!("{e:#}");
            record.status = "failed".into();
            record.error = Some(why.clone());
            (OutputSet::folder(&dir, true), Outcome::Failed(why))
        }
    };
    set.add(dir.join(RECORD), serde_json::to_string_pretty(&record)?)?;
    set.commit()?;
    Ok(outcome)
}
