//! The study's tables, made from the committed output sets of its trials (in one output folder
//! or spread over the folders of shard runs): the study table `study.csv` (one row per trial ×
//! cycle × variable × point, in the study's trial order), `spatiotemporal.csv` (per trial),
//! `errors.csv` (the trials that failed, with their errors), the group statistics
//! (`group_curves.csv`, `group_spatiotemporal.csv`), the study report and `study.json`,
//! written together as the output set `study/` ([`exodyn_report::OutputSet::folder`]).
//!
//! Only committed sets whose input key is the trial's current key are used: a trial with none
//! is missing, one with another key is stale, and either stops the merge with the list.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use exodyn_report::{OutputSet, Provenance, read_committed};
use rayon::prelude::*;

use crate::group::{CurveStats, group_parameters};
use crate::hash::trial_key;
use crate::manifest::{Study, TrialJob};
use crate::trial_run::{ROWS, TABLE_HEADER, TrialRecord, committed_record, trial_dir};

/// A field of a CSV row, quoted when it has a comma, quote or line break.
pub(crate) fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// A failed trial of the study.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialError {
    /// Trial id.
    pub id: String,
    /// Subject.
    pub subject: String,
    /// Condition.
    pub condition: String,
    /// Trial file relative to the manifest.
    pub file: String,
    /// The error.
    pub error: String,
}

/// What the study tables hold.
#[derive(Debug, Clone)]
pub struct StudySummary {
    /// Trials in the study.
    pub trials: usize,
    /// Trials analysed (in the table).
    pub ok: usize,
    /// Trials that failed (in `errors.csv`).
    pub failed: Vec<TrialError>,
    /// Rows of the study table (without its header).
    pub rows: usize,
    /// Trials analysed with no complete cycle (none of their rows in the table).
    pub without_cycles: Vec<String>,
    /// The folder written (`OUT/study`).
    pub folder: PathBuf,
}

/// What the study's folders hold for one trial.
enum Found {
    /// An input cannot be read: the trial fails.
    Unreadable(String),
    /// No committed set with the current key (why).
    Missing(String),
    /// Analysed: its record, `rows.csv` text and that file's path.
    Ok(TrialRecord, String, String),
    /// Failed: its record with the error.
    Failed(TrialRecord),
}

/// The committed record of `job` with its current `key`, searched in `dirs` in order.
/// `Err` names why there is none: missing, or stale (another key).
fn find(job: &TrialJob, key: &str, dirs: &[PathBuf]) -> Result<(TrialRecord, PathBuf), String> {
    let mut stale = None;
    for d in dirs {
        let dir = trial_dir(d, &job.id);
        if let Some(r) = committed_record(&dir) {
            if r.key == key && r.id == job.id {
                return Ok((r, dir));
            }
            stale = Some(dir);
        }
    }
    Err(match stale {
        Some(dir) => format!(
            "{}: outputs in {} are of other inputs or settings (stale)",
            job.id,
            dir.display()
        ),
        None => format!("{}: no committed outputs", job.id),
    })
}

