//! `exodyn device balance --model M --coordinates FILE` (or `--states FILE.csv`): seed 002's
//! balance-recovery study of a trial on a model. The joint angles are low-pass filtered (6 Hz
//! by default) and differentiated, the joint reactions computed with the upper body's load
//! (`--upper-body-*`), the motion split into stages (given, or found from the speed of
//! `--stage-point`), and the peak joint forces (components and magnitude) and moments of every
//! stage written with their times (the layout of seed 002's results).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use exodyn_device::balance_stages::StageMethod;
use exodyn_device::balance_study::{
    BalanceSettings, DEFAULT_LOWPASS_HZ, Stages, TrialMotion, balance_study,
};
use exodyn_kinetics::joint_reactions::ReactionFrame;
use exodyn_report::Provenance;

use super::body_load_args::UpperBodyArgs;
use super::r#dyn::{States, load_model};
use crate::exit::UsageError;

/// How stages are found when not given.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum StageMethodArg {
    /// Stage II is where the point's speed exceeds --stage-threshold (the stepping foot's swing).
    Threshold,
    /// The deepest interior minima of the point's speed split the trial (--stage-count stages).
    Minima,
}

/// Options of the study (with `--model`).
#[derive(clap::Args, Debug, Clone)]
pub struct StudyArgs {
    /// The model: sample:balance_leg5 (seed 002's 5-link leg) or any model (sample:NAME or a
    /// model file).
    #[arg(long)]
    pub model: Option<String>,
    /// The trial's joint angles over time (.mot/.sto/.csv with the model's coordinate names;
    /// degrees when the header says inDegrees=yes, else rad and m); uniformly sampled.
    #[arg(long)]
    pub coordinates: Option<PathBuf>,
    /// Instead of --coordinates: a states CSV (time, q:<coordinate>, v:<dof>, a:<dof>; SI) used
    /// as given (no filtering, no differentiation).
    #[arg(long)]
    pub states: Option<PathBuf>,
    /// Instead of --coordinates: the trial's markers (.trc or .c3d); the model's markers of the
    /// same names are fitted frame by frame (weighted least squares, unit weights), then the
    /// joint angles are filtered as --coordinates' are.
    #[arg(long)]
    pub markers: Option<PathBuf>,
    /// Low-pass cut-off of the joint angles [Hz] (seed 002's marker wobble); 4th-order zero-lag
    /// Butterworth.
    #[arg(long, default_value_t = DEFAULT_LOWPASS_HZ)]
    pub lowpass_hz: f64,
    /// Do not filter the joint angles.
    #[arg(long)]
    pub no_lowpass: bool,
    /// Axes of the reported reactions: world (lab), child or parent.
    #[arg(long, default_value = "world", value_parser = super::r#dyn::parse_reaction_frame)]
    pub frame: ReactionFrame,
    /// Model frame whose speed finds the stages when --stages is not given (default: MT5, the
    /// stepping foot's marker of sample:balance_leg5).
    #[arg(long)]
    pub stage_point: Option<String>,
    /// How the stages are found from the speed of --stage-point.
    #[arg(long, value_enum, default_value = "threshold")]
    pub stage_method: StageMethodArg,
    /// Threshold of the threshold method [m/s] (default: 10 % of the peak speed).
    #[arg(long)]
    pub stage_threshold: Option<f64>,
    /// Number of stages of the minima method.
    #[arg(long, default_value_t = 3)]
    pub stage_count: usize,
    /// Also write the joint reactions over time to this .sto.
    #[arg(long)]
    pub reactions: Option<PathBuf>,
    /// The upper body's load on the model (seed 002's f_body on the top of the hip bone).
    #[command(flatten)]
    pub upper_body: UpperBodyArgs,
}

