//! `exodyn device <passive|uncertainty|actuator|prosthesis|balance>`: assistive-device
//! requirements from joint angles and moments (seeds 000, 002, 004; docs/theory/device.md).
//!
//! Inputs are tables (CSV with `time` first, or OpenSim STO/MOT; columns matched by name) or,
//! for `uncertainty`, an `exodyn dyn` states CSV. Outputs are CSV with a provenance sidecar
//! `<output>.json`; a summary goes to stdout.

use super::r#dyn::{States, load_model};
use anyhow::{Context, bail};
use exodyn_device::actuator::requirements;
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

/// Arguments of `exodyn device passive`.
#[derive(clap::Args, Debug)]
pub struct PassiveArgs {
    /// Input table (CSV with `time` first, STO or MOT) holding the three joint angles.
    #[arg(short, long)]
    pub input: PathBuf,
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
    /// Angles are in degrees (default: rad; an STO with inDegrees=yes is converted anyway).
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
    /// States CSV as for `exodyn dyn rnea`: time, q:<coordinate>, v:<dof>, a:<dof> (SI units).
    #[arg(short, long)]
    pub input: PathBuf,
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
    #[arg(short, long)]
    pub input: PathBuf,
    /// Table with the angle columns, if not in --input (same rows and times).
    #[arg(long)]
    pub angles: Option<PathBuf>,
    /// A joint as NAME=ANGLE_COLUMN,MOMENT_COLUMN (angle in rad, moment in N m); repeat per joint.
    #[arg(long = "joint", required = true)]
    pub joints: Vec<String>,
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
    #[arg(short, long)]
    pub input: PathBuf,
    /// Table with the angle column, if not in --input (same rows and times).
    #[arg(long)]
    pub angles: Option<PathBuf>,
    /// Column of the knee flexion angle [rad], flexion positive.
    #[arg(long)]
    pub angle: String,
    /// Column of the internal knee moment [N m], flexion positive.
    #[arg(long)]
    pub moment: String,
    /// Attachment point D on the thigh, x,y [m] from the knee centre (x anterior, y proximal).
    #[arg(long, value_parser = parse_point, allow_hyphen_values = true)]
    pub thigh_point: [f64; 2],
    /// Attachment point E on the shank, x,y [m] from the knee centre (x anterior, y proximal,
    /// so negative below the knee).
    #[arg(long, value_parser = parse_point, allow_hyphen_values = true)]
    pub shank_point: [f64; 2],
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
struct Input {
    path: PathBuf,
    table: Table,
    /// 1-based file line of each data row (CSV); empty for STO/MOT.
    lines: Vec<usize>,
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
        Ok(Input { path: path.to_path_buf(), table, lines })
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

fn provenance(inputs: &[&Path]) -> anyhow::Result<Provenance> {
    let mut p = Provenance::for_this_run();
    for i in inputs {
        p.add_input(i).with_context(|| format!("{}: cannot read", i.display()))?;
    }
    Ok(p)
}

fn passive(args: PassiveArgs) -> anyhow::Result<()> {
    let input = Input::read(&args.input)?;
    let time = input.time()?;
    let scale =
        if args.degrees || input.table.in_degrees { std::f64::consts::PI / 180.0 } else { 1.0 };
    let col = |n: &str, s: f64| -> anyhow::Result<Vec<f64>> {
        Ok(input.column(n)?.into_iter().map(|x| x * scale * s).collect())
    };
    let (hip, knee, ankle) =
        (col(&args.hip, 1.0)?, col(&args.knee, args.knee_sign)?, col(&args.ankle, 1.0)?);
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
    let prov = provenance(&[&args.input])?
        .setting("form", &form)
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
    println!("passive moments ({form}) of {n} rows from {}", args.input.display());
    for (k, j) in SagittalJoint::ALL.iter().enumerate() {
        println!("  {:<6} peak {:>9.3} N m at t = {:.3} s", j.name(), peak[k].0, peak[k].1);
    }
    println!("wrote {}", args.output.display());
    Ok(())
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
    let states = States::read(&args.input)?;
    let (nq, nv) = (model.nq(), model.nv());
    let qc = states.columns("q:", model.q_names())?;
    let vc = states.columns("v:", model.dof_names())?;
    let ac = states.columns("a:", model.dof_names())?;
    let rows = states.n_rows();
    let (mut q, mut v, mut a) = (vec![0.0; rows * nq], vec![0.0; rows * nv], vec![0.0; rows * nv]);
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

/// Reads the moment table and, if given, the separate angle table.
fn inputs(input: &Path, angles: &Option<PathBuf>) -> anyhow::Result<(Input, Option<Input>)> {
    let m = Input::read(input)?;
    let a = match angles {
        Some(p) => {
            let a = Input::read(p)?;
            m.same_times(&a)?;
            Some(a)
        }
        None => None,
    };
    Ok((m, a))
}

fn actuator(args: ActuatorArgs) -> anyhow::Result<()> {
    let (min, ain) = inputs(&args.input, &args.angles)?;
    let ang_src = ain.as_ref().unwrap_or(&min);
    let time = min.time()?;
    let mut out = String::from(
        "joint,factor,max_torque,min_torque,peak_torque,t_peak_torque,rms_torque,peak_speed,t_peak_speed,peak_positive_power,t_peak_positive_power,peak_negative_power,t_peak_negative_power,positive_work,negative_work,net_work\n",
    );
    let mut env = String::from("joint,speed,torque\n");
    println!(
        "actuator requirements from {} ({} rows, {:.3} s), factor {}",
        args.input.display(),
        time.len(),
        time[time.len() - 1] - time[0],
        args.factor
    );
    println!(
        "  {:<10} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "joint", "peak N m", "rms N m", "rad/s", "+W", "-W", "net J"
    );
    for spec in &args.joints {
        let (name, cols) = spec.split_once('=').unwrap_or(("", ""));
        let (ac, mc) = cols.split_once(',').unwrap_or(("", ""));
        if name.is_empty() || ac.is_empty() || mc.is_empty() {
            return Err(crate::exit::UsageError(format!(
                "--joint `{spec}`: expected NAME=ANGLE_COLUMN,MOMENT_COLUMN"
            ))
            .into());
        }
        let (angle, moment) = (ang_src.column(ac)?, min.column(mc)?);
        let r = requirements(&time, &angle, &moment, None, args.factor)
            .with_context(|| format!("{}: joint `{name}`", args.input.display()))?;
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
    let mut ins: Vec<&Path> = vec![&args.input];
    if let Some(a) = &args.angles {
        ins.push(a);
    }
    let prov = provenance(&ins)?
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

fn prosthesis(args: ProsthesisArgs) -> anyhow::Result<()> {
    let (min, ain) = inputs(&args.input, &args.angles)?;
    let time = min.time()?;
    let angle = ain.as_ref().unwrap_or(&min).column(&args.angle)?;
    let moment = min.column(&args.moment)?;
    if args.stroke.is_nan()
        || args.stroke <= 0.0
        || args.min_moment_arm.is_nan()
        || args.min_moment_arm < 0.0
    {
        return Err(crate::exit::UsageError(format!(
            "--stroke {} must be > 0 and --min-moment-arm {} >= 0 (m)",
            args.stroke, args.min_moment_arm
        ))
        .into());
    }
    let g = KneeActuatorGeometry { thigh_point: args.thigh_point, shank_point: args.shank_point };
    let p = plan(&g, &time, &angle, &moment, args.stroke, args.min_moment_arm)
        .with_context(|| format!("{}: knee actuator", args.input.display()))?;
    let mut out = String::from("time,knee_angle,knee_moment,length,velocity,moment_arm,force\n");
    for i in 0..time.len() {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{}",
            time[i], angle[i], moment[i], p.length[i], p.velocity[i], p.moment_arm[i], p.force[i]
        );
    }
    let mut ins: Vec<&Path> = vec![&args.input];
    if let Some(a) = &args.angles {
        ins.push(a);
    }
    let prov = provenance(&ins)?
        .setting("thigh_point_m", format!("{},{}", g.thigh_point[0], g.thigh_point[1]))
        .setting("shank_point_m", format!("{},{}", g.shank_point[0], g.shank_point[1]))
        .setting("stroke_limit_m", args.stroke)
        .setting("min_moment_arm_m", args.min_moment_arm)
        .setting("angle_column", &args.angle)
        .setting("moment_column", &args.moment)
        .unit("length", "m")
        .unit("velocity", "m/s")
        .unit("moment_arm", "m (dL/dtheta)")
        .unit("force", "N")
        .unit("knee_angle", "rad")
        .unit("knee_moment", "N m")
        .convention("points relative to the knee centre in segment axes: x anterior, y proximal")
        .convention(
            "knee flexion positive; force = moment / moment_arm, positive pushing (lengthening)",
        );
    write_with_sidecar(&args.output, &out, &prov, args.force)?;
    let (lo, hi) = p.length_range;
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
    let data: Vec<Vec<f64>> =
        names.iter().map(|n| input.column(n)).collect::<anyhow::Result<_>>()?;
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
        .unit("values", "as in the input (N for forces, N m for moments)")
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
