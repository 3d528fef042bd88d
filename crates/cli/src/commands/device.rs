//! `exodyn device <passive|uncertainty|actuator|prosthesis|balance>`: assistive-device
//! requirements from joint angles and moments (seeds 000, 002, 004; docs/theory/device.md).
//!
//! Inputs are tables (CSV with `time` first, or OpenSim STO/MOT; columns matched by name), an
//! `exodyn analyze` output folder (`--analysis DIR` with `--side`; `commands::analysis_input`)
//! or, for `uncertainty`, an `exodyn dyn` states CSV or a coordinates STO/MOT. Angles carry
//! their unit: an STO/MOT file's `inDegrees=yes|no` header decides, a CSV is in rad unless
//! `--degrees`; everything is converted to SI before the analysis. A window (`--start/--end` in
//! the input's own time, `--cycle N` or `--mean-cycle` of an analysis) selects the samples;
//! kinetics unknown inside it are an error naming the cycles that have them. Outputs are CSV
//! with a provenance sidecar `<output>.json`; a summary goes to stdout.

use super::analysis_input::{AnalysisCycle, AnalysisFolder, read_analysis};
use super::r#dyn::{States, load_model};
use crate::exit::UsageError;
use anyhow::{Context, bail};
use exodyn_device::actuator::requirements;
use exodyn_device::attachment_pareto::pareto;
use exodyn_device::attachment_search::{Objective, PointBox, SearchOptions, search};
use exodyn_device::balance::stage_peaks;
use exodyn_device::passive::{
    SagittalAngles, SagittalJoint, anderson_pandy, riener_edrich_1999, seed000_table1,
};
use exodyn_device::prosthesis::{KneeActuatorGeometry, plan};
use exodyn_device::uncertainty::uncertainty_bands;
use exodyn_mocap::Table;
use exodyn_model::SegmentId;
use exodyn_report::Provenance;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Arguments of `exodyn device`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// What to compute.
    #[command(subcommand)]
    pub command: DeviceCommand,
}

/// The device analyses.
#[derive(clap::Subcommand, Debug)]
pub enum DeviceCommand {
    /// Passive joint moments of hip, knee and ankle from their angles (seed 000 Eq. 4).
    Passive(PassiveArgs),
    /// Joint-torque bands from segment mass/inertia uncertainty and correction factors (seed 000 Eq. 8).
    Uncertainty(UncertaintyArgs),
    /// Actuator requirements per joint: peak/RMS torque, speed, power, work, torque–speed envelope.
    Actuator(ActuatorArgs),
    /// Knee linear actuator of a prosthesis: length, velocity, force, stroke check (seed 004).
    Prosthesis(ProsthesisArgs),
    /// Peak joint forces/moments per stage of a balance-recovery motion (seed 002).
    Balance(BalanceArgs),
}

/// The passive-moment model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum PassiveForm {
    /// Seed 000 Eq. 4 with Riener & Edrich (1999) coefficients (double exponential, knee
    /// hyper-extension term; each moment depends on the adjacent joints' angles).
    RienerEdrich,
    /// Anderson–Pandy exponential joint limits (3dpredictsim coefficients).
    AndersonPandy,
    /// Seed 000 Table 1 spring-damper, T = k θ + c θ̇ (the torque to move against it; θ̇ by
    /// finite differences).
    Table1,
}

/// Where a device command's series come from (`--input` or `--analysis`) and which samples.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct WindowArgs {
    /// An `exodyn analyze` output folder instead of --input: angles from its kinematics.sto,
    /// moments from moments.sto, cycles from gait.json; a joint NAME is read from the columns
    /// `NAME_<side>` and `NAME_<side>_moment`.
    #[arg(long, conflicts_with = "input")]
    pub analysis: Option<PathBuf>,
    /// Side of the joint in --analysis: l or r.
    #[arg(long, value_parser = ["l", "r", "left", "right"])]
    pub side: Option<String>,
    /// Only the N-th gait cycle of --side (1-based, gait.json order); needs --analysis.
    #[arg(long, conflicts_with_all = ["mean_cycle", "start", "end"])]
    pub cycle: Option<usize>,
    /// The mean cycle of --side (needs --analysis): every cycle whose needed values are all
    /// known, normalised to 101 points (0..100 %), mean and SD across them; time = percent x
    /// the mean cycle duration [s].
    #[arg(long, conflicts_with_all = ["start", "end"])]
    pub mean_cycle: bool,
    /// Window start [s], in the input's own time (for analyze outputs: the trial's time).
    #[arg(long, allow_hyphen_values = true)]
    pub start: Option<f64>,
    /// Window end [s], in the input's own time.
    #[arg(long, allow_hyphen_values = true)]
    pub end: Option<f64>,
}

/// Arguments of `exodyn device passive`.
#[derive(clap::Args, Debug)]
pub struct PassiveArgs {
    /// Input table (CSV with `time` first, STO or MOT) holding the three joint angles.
    #[arg(short, long, required_unless_present = "analysis")]
    pub input: Option<PathBuf>,
    /// Analysis folder and window.
    #[command(flatten)]
    pub window: WindowArgs,
    /// Output CSV: time, hip_passive_moment, knee_passive_moment, ankle_passive_moment [N m].
    #[arg(short, long)]
    pub output: PathBuf,
    /// The model.
    #[arg(long, value_enum, default_value = "riener-edrich")]
    pub form: PassiveForm,
    /// Column of the hip flexion angle (flexion positive).
    #[arg(long, default_value = "hip_flexion")]
    pub hip: String,
    /// Column of the knee flexion angle (flexion positive; negate OpenSim's knee_angle with
    /// --knee-sign -1).
    #[arg(long, default_value = "knee_flexion")]
    pub knee: String,
    /// Column of the ankle dorsiflexion angle (dorsiflexion positive).
    #[arg(long, default_value = "ankle_dorsiflexion")]
    pub ankle: String,
    /// Multiplies the knee column (−1 for OpenSim's knee_angle, which is negative in flexion).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub knee_sign: f64,
    /// CSV angles are in degrees (default: rad). An STO/MOT file's inDegrees header decides
    /// for it.
    #[arg(long)]
    pub degrees: bool,
    /// Overwrite existing output files.
    #[arg(long)]
    pub force: bool,
}

/// Arguments of `exodyn device uncertainty`.
#[derive(clap::Args, Debug)]
pub struct UncertaintyArgs {
    /// The model: a model file or `sample:<name>` (e.g. sample:seven_segment_swing).
    #[arg(short, long)]
    pub model: String,
    /// States CSV as for `exodyn dyn rnea`: time, q:<coordinate>, v:<dof>, a:<dof> (SI units,
    /// or degrees with --degrees); or a coordinates STO/MOT (columns named by the model's
    /// coordinates, angles in degrees when its header says inDegrees=yes; velocities and
    /// accelerations by finite differences).
    #[arg(short, long)]
    pub input: PathBuf,
    /// A states CSV's rotational q, v, a are in deg, deg/s, deg/s^2 (default: rad).
    #[arg(long)]
    pub degrees: bool,
    /// Output CSV: time, tau:<dof> (nominal), then lower<P>:<dof> and upper<P>:<dof> per fraction.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Uncertainty of each segment's mass and inertia, as fractions of the nominal values.
    #[arg(long, value_delimiter = ',', default_value = "0.3,0.6,0.9")]
    pub fractions: Vec<f64>,
    /// Segments whose mass and inertia are uncertain (default: every segment).
    #[arg(long, value_delimiter = ',')]
    pub segments: Vec<String>,
    /// Overwrite existing output files.
    #[arg(long)]
    pub force: bool,
}

/// Arguments of `exodyn device actuator`.
#[derive(clap::Args, Debug)]
pub struct ActuatorArgs {
    /// Input table with the moment columns (CSV/STO, e.g. an `exodyn dyn rnea` output).
    #[arg(short, long, required_unless_present = "analysis")]
    pub input: Option<PathBuf>,
    /// Table with the angle columns, if not in --input (same rows and times).
    #[arg(long)]
    pub angles: Option<PathBuf>,
    /// Analysis folder and window.
    #[command(flatten)]
    pub window: WindowArgs,
    /// A joint as NAME=ANGLE_COLUMN,MOMENT_COLUMN (angle in rad, or deg as the file's header or
    /// --degrees says; moment in N m); with --analysis also just NAME (columns NAME_<side> and
    /// NAME_<side>_moment). Repeat per joint.
    #[arg(long = "joint", required = true)]
    pub joints: Vec<String>,
    /// CSV angles are in degrees (default: rad). An STO/MOT file's inDegrees header decides
    /// for it.
    #[arg(long)]
    pub degrees: bool,
    /// Correction (safety) factor applied to the torque, e.g. a factor from `device uncertainty`.
    #[arg(long, default_value_t = 1.0)]
    pub factor: f64,
    /// Output CSV: one row per joint.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Also write the torque–speed envelope points (joint, speed rad/s, torque N m) here.
    #[arg(long)]
    pub envelope: Option<PathBuf>,
    /// Overwrite existing output files.
    #[arg(long)]
    pub force: bool,
}