/// Runs the study and writes the per-stage peaks to `output` (CSV + provenance sidecar).
pub fn run(args: &StudyArgs, stages: &[f64], output: &Path, force: bool) -> anyhow::Result<()> {
    let Some(model_arg) = &args.model else {
        return Err(UsageError(
            "device balance needs --input TABLE --stages ..., or --model M with --coordinates FILE or --states FILE".into(),
        )
        .into());
    };
    let model = load_model(model_arg)?;
    let (nq, nv) = (model.nq(), model.nv());
    if !(args.lowpass_hz.is_finite() && args.lowpass_hz > 0.0) {
        return Err(UsageError(format!("--lowpass-hz {}: must be > 0 Hz", args.lowpass_hz)).into());
    }
    let mut digests: Vec<(String, String)> = Vec::new();
    let given =
        [&args.coordinates, &args.states, &args.markers].iter().filter(|p| p.is_some()).count();
    if given != 1 {
        return Err(UsageError(
            "give the trial as one of --coordinates FILE, --states FILE, --markers FILE".into(),
        )
        .into());
    }
    let (time, q, v, a, input) = match (&args.coordinates, &args.states) {
        (None, None) => {
            let path = args.markers.as_ref().context("markers")?;
            let bytes =
                std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
            digests
                .push((path.display().to_string(), exodyn_report::provenance::sha256_hex(&bytes)));
            let (time, q) = marker_ik(&model, path)?;
            (time, q, None, None, path.clone())
        }
        (Some(path), None) => {
            let bytes =
                std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
            digests
                .push((path.display().to_string(), exodyn_report::provenance::sha256_hex(&bytes)));
            let text = exodyn_mocap::io::text_from_bytes(bytes);
            let is_csv = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv"));
            let table = if is_csv {
                exodyn_mocap::csv::parse_csv(&text, path)?
            } else {
                exodyn_mocap::sto::parse_sto(&text, path)?
            };
            // degrees → rad for the rotational coordinates (nq = nv joints)
            let mut rotational = vec![true; nq];
            for j in model.joints() {
                if j.nq == j.nv {
                    let tr = super::id::translational_dofs(&j.model, j.nv);
                    for k in 0..j.nq {
                        rotational[j.q_offset + k] = !tr[k];
                    }
                }
            }
            let scale = |c: usize| {
                if table.in_degrees && rotational[c] { std::f64::consts::PI / 180.0 } else { 1.0 }
            };
            let cols: Vec<usize> = model
                .q_names()
                .iter()
                .map(|n| {
                    table.column_index(n).with_context(|| {
                        format!(
                            "{}: no column {n} (the model {}'s coordinates: {})",
                            path.display(),
                            model.name(),
                            model.q_names().join(", ")
                        )
                    })
                })
                .collect::<anyhow::Result<_>>()?;
            let n = table.n_rows();
            let mut q = vec![0.0; n * nq];
            for r in 0..n {
                for (c, &col) in cols.iter().enumerate() {
                    let x = table.get(r, col).unwrap_or(f64::NAN);
                    if !x.is_finite() {
                        bail!(
                            "{}: row {} (time {} s), column {}: not a finite number",
                            path.display(),
                            r + 1,
                            table.time[r],
                            model.q_names()[c]
                        );
                    }
                    q[r * nq + c] = x * scale(c);
                }
            }
            (table.time.clone(), q, None, None, path.clone())
        }
        (None, Some(path)) => {
            let states = States::read(path)?;
            let n = states.n_rows();
            let tc = states.column("time")?;
            let qc = states.columns("q:", model.q_names())?;
            let vc = states.columns("v:", model.dof_names())?;
            let ac = states.columns("a:", model.dof_names())?;
            let (mut t, mut q, mut v, mut a) =
                (vec![0.0; n], vec![0.0; n * nq], vec![0.0; n * nv], vec![0.0; n * nv]);
            for r in 0..n {
                states.fill(r, &[tc], &mut t[r..r + 1])?;
                states.fill(r, &qc, &mut q[r * nq..(r + 1) * nq])?;
                states.fill(r, &vc, &mut v[r * nv..(r + 1) * nv])?;
                states.fill(r, &ac, &mut a[r * nv..(r + 1) * nv])?;
            }
            let bytes = std::fs::read(path)?;
            digests
                .push((path.display().to_string(), exodyn_report::provenance::sha256_hex(&bytes)));
            (t, q, Some(v), Some(a), path.clone())
        }
        _ => unreachable!("exactly one trial source, checked above"),
    };
    let lowpass = (!args.no_lowpass && v.is_none()).then_some(args.lowpass_hz);
    let load = args.upper_body.build(&model, &time, lowpass, &mut digests)?;
    let stage_spec = if stages.is_empty() {
        let name = args.stage_point.clone().unwrap_or_else(|| "MT5".into());
        let point = model.frame_id(&name).with_context(|| {
            format!(
                "--stage-point {name}: the model {} has no frame or marker {name} (give --stage-point FRAME or --stages t0,t1,...)",
                model.name()
            )
        })?;
        let method = match args.stage_method {
            StageMethodArg::Threshold => StageMethod::Threshold(args.stage_threshold),
            StageMethodArg::Minima => StageMethod::Minima(args.stage_count),
        };
        Stages::Detect { point, method }
    } else {
        Stages::Given(stages.to_vec())
    };
    let settings = BalanceSettings { lowpass_hz: lowpass, frame: args.frame };
    let motion = match (&v, &a) {
        (Some(v), Some(a)) => TrialMotion::States { time: &time, q: &q, v, a },
        _ => TrialMotion::Positions { time: &time, q: &q },
    };
    let loads: Vec<_> = load.into_iter().collect();
    let study = balance_study(&model, motion, &loads, &stage_spec, &settings)
        .with_context(|| format!("balance study of {} on {}", input.display(), model.name()))?;

    // seed 002's layout: per stage and joint, the peak force components and magnitude, and the
    // moments, with their times
    let mut csv = String::from("stage,joint,quantity,start,end,peak,t_peak,max,t_max,min,t_min\n");
    for p in &study.peaks {
        let (joint, quantity) = p.column.split_once("_reaction_").unwrap_or((&p.column, ""));
        let _ = writeln!(
            csv,
            "{},{joint},{quantity},{},{},{},{},{},{},{},{}",
            p.stage, p.span.0, p.span.1, p.peak.0, p.peak.1, p.max.0, p.max.1, p.min.0, p.min.1
        );
    }
    let boundaries =
        study.boundaries.iter().map(|b| format!("{b:.4}")).collect::<Vec<_>>().join(",");
    let mut prov = Provenance::for_this_run()
        .setting("model", model_arg)
        .setting("angle_filter", &study.filter)
        .setting("lowpass_hz", lowpass.map_or("none".into(), |f| f.to_string()))
        .setting("derivatives", if v.is_some() { "given (states)" } else { "central differences on the joint manifolds after filtering" })
        .setting("stages_s", &boundaries)
        .setting(
            "stage_method",
            match &stage_spec {
                Stages::Given(_) => "given (--stages)".to_string(),
                Stages::Detect { method, .. } => format!(
                    "{method:?} on the speed of {}",
                    args.stage_point.as_deref().unwrap_or("MT5")
                ),
            },
        )
        .setting("upper_body_load", args.upper_body.describe())
        .setting("reaction_frame", args.frame.name())
        .unit("time", "s")
        .unit("fx,fy,fz,fmag", "N")
        .unit("mx,my,mz,mmag", "N m")
        .convention("reactions: the force and moment the parent segment (or the ground) applies to the child through each joint, moment about the joint centre; fmag, mmag their magnitudes")
        .convention("stage k spans [t_(k-1), t_k]; a sample on a boundary belongs to both stages; peak = the value of largest magnitude");
    for (name, d) in &digests {
        prov.add_input_digest(name, d.clone());
    }
    exodyn_report::write_with_sidecar(output, csv.as_str(), &prov, force)?;
    if let Some(path) = &args.reactions {
        let text = exodyn_mocap::write_sto(&study.reactions.to_table()?, &prov.sto_lines())?;
        exodyn_report::write_atomic(path, text.as_bytes(), force)?;
    }

    let n_st = study.boundaries.len() - 1;
    println!(
        "balance recovery of {} on {} ({} frames analysed; angles filtered: {})",
        input.display(),
        model.name(),
        study.reactions.time.len(),
        study.filter
    );
    println!("stages [s]: {boundaries}");
    println!("upper body: {}", args.upper_body.describe());
    let mut head = format!("  {:<12} {:<5}", "joint", "");
    for s in 1..=n_st {
        let _ = write!(head, " {:>20}", format!("stage {s} peak (t)"));
    }
    println!("{head}   largest");
    for j in model.joints() {
        for (q, unit) in [("fmag", "N"), ("mmag", "N m")] {
            let col = format!("{}_reaction_{q}", j.name);
            let mut line =
                format!("  {:<12} {:<5}", j.name, if q == "fmag" { "|F|" } else { "|M|" });
            let mut best = (0usize, 0.0f64);
            for p in study.peaks.iter().filter(|p| p.column == col) {
                let _ = write!(line, " {:>12.2} ({:.3} s)", p.peak.0, p.peak.1);
                if p.peak.0.abs() > best.1.abs() {
                    best = (p.stage, p.peak.0);
                }
            }
            println!("{line}   {:.2} {unit} in stage {}", best.1, best.0);
        }
    }
    println!("wrote {}", output.display());
    if let Some(path) = &args.reactions {
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// Joint angles from a marker trial: the model's marker frames named as the trial's markers,
/// fitted frame by frame (warm start from the previous frame). Returns the frame times [s] and
/// the configurations (row-major).
fn marker_ik(model: &exodyn_model::Model, path: &Path) -> anyhow::Result<(Vec<f64>, Vec<f64>)> {
    use exodyn_kinetics::ik::{IkOptions, MarkerIk};
    let trial = exodyn_mocap::read_trial(path)?;
    let names: Vec<String> = model
        .frames()
        .iter()
        .filter(|f| f.kind == exodyn_model::FrameKind::Marker)
        .map(|f| f.name.clone())
        .filter(|n| trial.markers.index_of(n).is_some())
        .collect();
    if names.is_empty() {
        bail!(
            "{}: none of the model {}'s markers is in the trial (model markers: {}; trial: {})",
            path.display(),
            model.name(),
            model
                .frames()
                .iter()
                .filter(|f| f.kind == exodyn_model::FrameKind::Marker)
                .map(|f| f.name.as_str())
                .collect::<Vec<_>>()
                .join(", "),
            trial.markers.labels.join(", ")
        );
    }
    let idx: Vec<usize> = names.iter().filter_map(|n| trial.markers.index_of(n)).collect();
    let mut ik = MarkerIk::new(model, &names, &vec![1.0; names.len()])?;
    let scale = trial.point_units.to_metres();
    let nf = trial.markers.n_frames;
    let nq = model.nq();
    let mut q = model.neutral_q();
    let mut out = Vec::with_capacity(nf * nq);
    let mut targets = vec![nalgebra::Vector3::zeros(); names.len()];
    let opts = IkOptions::default();
    for f in 0..nf {
        for (t, &m) in targets.iter_mut().zip(&idx) {
            let p = trial.markers.get(f, m);
            *t = nalgebra::Vector3::new(p[0] * scale, p[1] * scale, p[2] * scale);
        }
        ik.solve(model, &mut q, &targets, &opts).with_context(|| {
            format!("{}: inverse kinematics at frame {}", path.display(), f + trial.first_frame)
        })?;
        out.extend_from_slice(&q);
    }
    let time =
        (0..nf).map(|f| (trial.first_frame.saturating_sub(1) + f) as f64 / trial.rate_hz).collect();
    Ok((time, out))
}
