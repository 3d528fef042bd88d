//! Reading an `exodyn analyze` output folder for the analyses that take one (`--analysis DIR`
//! of `exodyn device`): the one place that knows the folder's layout ([`read_analysis`]), so a
//! change of how analyze writes its folder is adapted here alone.
//!
//! Layout read: `kinematics.sto` (joint angles, `inDegrees` in its header), `moments.sto`
//! (internal joint moments [N m], NaN where the kinetics are unknown), `gait.json` (the cycles,
//! in the trial's time as the STO files; a `gait.json` of an older exodyn, whose times start at
//! the first frame, is moved to the STO files' time base). The folder must be a committed
//! output set (`exodyn_report::check_committed`).

use anyhow::Context;
use std::path::{Path, PathBuf};

/// One gait cycle of an analysis [s, trial time].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnalysisCycle {
    /// `true` for the left side.
    pub left: bool,
    /// Opening foot strike.
    pub start: f64,
    /// Closing foot strike.
    pub end: f64,
}

/// What an analyze folder holds.
#[derive(Debug, Clone)]
pub struct AnalysisFolder {
    /// The folder.
    pub dir: PathBuf,
    /// `kinematics.sto` (path, table), when written.
    pub kinematics: Option<(PathBuf, exodyn_mocap::Table)>,
    /// `moments.sto`, when written (the trial had kinetics).
    pub moments: Option<(PathBuf, exodyn_mocap::Table)>,
    /// The cycles of both sides, gait.json order.
    pub cycles: Vec<AnalysisCycle>,
    /// `gait.json`'s path.
    pub gait: PathBuf,
}

impl AnalysisFolder {
    /// The cycles of one side, in order (cycle N is `side_cycles(..)[N - 1]`).
    pub fn side_cycles(&self, left: bool) -> Vec<AnalysisCycle> {
        self.cycles.iter().copied().filter(|c| c.left == left).collect()
    }
}

/// Reads `dir` (module docs). Errors name the file and what to do.
pub fn read_analysis(dir: &Path) -> anyhow::Result<AnalysisFolder> {
    anyhow::ensure!(
        dir.is_dir(),
        "--analysis {}: not a folder (hint: give the -o folder of `exodyn analyze`)",
        dir.display()
    );
    // only a committed output set (its manifest matches every file) is trusted: a folder a
    // killed run left, or one edited since, is refused (docs/reliability.md)
    exodyn_report::check_committed(dir).with_context(|| {
        format!(
            "--analysis {}: not a complete exodyn analyze output (rerun exodyn analyze)",
            dir.display()
        )
    })?;
    let read = |name: &str| -> anyhow::Result<Option<(PathBuf, exodyn_mocap::Table)>> {
        let p = dir.join(name);
        if !p.is_file() {
            return Ok(None);
        }
        let t = exodyn_mocap::read_table(&p).with_context(|| format!("reading {}", p.display()))?;
        Ok(Some((p, t)))
    };
    let kinematics = read("kinematics.sto")?;
    let moments = read("moments.sto")?;
    let gait = dir.join("gait.json");
    let text = std::fs::read_to_string(&gait).with_context(|| {
        format!(
            "{}: cannot read (hint: is {} an `exodyn analyze` output folder?)",
            gait.display(),
            dir.display()
        )
    })?;
    let doc: serde_json::Value = serde_json::from_str(&text)
        .with_context(|| format!("{}: not JSON (hint: rerun `exodyn analyze`)", gait.display()))?;
    let g = &doc["gait"];
    // Older gait.json: times from the first frame; move them to the STO files' time.
    let shift = match g.get("first_frame_time_s") {
        Some(_) => 0.0,
        None => kinematics.as_ref().and_then(|k| k.1.time.first().copied()).unwrap_or(0.0),
    };
    let mut cycles = Vec::new();
    for (k, c) in g["cycles"].as_array().map(Vec::as_slice).unwrap_or_default().iter().enumerate() {
        let side = c["side"].as_str().unwrap_or_default();
        let (Some(start), Some(end)) = (c["start"].as_f64(), c["end"].as_f64()) else {
            anyhow::bail!("{}: gait.cycles[{k}] has no start/end times", gait.display());
        };
        anyhow::ensure!(
            side == "Left" || side == "Right",
            "{}: gait.cycles[{k}].side is `{side}` (Left or Right expected)",
            gait.display()
        );
        cycles.push(AnalysisCycle { left: side == "Left", start: start + shift, end: end + shift });
    }
    Ok(AnalysisFolder { dir: dir.to_path_buf(), kinematics, moments, cycles, gait })
}