/// Arguments of `exodyn device prosthesis`.
#[derive(clap::Args, Debug)]
pub struct ProsthesisArgs {
    /// Input table with the knee moment (and angle) columns (CSV/STO).
    #[arg(short, long, required_unless_present = "analysis")]
    pub input: Option<PathBuf>,
    /// Table with the angle column, if not in --input (same rows and times).
    #[arg(long)]
    pub angles: Option<PathBuf>,
    /// Analysis folder and window.
    #[command(flatten)]
    pub window: WindowArgs,
    /// Column of the knee flexion angle, flexion positive (rad, or deg as the file's header or
    /// --degrees says). Default with --analysis: `<joint>_<side>`.
    #[arg(long, required_unless_present = "analysis")]
    pub angle: Option<String>,
    /// Column of the internal knee moment [N m], flexion positive. Default with --analysis:
    /// `<joint>_<side>_moment`.
    #[arg(long, required_unless_present = "analysis")]
    pub moment: Option<String>,
    /// The knee joint's name in --analysis (flexion positive, as analyze's sagittal and 3-D
    /// models write it).
    #[arg(long, default_value = "knee_flexion")]
    pub joint: String,
    /// CSV angles are in degrees (default: rad). An STO/MOT file's inDegrees header decides
    /// for it.
    #[arg(long)]
    pub degrees: bool,
    /// Attachment point D on the thigh, x,y [m] from the knee centre (x anterior, y proximal).
    #[arg(long, value_parser = parse_point, allow_hyphen_values = true, required_unless_present = "search")]
    pub thigh_point: Option<[f64; 2]>,
    /// Attachment point E on the shank, x,y [m] from the knee centre (x anterior, y proximal,
    /// so negative below the knee).
    #[arg(long, value_parser = parse_point, allow_hyphen_values = true, required_unless_present = "search")]
    pub shank_point: Option<[f64; 2]>,
    /// Search the attachment points instead: `thigh=X0:X1,Y0:Y1 shank=X0:X1,Y0:Y1` [m], boxes
    /// in the segments' axes as --thigh-point and --shank-point (docs/theory/device.md).
    #[arg(long, num_args = 2, value_names = ["thigh=X0:X1,Y0:Y1", "shank=X0:X1,Y0:Y1"], conflicts_with_all = ["thigh_point", "shank_point"])]
    pub search: Vec<String>,
    /// What the search minimises: the peak force, or the rated power (peak force x peak
    /// velocity, what a drive must deliver).
    #[arg(long, value_enum, default_value = "peak-force")]
    pub objective: SearchObjective,
    /// Grid points per coordinate of the search (grid^4 geometries before the local refinement).
    #[arg(long, default_value_t = 10)]
    pub grid: usize,
    /// Seed of NSGA-II (--objective pareto).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The search's ranked candidates CSV (default: <output stem>_candidates.csv).
    #[arg(long)]
    pub candidates: Option<PathBuf>,
    /// Available stroke [m] (seed 004: 5.3 cm).
    #[arg(long, default_value_t = exodyn_device::prosthesis::SEED004_STROKE_M)]
    pub stroke: f64,
    /// Smallest accepted moment arm [m]; below it the force is rejected as singular.
    #[arg(long, default_value_t = exodyn_device::prosthesis::DEFAULT_MIN_MOMENT_ARM_M)]
    pub min_moment_arm: f64,
    /// Output CSV: time, knee_angle, knee_moment, length, velocity, moment_arm, force.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Overwrite existing output files.
    #[arg(long)]
    pub force: bool,
}

/// Objective of the attachment search.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum SearchObjective {
    /// Peak |force| [N].
    PeakForce,
    /// Peak |force| x peak |velocity| [W].
    PeakPower,
    /// NSGA-II Pareto front of peak |force| and peak |velocity| (the candidates CSV); the plan
    /// is the front member with the lowest rated power.
    Pareto,
}

/// Arguments of `exodyn device balance`.
#[derive(clap::Args, Debug)]
pub struct BalanceArgs {
    /// Input table of joint forces and moments (CSV/STO); or, instead, --model with
    /// --coordinates or --states (the study of the trial's motion).
    #[arg(short, long)]
    pub input: Option<PathBuf>,
    /// Stage boundaries t0,t1,…,tn [s]: n stages (seed 002: three). Required with --input;
    /// with --model, found from the motion when not given (--stage-point).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub stages: Vec<f64>,
    /// Columns to analyse (default: every column but time).
    #[arg(long, value_delimiter = ',')]
    pub columns: Vec<String>,
    /// The balance-recovery study of a trial's motion on a model (seed 002).
    #[command(flatten)]
    pub study: Box<super::device_balance::StudyArgs>,
    /// CSV columns are angles in degrees, converted to rad (default: as they are). An STO/MOT
    /// file with inDegrees=yes is converted anyway (every column but OpenSim translations
    /// `*_tx`, `*_ty`, `*_tz`).
    #[arg(long)]
    pub degrees: bool,
    /// Output CSV: stage, column, start, end, max, t_max, min, t_min, peak, t_peak (--input);
    /// stage, joint, quantity, start, end, peak, t_peak, max, t_max, min, t_min (--model).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Overwrite existing output files.
    #[arg(long)]
    pub force: bool,
}

/// Runs `exodyn device`.
pub fn run(args: Args) -> anyhow::Result<()> {
    match args.command {
        DeviceCommand::Passive(a) => passive(a),
        DeviceCommand::Uncertainty(a) => uncertainty(a),
        DeviceCommand::Actuator(a) => actuator(a),
        DeviceCommand::Prosthesis(a) => prosthesis(a),
        DeviceCommand::Balance(a) => balance(a),
    }
}

fn parse_point(s: &str) -> Result<[f64; 2], String> {
    let p: Vec<&str> = s.split(',').map(str::trim).collect();
    if p.len() != 2 {
        return Err(format!("expected x,y in m, got `{s}`"));
    }
    let mut out = [0.0; 2];
    for (o, t) in out.iter_mut().zip(&p) {
        *o = t.parse::<f64>().map_err(|_| format!("`{t}` is not a number"))?;
        if !o.is_finite() {
            return Err(format!("`{t}` is not a finite number"));
        }
    }
    Ok(out)
}

/// A table read for a device analysis, with the file's data lines for error messages.
#[derive(Clone)]
struct Input {
    path: PathBuf,
    table: Table,
    /// 1-based file line of each data row (CSV); empty for STO/MOT.
    lines: Vec<usize>,
    /// A CSV (no unit header) rather than an STO/MOT.
    is_csv: bool,
}