/// Builds the study's tables from the committed trial sets in `dirs` (read in parallel on the
/// current rayon pool) and writes them as
/// `out/study/` (replacing an earlier one). Errors, listing up to 10 trials, when a trial of
/// the study has no committed set with its current inputs in any of `dirs` (a shard not run,
/// a run interrupted): rerun `exodyn batch` (it resumes) or the missing shard.
pub fn write_study(study: &Study, dirs: &[PathBuf], out: &Path) -> anyhow::Result<StudySummary> {
    let jobs = study.jobs()?;
    let mut table = String::with_capacity(1 << 20);
    table.push_str(TABLE_HEADER);
    table.push('\n');
    let mut spatio = String::from("trial,subject,condition,side,quantity,unit,mean,n\n");
    let mut errors = String::from("trial,subject,condition,file,error\n");
    let (mut missing, mut failed, mut ok_records) = (Vec::new(), Vec::new(), Vec::new());
    let mut curves = CurveStats::default();
    let mut rows = 0usize;
    // each trial's key, committed set and rows, read in parallel; assembled in study order
    let found: Vec<anyhow::Result<Found>> = jobs
        .par_iter()
        .map(|job| -> anyhow::Result<Found> {
            let key = match trial_key(job, &study.dir) {
                Ok(k) => k,
                Err(e) => return Ok(Found::Unreadable(format!("{e:#}"))),
            };
            Ok(match find(job, &key, dirs) {
                Err(why) => Found::Missing(why),
                Ok((r, dir)) if r.status == "ok" => {
                    let bytes = read_committed(&dir, ROWS)?;
                    let text = String::from_utf8(bytes)
                        .map_err(|_| anyhow::anyhow!("{}: not UTF-8", dir.join(ROWS).display()))?;
                    Found::Ok(r, text, dir.join(ROWS).display().to_string())
                }
                Ok((r, _)) => Found::Failed(r),
            })
        })
        .collect();
    for (job, f) in jobs.iter().zip(found) {
        match f? {
            Found::Unreadable(error) => failed.push(TrialError {
                id: job.id.clone(),
                subject: job.subject.clone(),
                condition: job.condition.clone(),
                file: job.file.clone(),
                error,
            }),
            Found::Missing(why) => missing.push(why),
            Found::Ok(r, text, source) => {
                curves.add_rows(&text, &source)?;
                rows += text.lines().count();
                table.push_str(&text);
                for p in &r.parameters {
                    let _ = writeln!(
                        spatio,
                        "{},{},{},{},{},{},{:.6},{}",
                        r.id,
                        r.subject,
                        r.condition,
                        p.side,
                        p.quantity,
                        csv_field(&p.unit),
                        p.mean,
                        p.n
                    );
                }
                ok_records.push(r);
            }
            Found::Failed(r) => failed.push(TrialError {
                id: r.id,
                subject: r.subject,
                condition: r.condition,
                file: r.file,
                error: r.error.unwrap_or_default(),
            }),
        }
    }
    if !missing.is_empty() {
        let shown: Vec<_> = missing.iter().take(10).cloned().collect();
        anyhow::bail!(
            "{} of {} trials have no usable outputs in {}: {}{}; rerun `exodyn batch` (it resumes) or the missing shards",
            missing.len(),
            jobs.len(),
            dirs.iter().map(|d| d.display().to_string()).collect::<Vec<_>>().join(", "),
            shown.join("; "),
            if missing.len() > 10 { "; …" } else { "" }
        );
    }
    for e in &failed {
        let _ = writeln!(
            errors,
            "{},{},{},{},{}",
            e.id,
            e.subject,
            e.condition,
            csv_field(&e.file),
            csv_field(&e.error)
        );
    }
    let group_curves = curves.curves();
    let mut gc =
        String::from("subject,condition,side,variable,unit,percent,mean,sd,n_cycles,n_trials\n");
    for g in &group_curves {
        for i in 0..101 {
            let _ = writeln!(
                gc,
                "{},{},{},{},{},{i},{:.6},{:.6},{},{}",
                g.subject,
                g.condition,
                g.side,
                g.variable,
                g.unit,
                g.mean[i],
                g.sd[i],
                g.n_cycles,
                g.n_trials
            );
        }
    }
    let refs: Vec<&TrialRecord> = ok_records.iter().collect();
    let without_cycles: Vec<String> =
        ok_records.iter().filter(|r| r.cycles == 0).map(|r| r.id.clone()).collect();
    let params = group_parameters(&refs);
    let mut gs = String::from("subject,condition,side,quantity,unit,mean,sd,n_trials\n");
    for p in &params {
        let _ = writeln!(
            gs,
            "{},{},{},{},{},{:.6},{:.6},{}",
            p.subject,
            p.condition,
            p.side,
            p.quantity,
            csv_field(&p.unit),
            p.mean,
            p.sd,
            p.n_trials
        );
    }
    let prov = Provenance::for_this_run()
        .setting("study", &study.name)
        .setting("manifest", study.path.display())
        .unit("angles", "deg")
        .unit("moments", "N m/kg")
        .unit("powers", "W/kg")
        .convention("curves: per cycle, 101 points over 0-100 % of the gait cycle; group SD: sample SD over the group's cycles; spatio-temporal group SD: over the trials' means");
    let folder = out.join("study");
    let html = crate::report::study_report(
        study,
        &group_curves,
        &params,
        &failed,
        &without_cycles,
        jobs.len(),
        &prov,
    );
    let summary_json = serde_json::json!({
        "study": study.name,
        "trials": jobs.len(),
        "ok": ok_records.len(),
        "failed": failed.len(),
        "rows": rows,
        "trials_without_cycles": without_cycles,
        "files": ["study.csv", "spatiotemporal.csv", "errors.csv", "group_curves.csv", "group_spatiotemporal.csv", "report.html"],
        "provenance": prov,
    });
    std::fs::create_dir_all(out).map_err(|e| anyhow::anyhow!("creating {}: {e}", out.display()))?;
    let mut set = OutputSet::folder(&folder, true);
    set.add(folder.join("study.csv"), table)?;
    set.add(folder.join("spatiotemporal.csv"), spatio)?;
    set.add(folder.join("errors.csv"), errors)?;
    set.add(folder.join("group_curves.csv"), gc)?;
    set.add(folder.join("group_spatiotemporal.csv"), gs)?;
    set.add(folder.join("report.html"), html)?;
    set.add(folder.join("study.json"), serde_json::to_string_pretty(&summary_json)?)?;
    set.commit()?;
    Ok(StudySummary {
        trials: jobs.len(),
        ok: ok_records.len(),
        failed,
        rows,
        without_cycles,
        folder,
    })
}