impl Input {
    fn read(path: &Path) -> anyhow::Result<Input> {
        let table = exodyn_mocap::read_table(path)?;
        let is_csv = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv"));
        let lines = if is_csv {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("{}: cannot read", path.display()))?;
            // the CSV reader skips blank lines; data row r is the r-th non-blank line after the header
            text.lines()
                .enumerate()
                .skip(1)
                .filter(|(_, l)| !l.split(',').all(|f| f.trim().is_empty()))
                .map(|(i, _)| i + 1)
                .collect()
        } else {
            Vec::new()
        };
        Ok(Input { path: path.to_path_buf(), table, lines, is_csv })
    }

    /// From an analysis folder's table.
    fn from_table(path: &Path, table: Table) -> Input {
        Input { path: path.to_path_buf(), table, lines: Vec::new(), is_csv: false }
    }

    /// Factor taking this file's angles to rad: an STO/MOT header's `inDegrees` decides (a
    /// `--degrees` that contradicts `inDegrees=no` is a usage error); a CSV is in rad unless
    /// `degrees`.
    fn angle_scale(&self, degrees: bool) -> anyhow::Result<f64> {
        let deg = std::f64::consts::PI / 180.0;
        if self.is_csv {
            return Ok(if degrees { deg } else { 1.0 });
        }
        if degrees && !self.table.in_degrees {
            return Err(UsageError(format!(
                "--degrees: {} says inDegrees=no in its header; the header gives an STO/MOT file's unit (hint: drop --degrees)",
                self.path.display()
            ))
            .into());
        }
        Ok(if self.table.in_degrees { deg } else { 1.0 })
    }

    /// A column as stored (NaN where unknown); an error names the file and the columns present.
    fn raw(&self, name: &str) -> anyhow::Result<Vec<f64>> {
        let Some(c) = self.table.column_index(name) else {
            bail!(
                "{}: line 1: missing column `{name}` (hint: columns are matched by name; present: {})",
                self.path.display(),
                self.table.columns.join(", ")
            );
        };
        Ok(self.table.column(c).unwrap_or_default())
    }

    /// Where data row `r` is, for messages: the CSV line, or the row and its time.
    fn at(&self, r: usize) -> String {
        match self.lines.get(r) {
            Some(l) => format!("line {l}"),
            None => format!(
                "data row {} (time {} s)",
                r + 1,
                self.table.time.get(r).copied().unwrap_or(f64::NAN)
            ),
        }
    }

    /// A column as a finite series; an error names file, line (or row and time) and column.
    fn column(&self, name: &str) -> anyhow::Result<Vec<f64>> {
        let Some(c) = self.table.column_index(name) else {
            bail!(
                "{}: line 1: missing column `{name}` (hint: columns are matched by name; present: {})",
                self.path.display(),
                self.table.columns.join(", ")
            );
        };
        let x = self.table.column(c).unwrap_or_default();
        if let Some(r) = x.iter().position(|v| !v.is_finite()) {
            let at = match self.lines.get(r) {
                Some(l) => format!("line {l}"),
                None => format!("data row {} (time {} s)", r + 1, self.table.time[r]),
            };
            bail!(
                "{}: {at}: column `{name}`: value is missing or not finite (hint: fill gaps first, e.g. `exodyn convert --fill-gaps`)",
                self.path.display()
            );
        }
        Ok(x)
    }

    fn time(&self) -> anyhow::Result<Vec<f64>> {
        let t = self.table.time.clone();
        if t.len() < 3 {
            bail!("{}: {} data rows; at least 3 are needed", self.path.display(), t.len());
        }
        if let Some(i) =
            t.windows(2).position(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
        {
            let at = self
                .lines
                .get(i + 1)
                .map_or(format!("data row {}", i + 2), |l| format!("line {l}"));
            bail!(
                "{}: {at}: column `time`: not strictly increasing (hint: sort rows, drop duplicates)",
                self.path.display()
            );
        }
        Ok(t)
    }

    /// Checks another table has the same times (for --angles).
    fn same_times(&self, other: &Input) -> anyhow::Result<()> {
        let (a, b) = (&self.table.time, &other.table.time);
        if a.len() != b.len()
            || a.iter().zip(b).any(|(x, y)| (x - y).abs() > 1e-9 * (1.0 + x.abs()))
        {
            bail!(
                "{} and {}: the rows do not have the same times (hint: both files must sample the same instants)",
                self.path.display(),
                other.path.display()
            );
        }
        Ok(())
    }
}

/// Writes `csv` and its provenance sidecar.
fn write_with_sidecar(
    path: &Path,
    csv: &str,
    prov: &Provenance,
    force: bool,
) -> anyhow::Result<()> {
    exodyn_report::write_with_sidecar(path, csv, prov, force)?;
    Ok(())
}

/// The files a run read: --input (and --angles), or the analysis folder's files.
fn input_paths(
    input: &Option<PathBuf>,
    angles: &Option<PathBuf>,
    analysis: Option<&Analysis>,
) -> Vec<PathBuf> {
    match analysis {
        Some(a) => a.paths(),
        None => input.iter().chain(angles.iter()).cloned().collect(),
    }
}

fn provenance(inputs: &[&Path]) -> anyhow::Result<Provenance> {
    let mut p = Provenance::for_this_run();
    for i in inputs {
        p.add_input(i).with_context(|| format!("{}: cannot read", i.display()))?;
    }
    Ok(p)
}

/// A column a command needs: the input it is read from, its name, the factor to SI, and
/// whether it is kinetics (unknown outside plate contact in an analysis).
struct Want<'a> {
    input: &'a Input,
    name: String,
    scale: f64,
    kinetics: bool,
}

/// The samples a command works on, in SI.
struct Selection {
    time: Vec<f64>,
    /// Per wanted column.
    values: Vec<Vec<f64>>,
    /// Mean cycle only: percent of the cycle and the SD of each column.
    mean: Option<(Vec<f64>, Vec<Vec<f64>>)>,
    /// The window, said for stdout and provenance.
    describe: String,
}

/// An analysis folder with the side chosen.
struct Analysis {
    folder: AnalysisFolder,
    left: bool,
}

impl Analysis {
    fn open(w: &WindowArgs) -> anyhow::Result<Option<Analysis>> {
        let Some(dir) = &w.analysis else {
            if w.side.is_some() || w.cycle.is_some() || w.mean_cycle {
                return Err(UsageError(
                    "--side, --cycle and --mean-cycle need --analysis DIR (an `exodyn analyze` output folder)".into(),
                )
                .into());
            }
            return Ok(None);
        };
        let Some(side) = &w.side else {
            return Err(UsageError("--analysis needs --side l or r".into()).into());
        };
        Ok(Some(Analysis { folder: read_analysis(dir)?, left: side.starts_with('l') }))
    }

    fn suffix(&self) -> &'static str {
        if self.left { "l" } else { "r" }
    }

    fn side_name(&self) -> &'static str {
        if self.left { "left" } else { "right" }
    }

    /// kinematics.sto, or an error saying the folder has none.
    fn kinematics(&self) -> anyhow::Result<Input> {
        let (p, t) = self.folder.kinematics.as_ref().with_context(|| {
            format!(
                "{}: no kinematics.sto (hint: analyze wrote no joint angles for this trial; see its summary.json messages)",
                self.folder.dir.display()
            )
        })?;
        Ok(Input::from_table(p, t.clone()))
    }

    /// moments.sto, or an error saying the trial had no kinetics.
    fn moments(&self) -> anyhow::Result<Input> {
        let (p, t) = self.folder.moments.as_ref().with_context(|| {
            format!(
                "{}: no moments.sto: the trial had no kinetics (no force plate assigned to a foot)",
                self.folder.dir.display()
            )
        })?;
        Ok(Input::from_table(p, t.clone()))
    }

    fn cycles(&self) -> Vec<AnalysisCycle> {
        self.folder.side_cycles(self.left)
    }

    fn paths(&self) -> Vec<PathBuf> {
        let mut v = vec![self.folder.gait.clone()];
        v.extend(self.folder.kinematics.iter().map(|k| k.0.clone()));
        v.extend(self.folder.moments.iter().map(|k| k.0.clone()));
        v
    }
}

fn cycle_list(cycles: &[(usize, AnalysisCycle)]) -> String {
    if cycles.is_empty() {
        return "none".into();
    }
    cycles
        .iter()
        .map(|(k, c)| format!("{k} ({:.3}..{:.3} s)", c.start, c.end))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Selects the window of `wants` (all read at the same times).
fn select(
    wants: &[Want],
    w: &WindowArgs,
    analysis: Option<&Analysis>,
) -> anyhow::Result<Selection> {
    let first = wants.first().context("no column requested")?;
    let time = first.input.time()?;
    for x in wants.iter().skip(1) {
        first.input.same_times(x.input)?;
    }
    let mut cols = Vec::with_capacity(wants.len());
    for x in wants {
        cols.push(x.input.raw(&x.name)?.into_iter().map(|v| v * x.scale).collect::<Vec<f64>>());
    }
    let refs: Vec<&[f64]> = cols.iter().map(Vec::as_slice).collect();
    // numbered cycles of the side, and those with every wanted value known
    let numbered: Vec<(usize, AnalysisCycle)> = analysis
        .map(|a| a.cycles().into_iter().enumerate().map(|(k, c)| (k + 1, c)).collect())
        .unwrap_or_default();
    let complete: Vec<(usize, AnalysisCycle)> = numbered
        .iter()
        .copied()
        .filter(|(_, c)| exodyn_gait::cycle_window::cycle_complete(&time, &refs, c.start, c.end))
        .collect();
    let needs_kinetics = wants.iter().any(|x| x.kinetics);
    let side = analysis.map_or("", |a| a.side_name());
    // rows a..=b, checked for unknown values
    let check = |a: usize, b: usize, describe: &str| -> anyhow::Result<()> {
        for (x, c) in wants.iter().zip(&cols) {
            if let Some(r) = (a..=b).find(|&r| !c[r].is_finite()) {
                let hint = if analysis.is_some() && x.kinetics {
                    format!(
                        "kinetics are unknown outside plate contact; cycles of the {side} side with full kinetics: {} (hint: --cycle N of those, or --mean-cycle)",
                        cycle_list(&complete)
                    )
                } else if analysis.is_some() {
                    format!(
                        "cycles of the {side} side with every value known: {}",
                        cycle_list(&complete)
                    )
                } else {
                    "hint: fill gaps first (e.g. `exodyn convert --fill-gaps`) or choose a window with --start/--end".into()
                };
                bail!(
                    "{}: {}: column `{}`: value is missing or not finite in the window ({describe}); {hint}",
                    x.input.path.display(),
                    x.input.at(r),
                    x.name
                );
            }
        }
        Ok(())
    };
    let slice = |a: usize, b: usize, describe: String| -> anyhow::Result<Selection> {
        check(a, b, &describe)?;
        Ok(Selection {
            time: time[a..=b].to_vec(),
            values: cols.iter().map(|c| c[a..=b].to_vec()).collect(),
            mean: None,
            describe,
        })
    };
    if let Some(n) = w.cycle {
        let Some((_, c)) = numbered.iter().find(|(k, _)| *k == n) else {
            return Err(UsageError(format!(
                "--cycle {n}: the {side} side has {} cycle(s) in {}",
                numbered.len(),
                analysis.map_or_else(String::new, |a| a.folder.gait.display().to_string())
            ))
            .into());
        };
        let r =
            exodyn_gait::cycle_window::cycle_samples(&time, c.start, c.end).with_context(|| {
                format!(
                    "cycle {n} ({:.3}..{:.3} s) is not inside {}",
                    c.start,
                    c.end,
                    first.input.path.display()
                )
            })?;
        return slice(
            *r.start(),
            *r.end(),
            format!("{side} cycle {n}, {:.3}..{:.3} s", c.start, c.end),
        );
    }
    if w.mean_cycle {
        if complete.is_empty() {
            bail!(
                "--mean-cycle: no cycle of the {side} side ({} in all) has every needed value known{} (cycles: {})",
                numbered.len(),
                if needs_kinetics { " (kinetics are unknown outside plate contact)" } else { "" },
                cycle_list(&numbered)
            );
        }
        let spans: Vec<(f64, f64)> = complete.iter().map(|(_, c)| (c.start, c.end)).collect();
        let m = exodyn_gait::cycle_window::mean_cycle(&time, &refs, &spans, 101)?;
        let t: Vec<f64> = m.percent.iter().map(|p| p / 100.0 * m.duration_s).collect();
        let used: Vec<String> = complete.iter().map(|(k, _)| k.to_string()).collect();
        let dropped: Vec<String> = numbered
            .iter()
            .filter(|(k, _)| !complete.iter().any(|(j, _)| j == k))
            .map(|(k, _)| k.to_string())
            .collect();
        let describe = format!(
            "mean of {} {side} cycle(s) [{}]{}, 101 points, mean duration {:.4} s",
            m.cycles,
            used.join(", "),
            if dropped.is_empty() {
                String::new()
            } else {
                format!(
                    "; cycles {} left out: {} unknown",
                    dropped.join(", "),
                    if needs_kinetics { "kinetics" } else { "values" }
                )
            },
            m.duration_s
        );
        return Ok(Selection { time: t, values: m.mean, mean: Some((m.percent, m.sd)), describe });
    }
    if w.start.is_some() || w.end.is_some() {
        let (a, b) = (w.start.unwrap_or(f64::NEG_INFINITY), w.end.unwrap_or(f64::INFINITY));
        if a.is_nan() || b.is_nan() || b <= a {
            return Err(UsageError(format!(
                "--start {a} --end {b}: the end must follow the start (s)"
            ))
            .into());
        }
        let tol = |t: f64| 1e-9 * (1.0 + t.abs());
        let rows: Vec<usize> =
            (0..time.len()).filter(|&r| time[r] >= a - tol(a) && time[r] <= b + tol(b)).collect();
        if rows.len() < 3 {
            bail!(
                "{}: the window {a}..{b} s holds {} row(s) of the file's {:.4}..{:.4} s; at least 3 are needed (hint: times are the file's own, for analyze outputs the trial's time)",
                first.input.path.display(),
                rows.len(),
                time[0],
                time[time.len() - 1]
            );
        }
        let (r0, r1) = (rows[0], rows[rows.len() - 1]);
        return slice(r0, r1, format!("{:.4}..{:.4} s", time[r0], time[r1]));
    }
    let n = time.len();
    slice(0, n - 1, format!("all {n} rows, {:.4}..{:.4} s", time[0], time[n - 1]))
}

/// The angle source of a command: its --input, or the analysis folder's kinematics.sto (with
/// the side's suffix added to each column name).
fn angle_input(
    input: &Option<PathBuf>,
    analysis: Option<&Analysis>,
) -> anyhow::Result<(Input, Option<&'static str>)> {
    match (analysis, input) {
        (Some(a), _) => Ok((a.kinematics()?, Some(a.suffix()))),
        (None, Some(p)) => Ok((Input::read(p)?, None)),
        (None, None) => Err(UsageError("give --input FILE or --analysis DIR".into()).into()),
    }
}

fn passive(args: PassiveArgs) -> anyhow::Result<()> {
    let analysis = Analysis::open(&args.window)?;
    let (input, suffix) = angle_input(&args.input, analysis.as_ref())?;
    let scale = input.angle_scale(args.degrees)?;
    let name = |n: &str| suffix.map_or_else(|| n.to_string(), |s| format!("{n}_{s}"));
    let want = |n: &str, sign: f64| Want {
        input: &input,
        name: name(n),
        scale: scale * sign,
        kinetics: false,
    };
    let sel = select(
        &[want(&args.hip, 1.0), want(&args.knee, args.knee_sign), want(&args.ankle, 1.0)],
        &args.window,
        analysis.as_ref(),
    )?;
    let time = sel.time;
    let [hip, knee, ankle]: [Vec<f64>; 3] =
        sel.values.try_into().map_err(|_| anyhow::anyhow!("three angle columns expected"))?;
    let n = time.len();
    let mut out =
        String::from("time,hip_passive_moment,knee_passive_moment,ankle_passive_moment\n");
    let mut peak = [(0.0f64, 0.0f64); 3];
    let rates = match args.form {
        PassiveForm::Table1 => Some([
            exodyn_device::actuator::derivative(&time, &hip)?,
            exodyn_device::actuator::derivative(&time, &knee)?,
            exodyn_device::actuator::derivative(&time, &ankle)?,
        ]),
        _ => None,
    };
    for i in 0..n {
        let a = SagittalAngles { hip: hip[i], knee: knee[i], ankle: ankle[i] };
        let th = [a.hip, a.knee, a.ankle];
        let mut m = [0.0; 3];
        for (k, j) in SagittalJoint::ALL.into_iter().enumerate() {
            m[k] = match (args.form, &rates) {
                (PassiveForm::RienerEdrich, _) => riener_edrich_1999(j).moment(&a),
                (PassiveForm::AndersonPandy, _) => anderson_pandy(j).moment(th[k]),
                (PassiveForm::Table1, Some(r)) => seed000_table1(j).torque(th[k], r[k][i]),
                (PassiveForm::Table1, None) => 0.0, // ok: rates are computed for Table1 above
            };
            if m[k].abs() > peak[k].0.abs() {
                peak[k] = (m[k], time[i]);
            }
        }
        let _ = writeln!(out, "{},{},{},{}", time[i], m[0], m[1], m[2]);
    }
    let form = clap::ValueEnum::to_possible_value(&args.form)
        .map_or_else(|| format!("{:?}", args.form), |v| v.get_name().to_string());
    let ins = input_paths(&args.input, &None, analysis.as_ref());
    let prov = provenance(&ins.iter().map(PathBuf::as_path).collect::<Vec<_>>())?
        .setting("form", &form)
        .setting("window", &sel.describe)
        .setting("columns", format!("hip={} knee={} (x{}) ankle={}", args.hip, args.knee, args.knee_sign, args.ankle))
        .setting("input_angles_in", if scale != 1.0 { "deg" } else { "rad" })
        .unit("moment", "N m")
        .unit("time", "s")
        .convention("angles: hip flexion +, knee flexion +, ankle dorsiflexion + (CONVENTIONS.md)")
        .convention(match args.form {
            PassiveForm::Table1 => "table1: torque an actuator must add to move against the joint spring-damper, T = k theta + c theta_dot (the spring acts with -T)",
            _ => "passive elastic moment exerted on the joint, positive in the direction of the joint's positive angle",
        });
    write_with_sidecar(&args.output, &out, &prov, args.force)?;
    println!(
        "passive moments ({form}) of {n} rows from {} ({})",
        input.path.display(),
        sel.describe
    );
    for (k, j) in SagittalJoint::ALL.iter().enumerate() {
        println!("  {:<6} peak {:>9.3} N m at t = {:.3} s", j.name(), peak[k].0, peak[k].1);
    }
    println!("wrote {}", args.output.display());
    Ok(())
}

/// Per DOF, whether it is a rotation (rad) rather than a translation (m); the model's
/// coordinates must be scalar (no ball or free joint, whose quaternions have no degrees).
fn rotational_dofs(model: &exodyn_model::Model, input: &Path) -> anyhow::Result<Vec<bool>> {
    use exodyn_model::JointModel;
    if model.nq() != model.nv() {
        bail!(
            "{}: model `{}` has ball or free joints (quaternion coordinates): give its states in rad as a states CSV (q:, v:, a: columns) without --degrees",
            input.display(),
            model.name()
        );
    }
    let mut rot = vec![false; model.nv()];
    for j in model.joints() {
        for k in 0..j.nv {
            rot[j.v_offset + k] = match &j.model {
                JointModel::Revolute { .. } => true,
                JointModel::Planar => k == 2,
                JointModel::Custom(c) => c.rotations.iter().any(|r| r.coordinate == Some(k)),
                _ => false,
            };
        }
    }
    Ok(rot)
}

/// States from a coordinates STO/MOT: each model coordinate a column, rotational ones in
/// degrees when the header says inDegrees=yes; v and a by second-order finite differences.
#[allow(clippy::type_complexity)] // the four state arrays and the unit flag, used once
fn coordinate_states(
    model: &exodyn_model::Model,
    path: &Path,
    degrees: bool,
) -> anyhow::Result<(Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, bool)> {
    let input = Input::read(path)?;
    let scale = input.angle_scale(degrees)?;
    let rot = rotational_dofs(model, path)?;
    let time = input.time()?;
    let (n, nv) = (time.len(), model.nv());
    let (mut q, mut v, mut a) = (vec![0.0; n * nv], vec![0.0; n * nv], vec![0.0; n * nv]);
    for (d, name) in model.q_names().iter().enumerate() {
        let k = if rot[d] { scale } else { 1.0 };
        let x: Vec<f64> = input.column(name)?.into_iter().map(|x| x * k).collect();
        let xd = exodyn_device::actuator::derivative(&time, &x)?;
        let xdd = exodyn_device::actuator::derivative(&time, &xd)?;
        for r in 0..n {
            q[r * nv + d] = x[r];
            v[r * nv + d] = xd[r];
            a[r * nv + d] = xdd[r];
        }
    }
    Ok((time, q, v, a, scale != 1.0))
}

fn uncertainty(args: UncertaintyArgs) -> anyhow::Result<()> {
    let model = load_model(&args.model)?;
    if args.fractions.is_empty() || args.fractions.iter().any(|p| !p.is_finite() || *p < 0.0) {
        return Err(crate::exit::UsageError(format!(
            "--fractions {:?}: give non-negative fractions, e.g. 0.3,0.6,0.9",
            args.fractions
        ))
        .into());
    }
    let segments: Vec<SegmentId> = if args.segments.is_empty() {
        (0..model.n_segments()).map(SegmentId).collect()
    } else {
        args.segments
            .iter()
            .map(|s| {
                model.segment_id(s).with_context(|| {
                    let names: Vec<&str> =
                        model.segments().iter().map(|x| x.name.as_str()).collect();
                    format!(
                        "--segments: model `{}` has no segment `{s}` (segments: {})",
                        model.name(),
                        names.join(", ")
                    )
                })
            })
            .collect::<anyhow::Result<_>>()?
    };
    let (nq, nv) = (model.nq(), model.nv());
    let is_table = args
        .input
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("sto") || e.eq_ignore_ascii_case("mot"));
    let (time, q, v, a, in_degrees) = if is_table {
        coordinate_states(&model, &args.input, args.degrees)?
    } else {
        let states = States::read(&args.input)?;
        let qc = states.columns("q:", model.q_names())?;
        let vc = states.columns("v:", model.dof_names())?;
        let ac = states.columns("a:", model.dof_names())?;
        let rows = states.n_rows();
        let (mut q, mut v, mut a) =
            (vec![0.0; rows * nq], vec![0.0; rows * nv], vec![0.0; rows * nv]);
        let tcol = states.column("time").ok();
        let mut time = vec![0.0; rows];
        for r in 0..rows {
            states.fill(r, &qc, &mut q[r * nq..(r + 1) * nq])?;
            states.fill(r, &vc, &mut v[r * nv..(r + 1) * nv])?;
            states.fill(r, &ac, &mut a[r * nv..(r + 1) * nv])?;
            match tcol {
                Some(c) => states.fill(r, &[c], &mut time[r..r + 1])?,
                None => time[r] = r as f64,
            }
        }
        if args.degrees {
            let rot = rotational_dofs(&model, &args.input)?;
            let k = std::f64::consts::PI / 180.0;
            for x in [&mut q, &mut v, &mut a] {
                for (i, x) in x.iter_mut().enumerate() {
                    if rot[i % nv] {
                        *x *= k;
                    }
                }
            }
        }
        (time, q, v, a, args.degrees)
    };
    let rows = time.len();
    let bands = uncertainty_bands(&model, &q, &v, &a, &segments)
        .with_context(|| format!("{}: model `{}`", args.input.display(), model.name()))?;
    let names = model.dof_names();
    let pct = |p: f64| format!("{}", (p * 100.0).round());
    let mut out = String::from("time");
    for n in names {
        let _ = write!(out, ",tau:{n}");
    }
    for &p in &args.fractions {
        for side in ["lower", "upper"] {
            for n in names {
                let _ = write!(out, ",{side}{}:{n}", pct(p));
            }
        }
    }
    out.push('\n');
    for (r, t) in time.iter().enumerate() {
        let _ = write!(out, "{t}");
        for k in 0..nv {
            let _ = write!(out, ",{}", bands.nominal[r * nv + k]);
        }
        for &p in &args.fractions {
            for s in [-1.0, 1.0] {
                for k in 0..nv {
                    let _ = write!(
                        out,
                        ",{}",
                        bands.nominal[r * nv + k] + s * p * bands.unit_uncertainty[r * nv + k]
                    );
                }
            }
        }
        out.push('\n');
    }
    let seg_names: Vec<&str> =
        segments.iter().map(|s| model.segments()[s.index()].name.as_str()).collect();
    let prov = provenance(&[&args.input])?
        .setting("model", &args.model)
        .setting("input_angles_in", if in_degrees { "deg (converted to rad)" } else { "rad" })
        .setting("fractions", args.fractions.iter().map(|p| p.to_string()).collect::<Vec<_>>().join(","))
        .setting("uncertain_segments", seg_names.join(","))
        .setting("method", "first-order propagation, seed 000 Eq. 8; sensitivities from the inertial-parameter regressor (exact: tau is linear in mass and inertia)")
        .unit("tau", "N m (rotational DOF) or N (translational DOF)")
        .unit("time", "s")
        .convention("u_m = p m and u_I = p I_com per segment (COM fixed); band = tau +/- u_tau")
        .convention("tau: internal joint moment on the child segment, positive along the DOF");
    write_with_sidecar(&args.output, &out, &prov, args.force)?;
    println!(
        "Eq. 8 bands of {} DOFs over {rows} states; uncertain segments: {}",
        nv,
        seg_names.join(", ")
    );
    let mut head = format!("  {:<10} {:>10}", "dof", "peak N m");
    for &p in &args.fractions {
        let _ = write!(head, " {:>8}", format!("cf@{}%", pct(p)));
    }
    println!("{head}");
    let cfs: Vec<Vec<f64>> = args.fractions.iter().map(|&p| bands.correction_factors(p)).collect();
    for (k, n) in names.iter().enumerate() {
        let peak = bands.nominal.iter().skip(k).step_by(nv).fold(0.0f64, |m, x| m.max(x.abs()));
        let mut line = format!("  {n:<10} {peak:>10.3}");
        for c in &cfs {
            let _ = write!(line, " {:>8.3}", c[k]);
        }
        println!("{line}");
    }
    println!(
        "correction factor = max(|tau| + u) / max|tau| (seed 000: 1.3 for knee and hip at 90 %)"
    );
    println!("wrote {}", args.output.display());
    Ok(())
}

/// The moment table and the angle table of a command: --input (and --angles, same times), or
/// the analysis folder's moments.sto and kinematics.sto. With an analysis the moments are read
/// only when `moments` (a command may need only angles).
fn inputs(
    input: &Option<PathBuf>,
    angles: &Option<PathBuf>,
    analysis: Option<&Analysis>,
) -> anyhow::Result<(Input, Input)> {
    if let Some(a) = analysis {
        if input.is_some() || angles.is_some() {
            return Err(UsageError("--analysis replaces --input and --angles".into()).into());
        }
        let (m, k) = (a.moments()?, a.kinematics()?);
        m.same_times(&k)?;
        return Ok((m, k));
    }
    let Some(input) = input else {
        return Err(UsageError("give --input FILE or --analysis DIR".into()).into());
    };
    let m = Input::read(input)?;
    let a = match angles {
        Some(p) => {
            let a = Input::read(p)?;
            m.same_times(&a)?;
            a
        }
        None => m.clone(),
    };
    Ok((m, a))
}

/// The input's name for messages: the file, or the analysis folder.
fn source_name(input: &Option<PathBuf>, analysis: Option<&Analysis>) -> String {
    match (analysis, input) {
        (Some(a), _) => format!("{} ({} side)", a.folder.dir.display(), a.side_name()),
        (None, Some(p)) => p.display().to_string(),
        (None, None) => String::new(),
    }
}

fn actuator(args: ActuatorArgs) -> anyhow::Result<()> {
    let analysis = Analysis::open(&args.window)?;
    let (min, ain) = inputs(&args.input, &args.angles, analysis.as_ref())?;
    let scale = ain.angle_scale(args.degrees)?;
    let mut names = Vec::new();
    let mut wants = Vec::new();
    for spec in &args.joints {
        let (name, ac, mc) = match (spec.split_once('='), &analysis) {
            (Some((name, cols)), _) => {
                let (ac, mc) = cols.split_once(',').unwrap_or(("", ""));
                (name.to_string(), ac.to_string(), mc.to_string())
            }
            (None, Some(a)) => (
                spec.clone(),
                format!("{spec}_{}", a.suffix()),
                format!("{spec}_{}_moment", a.suffix()),
            ),
            (None, None) => (String::new(), String::new(), String::new()),
        };
        if name.is_empty() || ac.is_empty() || mc.is_empty() {
            return Err(UsageError(format!(
                "--joint `{spec}`: expected NAME=ANGLE_COLUMN,MOMENT_COLUMN (or NAME with --analysis)"
            ))
            .into());
        }
        names.push(name);
        wants.push(Want { input: &ain, name: ac, scale, kinetics: false });
        wants.push(Want { input: &min, name: mc, scale: 1.0, kinetics: true });
    }
    let sel = select(&wants, &args.window, analysis.as_ref())?;
    let time = &sel.time;
    let source = source_name(&args.input, analysis.as_ref());
    let mut out = String::from(
        "joint,factor,max_torque,min_torque,peak_torque,t_peak_torque,rms_torque,peak_speed,t_peak_speed,peak_positive_power,t_peak_positive_power,peak_negative_power,t_peak_negative_power,positive_work,negative_work,net_work\n",
    );
    let mut env = String::from("joint,speed,torque\n");
    println!(
        "actuator requirements from {source} ({} rows, {:.3} s; {}), factor {}",
        time.len(),
        time[time.len() - 1] - time[0],
        sel.describe,
        args.factor
    );
    println!(
        "  {:<10} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "joint", "peak N m", "rms N m", "rad/s", "+W", "-W", "net J"
    );
    for (k, name) in names.iter().enumerate() {
        let (angle, moment) = (&sel.values[2 * k], &sel.values[2 * k + 1]);
        let r = requirements(time, angle, moment, None, args.factor)
            .with_context(|| format!("{source}: joint `{name}`"))?;
        let _ = writeln!(
            out,
            "{name},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            r.factor,
            r.max_torque,
            r.min_torque,
            r.peak_torque.0,
            r.peak_torque.1,
            r.rms_torque,
            r.peak_speed.0,
            r.peak_speed.1,
            r.peak_positive_power.0,
            r.peak_positive_power.1,
            r.peak_negative_power.0,
            r.peak_negative_power.1,
            r.positive_work,
            r.negative_work,
            r.net_work
        );
        for (s, t) in &r.envelope {
            let _ = writeln!(env, "{name},{s},{t}");
        }
        println!(
            "  {name:<10} {:>9.3} {:>9.3} {:>9.3} {:>9.3} {:>9.3} {:>9.3}",
            r.peak_torque.0,
            r.rms_torque,
            r.peak_speed.0,
            r.peak_positive_power.0,
            r.peak_negative_power.0,
            r.net_work
        );
    }
    let ins = input_paths(&args.input, &args.angles, analysis.as_ref());
    let prov = provenance(&ins.iter().map(PathBuf::as_path).collect::<Vec<_>>())?
        .setting("window", &sel.describe)
        .setting("input_angles_in", if scale != 1.0 { "deg (converted to rad)" } else { "rad" })
        .setting("factor", args.factor)
        .setting("joints", args.joints.join(" "))
        .setting(
            "velocity",
            "second-order finite differences of the angle (non-uniform three-point formulas)",
        )
        .setting(
            "work",
            "trapezoid integral of torque over angle; positive/negative split per interval",
        )
        .unit("torque", "N m")
        .unit("speed", "rad/s")
        .unit("power", "W")
        .unit("work", "J")
        .unit("time", "s")
        .convention(
            "torque scaled by the factor; power = torque * angular velocity, positive = generation",
        )
        .convention("envelope: non-dominated (|speed|, |torque|) operating points");
    write_with_sidecar(&args.output, &out, &prov, args.force)?;
    if let Some(e) = &args.envelope {
        write_with_sidecar(e, &env, &prov, args.force)?;
        println!("wrote {} and {}", args.output.display(), e.display());
    } else {
        println!("wrote {}", args.output.display());
    }
    Ok(())
}

/// Parses `--search thigh=X0:X1,Y0:Y1 shank=X0:X1,Y0:Y1` into the two boxes [m].
fn parse_boxes(specs: &[String]) -> anyhow::Result<(PointBox, PointBox)> {
    let bad = |spec: &str, why: &str| -> anyhow::Error {
        UsageError(format!(
            "--search `{spec}`: {why} (expected thigh=X0:X1,Y0:Y1 shank=X0:X1,Y0:Y1, in m)"
        ))
        .into()
    };
    let (mut thigh, mut shank) = (None, None);
    for spec in specs {
        let (name, ranges) = spec.split_once('=').ok_or_else(|| bad(spec, "no `=`"))?;
        let (xs, ys) =
            ranges.split_once(',').ok_or_else(|| bad(spec, "no `,` between the x and y ranges"))?;
        let range = |r: &str| -> anyhow::Result<(f64, f64)> {
            let (a, b) = r.split_once(':').ok_or_else(|| bad(spec, "a range is LOW:HIGH"))?;
            let (a, b): (f64, f64) = (
                a.trim().parse().map_err(|_| bad(spec, &format!("`{a}` is not a number")))?,
                b.trim().parse().map_err(|_| bad(spec, &format!("`{b}` is not a number")))?,
            );
            if !(a.is_finite() && b.is_finite() && a <= b) {
                return Err(bad(spec, "a range needs finite LOW <= HIGH"));
            }
            Ok((a, b))
        };
        let b = PointBox { x: range(xs)?, y: range(ys)? };
        match name.trim() {
            "thigh" => thigh = Some(b),
            "shank" => shank = Some(b),
            other => return Err(bad(spec, &format!("`{other}` is neither thigh nor shank"))),
        }
    }
    match (thigh, shank) {
        (Some(t), Some(s)) => Ok((t, s)),
        _ => Err(bad(&specs.join(" "), "give one thigh box and one shank box")),
    }
}

fn prosthesis(args: ProsthesisArgs) -> anyhow::Result<()> {
    if args.stroke.is_nan()
        || args.stroke <= 0.0
        || args.min_moment_arm.is_nan()
        || args.min_moment_arm < 0.0
    {
        return Err(UsageError(format!(
            "--stroke {} must be > 0 and --min-moment-arm {} >= 0 (m)",
            args.stroke, args.min_moment_arm
        ))
        .into());
    }
    let boxes = if args.search.is_empty() { None } else { Some(parse_boxes(&args.search)?) };
    if boxes.is_some() && !(2..=60).contains(&args.grid) {
        return Err(
            UsageError(format!("--grid {}: give 2..=60 points per coordinate", args.grid)).into()
        );
    }
    let analysis = Analysis::open(&args.window)?;
    let (min, ain) = inputs(&args.input, &args.angles, analysis.as_ref())?;
    let scale = ain.angle_scale(args.degrees)?;
    let (angle_col, moment_col) = match (&analysis, &args.angle, &args.moment) {
        (_, Some(a), Some(m)) => (a.clone(), m.clone()),
        (Some(an), a, m) => (
            a.clone().unwrap_or_else(|| format!("{}_{}", args.joint, an.suffix())),
            m.clone().unwrap_or_else(|| format!("{}_{}_moment", args.joint, an.suffix())),
        ),
        _ => return Err(UsageError("give --angle and --moment columns".into()).into()),
    };
    let sel = select(
        &[
            Want { input: &ain, name: angle_col.clone(), scale, kinetics: false },
            Want { input: &min, name: moment_col.clone(), scale: 1.0, kinetics: true },
        ],
        &args.window,
        analysis.as_ref(),
    )?;
    let source = source_name(&args.input, analysis.as_ref());
    let (time, angle, moment) = (&sel.time, &sel.values[0], &sel.values[1]);
    let options = SearchOptions {
        stroke_m: args.stroke,
        min_moment_arm_m: args.min_moment_arm,
        objective: match args.objective {
            SearchObjective::PeakForce => Objective::PeakForce,
            SearchObjective::PeakPower => Objective::PeakPower,
            SearchObjective::Pareto => Objective::PeakForce,
        },
        grid: args.grid,
        ..SearchOptions::default()
    };
    let (g, found) = match (boxes, args.thigh_point, args.shank_point) {
        (Some((tb, sb)), _, _) => {
            let motion = exodyn_device::attachment_search::Motion::new(time, angle, moment)
                .with_context(|| format!("{source}: knee actuator"))?;
            let found = if args.objective == SearchObjective::Pareto {
                let settings = exodyn_optim::Nsga2Settings {
                    pop_size: 100,
                    generations: 100,
                    seed: args.seed,
                    ..Default::default()
                };
                let r = pareto(&motion, &tb, &sb, &options, &settings)
                    .with_context(|| format!("{source}: attachment search (NSGA-II)"))?;
                // the plan: the front member a drive sizes smallest (peak force x velocity)
                let rated = |c: &exodyn_device::attachment_search::Candidate| {
                    c.peak_force_n * c.peak_velocity_m_per_s
                };
                let best = r.front.iter().copied().min_by(|a, b| rated(a).total_cmp(&rated(b)));
                let best = best.context("empty Pareto front")?;
                let how = format!(
                    "NSGA-II (population 100, 100 generations, seed {}) of peak force and peak velocity over thigh x {:?} y {:?}, shank x {:?} y {:?} m; the plan is the front member with the lowest rated power",
                    args.seed, tb.x, tb.y, sb.x, sb.y
                );
                let said = format!(
                    "attachment search (NSGA-II): {} geometries evaluated; {} on the Pareto front of peak force and peak velocity; the plan is the one with the lowest rated power ({:.1} W)",
                    r.evaluations,
                    r.front.len(),
                    rated(&best)
                );
                (best, r.front, how, said)
            } else {
                let r = search(&motion, &tb, &sb, &options)
                    .with_context(|| format!("{source}: attachment search"))?;
                let how = format!(
                    "thigh x {:?} y {:?}, shank x {:?} y {:?} m; grid {}^4 then compass refinement from the best {} to {} m (docs/theory/device.md)",
                    tb.x, tb.y, sb.x, sb.y, options.grid, options.starts, options.tolerance_m
                );
                let said = format!(
                    "attachment search: {} geometries evaluated ({}^4 grid + refinement); grid rejected {} for the stroke, {} as singular (|moment arm| < {} m or a sign change); {} feasible ranked",
                    r.evaluated,
                    options.grid,
                    r.rejected_stroke,
                    r.rejected_singular,
                    args.min_moment_arm,
                    r.ranked.len()
                );
                (r.best, r.ranked, how, said)
            };
            (found.0.geometry, Some(found))
        }
        (None, Some(t), Some(e)) => (KneeActuatorGeometry { thigh_point: t, shank_point: e }, None),
        _ => {
            return Err(UsageError(
                "give --thigh-point and --shank-point, or --search thigh=... shank=...".into(),
            )
            .into());
        }
    };
    let p = plan(&g, time, angle, moment, args.stroke, args.min_moment_arm)
        .with_context(|| format!("{source}: knee actuator"))?;
    let mean = sel.mean.as_ref();
    let mut out = String::from("time,knee_angle,knee_moment,length,velocity,moment_arm,force");
    if mean.is_some() {
        out.push_str(",percent,knee_angle_sd,knee_moment_sd");
    }
    out.push('\n');
    for i in 0..time.len() {
        let _ = write!(
            out,
            "{},{},{},{},{},{},{}",
            time[i], angle[i], moment[i], p.length[i], p.velocity[i], p.moment_arm[i], p.force[i]
        );
        if let Some((pct, sd)) = mean {
            let _ = write!(out, ",{},{},{}", pct[i], sd[0][i], sd[1][i]);
        }
        out.push('\n');
    }
    let ins = input_paths(&args.input, &args.angles, analysis.as_ref());
    let mut prov = provenance(&ins.iter().map(PathBuf::as_path).collect::<Vec<_>>())?
        .setting("thigh_point_m", format!("{},{}", g.thigh_point[0], g.thigh_point[1]))
        .setting("shank_point_m", format!("{},{}", g.shank_point[0], g.shank_point[1]))
        .setting("stroke_limit_m", args.stroke)
        .setting("min_moment_arm_m", args.min_moment_arm)
        .setting("angle_column", &angle_col)
        .setting("moment_column", &moment_col)
        .setting("input_angles_in", if scale != 1.0 { "deg (converted to rad)" } else { "rad" })
        .setting("window", &sel.describe)
        .unit("length", "m")
        .unit("velocity", "m/s")
        .unit("moment_arm", "m (dL/dtheta)")
        .unit("force", "N")
        .unit("knee_angle", "rad")
        .unit("knee_moment", "N m")
        .unit("time", "s")
        .convention("points relative to the knee centre in segment axes: x anterior, y proximal")
        .convention(
            "knee flexion positive; force = moment / moment_arm, positive pushing (lengthening)",
        );
    if mean.is_some() {
        prov = prov.unit("percent", "% gait cycle").convention(
            "mean cycle: time = percent x mean cycle duration; *_sd = sample SD across the cycles",
        );
    }
    if let Some((_, ranked, how, said)) = &found {
        prov = prov.setting("search", how).setting("objective", format!("{:?}", args.objective));
        let cand_path = args.candidates.clone().unwrap_or_else(|| {
            let stem = args
                .output
                .file_stem()
                .map_or_else(|| "plan".into(), |s| s.to_string_lossy().into_owned());
            args.output.with_file_name(format!("{stem}_candidates.csv"))
        });
        let mut c = String::from(
            "rank,thigh_x,thigh_y,shank_x,shank_y,stroke,peak_force,peak_velocity,rated_power,min_moment_arm,objective\n",
        );
        for (k, x) in ranked.iter().enumerate() {
            let _ = writeln!(
                c,
                "{},{},{},{},{},{},{},{},{},{},{}",
                k + 1,
                x.geometry.thigh_point[0],
                x.geometry.thigh_point[1],
                x.geometry.shank_point[0],
                x.geometry.shank_point[1],
                x.stroke_m,
                x.peak_force_n,
                x.peak_velocity_m_per_s,
                x.peak_force_n * x.peak_velocity_m_per_s,
                x.min_moment_arm_m,
                x.objective
            );
        }
        write_with_sidecar(&cand_path, &c, &prov, args.force)?;
        println!("{said} in {}", cand_path.display());
    }
    write_with_sidecar(&args.output, &out, &prov, args.force)?;
    let (lo, hi) = p.length_range;
    println!("window: {}", sel.describe);
    println!(
        "knee linear actuator, D = ({}, {}) m on the thigh, E = ({}, {}) m on the shank",
        g.thigh_point[0], g.thigh_point[1], g.shank_point[0], g.shank_point[1]
    );
    println!(
        "  length {:.4} .. {:.4} m, stroke used {:.4} m of {:.4} m",
        lo, hi, p.stroke, p.stroke_limit
    );
    let mr = p
        .moment_arm
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |m, r| (m.0.min(*r), m.1.max(*r)));
    println!("  moment arm {:.4} .. {:.4} m", mr.0, mr.1);
    println!(
        "  peak force {:.1} N at t = {:.3} s, peak velocity {:.4} m/s at t = {:.3} s",
        p.force[p.peak_force.1],
        time[p.peak_force.1],
        p.velocity[p.peak_velocity.1],
        time[p.peak_velocity.1]
    );
    if p.within_stroke() {
        println!("  stroke check: OK (margin {:.4} m)", p.stroke_limit - p.stroke);
    } else {
        println!(
            "  stroke check: EXCEEDED by {:.4} m (hint: move the attachment points closer to the knee axis, or use a longer actuator)",
            p.stroke - p.stroke_limit
        );
    }
    println!("wrote {}", args.output.display());
    Ok(())
}

fn balance(args: BalanceArgs) -> anyhow::Result<()> {
    let Some(input_path) = args.input.clone() else {
        return super::device_balance::run(&args.study, &args.stages, &args.output, args.force);
    };
    if args.study.model.is_some() {
        return Err(crate::exit::UsageError(
            "give --input (a table of joint loads) or --model with --coordinates/--states, not both".into(),
        )
        .into());
    }
    if args.stages.is_empty() {
        return Err(crate::exit::UsageError("--input needs --stages t0,t1,...".into()).into());
    }
    let input = Input::read(&input_path)?;
    let time = input.table.time.clone();
    let names: Vec<String> =
        if args.columns.is_empty() { input.table.columns.clone() } else { args.columns.clone() };
    // angles carry their unit: an STO/MOT's inDegrees=yes (or --degrees for a CSV) means
    // degrees, converted to rad, except OpenSim's translations
    let scale = input.angle_scale(args.degrees)?;
    let is_translation = |n: &str| n.ends_with("_tx") || n.ends_with("_ty") || n.ends_with("_tz");
    let data: Vec<Vec<f64>> = names
        .iter()
        .map(|n| {
            let k = if is_translation(n) { 1.0 } else { scale };
            Ok(input.column(n)?.into_iter().map(|v| v * k).collect())
        })
        .collect::<anyhow::Result<_>>()?;
    let series: Vec<(&str, &[f64])> =
        names.iter().map(String::as_str).zip(data.iter().map(Vec::as_slice)).collect();
    let peaks = stage_peaks(&time, &series, &args.stages)
        .with_context(|| format!("{}: --stages", input_path.display()))?;
    let mut out = String::from("stage,column,start,end,max,t_max,min,t_min,peak,t_peak\n");
    for p in &peaks {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{}",
            p.stage,
            p.column,
            p.span.0,
            p.span.1,
            p.max.0,
            p.max.1,
            p.min.0,
            p.min.1,
            p.peak.0,
            p.peak.1
        );
    }
    let prov = provenance(&[&input_path])?
        .setting(
            "stages_s",
            args.stages.iter().map(|t| t.to_string()).collect::<Vec<_>>().join(","),
        )
        .unit("time", "s")
        .unit("values", "as in the input (N for forces, N m for moments); angles in rad")
        .setting(
            "input_angles_in",
            if scale != 1.0 {
                "deg, converted to rad (every column but *_tx, *_ty, *_tz)"
            } else {
                "rad"
            },
        )
        .convention("stage k spans [t_(k-1), t_k]; a sample on a boundary belongs to both stages");
    write_with_sidecar(&args.output, &out, &prov, args.force)?;
    let n_st = args.stages.len() - 1;
    println!(
        "peaks per stage ({n_st} stages) of {} columns of {}",
        names.len(),
        input_path.display()
    );
    let mut head = format!("  {:<16}", "column");
    for s in 1..=n_st {
        let _ = write!(head, " {:>12}", format!("stage {s}"));
    }
    println!("{head}   largest");
    for n in &names {
        let mut line = format!("  {n:<16}");
        let mut best = (0usize, 0.0f64);
        for p in peaks.iter().filter(|p| &p.column == n) {
            let _ = write!(line, " {:>12.3}", p.peak.0);
            if p.peak.0.abs() > best.1.abs() {
                best = (p.stage, p.peak.0);
            }
        }
        println!("{line}   stage {}", best.0);
    }
    println!("wrote {}", args.output.display());
    Ok(())
}

/// Demo part: Eq. 8 correction factors and actuator requirements of the seven-segment swing
/// states, passive moments over its angles, and a seed-004 style knee actuator plan.
pub fn demo(dir: &Path) -> anyhow::Result<String> {
    use exodyn_device::actuator::requirements as req;
    const STATES: &str = include_str!("../../../../examples/swing_states.csv");
    let path = dir.join("device_states.csv");
    std::fs::write(&path, STATES)?;
    let states = States::read(&path)?;
    let model = exodyn_model::samples::seven_segment_swing();
    let (nq, nv, rows) = (model.nq(), model.nv(), states.n_rows());
    let qc = states.columns("q:", model.q_names())?;
    let vc = states.columns("v:", model.dof_names())?;
    let ac = states.columns("a:", model.dof_names())?;
    let tc = states.column("time")?;
    let (mut q, mut v, mut a, mut t) =
        (vec![0.0; rows * nq], vec![0.0; rows * nv], vec![0.0; rows * nv], vec![0.0; rows]);
    for r in 0..rows {
        states.fill(r, &qc, &mut q[r * nq..(r + 1) * nq])?;
        states.fill(r, &vc, &mut v[r * nv..(r + 1) * nv])?;
        states.fill(r, &ac, &mut a[r * nv..(r + 1) * nv])?;
        states.fill(r, &[tc], &mut t[r..r + 1])?;
    }
    let segs: Vec<SegmentId> = (0..model.n_segments()).map(SegmentId).collect();
    let b = uncertainty_bands(&model, &q, &v, &a, &segs)?;
    let mut s =
        String::from("seed 000 Eq. 8, all segments uncertain, correction factors at 30/60/90 %:\n");
    let cf: Vec<Vec<f64>> = [0.3, 0.6, 0.9].iter().map(|&p| b.correction_factors(p)).collect();
    for (k, n) in model.dof_names().iter().enumerate() {
        let _ = writeln!(s, "  {n:<8} {:.3} {:.3} {:.3}", cf[0][k], cf[1][k], cf[2][k]);
    }
    let k = model.dof_names().iter().position(|n| n == "knee_l").context("knee_l")?;
    let knee: Vec<f64> = (0..rows).map(|r| q[r * nq + k]).collect();
    let tau: Vec<f64> = (0..rows).map(|r| b.nominal[r * nv + k]).collect();
    let r = req(&t, &knee, &tau, None, cf[2][k])?;
    let _ = writeln!(
        s,
        "knee_l actuator with the 90 % factor: peak {:.2} N m, rms {:.2} N m, peak speed {:.2} rad/s, net work {:.3} J",
        r.peak_torque.0, r.rms_torque, r.peak_speed.0, r.net_work
    );
    let hip: Vec<f64> = (0..rows).map(|r| q[r * nq + k - 1]).collect();
    let ankle: Vec<f64> = (0..rows).map(|r| q[r * nq + k + 1]).collect();
    let pm = (0..rows).map(|i| {
        riener_edrich_1999(SagittalJoint::Knee).moment(&SagittalAngles {
            hip: hip[i],
            knee: knee[i],
            ankle: ankle[i],
        })
    });
    let pk = pm.fold(0.0f64, |m, x| if x.abs() > m.abs() { x } else { m });
    let _ = writeln!(s, "passive knee moment (Riener & Edrich 1999) peak {pk:.2} N m");
    let g = KneeActuatorGeometry { thigh_point: [-0.04, 0.05], shank_point: [-0.03, -0.06] };
    let p = plan(&g, &t, &knee, &tau, exodyn_device::prosthesis::SEED004_STROKE_M, 1e-3)?;
    let _ = write!(
        s,
        "knee linear actuator D=(-0.04,0.05) E=(-0.03,-0.06) m: stroke {:.4} m of 0.053 m ({}), peak force {:.1} N",
        p.stroke,
        if p.within_stroke() { "fits" } else { "EXCEEDED" },
        p.peak_force.0
    );
    Ok(s)
}
