//! Seed 002's balance-recovery study of a trial on a model (`exodyn device balance --model`):
//! the trial's joint angles (coordinates table, states CSV or markers fitted frame by frame),
//! low-pass filtered and differentiated, the joint reactions with the upper body's load, the
//! motion split into stages (given, or found from the speed of a model frame), and the peak
//! joint forces and moments of every stage with their times (seed 002's layout).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use exodyn_device::balance_stages::StageMethod;
use exodyn_device::balance_study::{
    BalanceSettings, BalanceStudy, Stages, TrialMotion, balance_study,
};
use exodyn_kinetics::body_load::BodyLoad;
use exodyn_kinetics::joint_reactions::ReactionFrame;
use exodyn_model::Model;
use exodyn_report::Provenance;

use crate::states::States;

/// Where the trial's motion comes from.
#[derive(Debug, Clone)]
pub enum MotionSource {
    /// Joint angles over time (.mot/.sto/.csv with the model's coordinate names; degrees when
    /// the header says inDegrees=yes, else rad and m); uniformly sampled.
    Coordinates(PathBuf),
    /// A states CSV (time, q:<coordinate>, v:<dof>, a:<dof>; SI), used as given.
    States(PathBuf),
    /// Markers (.trc or .c3d) fitted by the model's markers of the same names.
    Markers(PathBuf),
}

/// The trial's motion read.
#[derive(Debug, Clone)]
pub struct BalanceMotion {
    /// Frame times [s].
    pub time: Vec<f64>,
    /// Configurations (row-major, nq per frame; rad, m).
    pub q: Vec<f64>,
    /// Velocities (states only).
    pub v: Option<Vec<f64>>,
    /// Accelerations (states only).
    pub a: Option<Vec<f64>>,
    /// The file read.
    pub input: PathBuf,
    /// (file, SHA-256) of what was read.
    pub digests: Vec<(String, String)>,
}

/// Reads the motion of `model` from `source`; `rotational[c]` says whether coordinate `c` is
/// an angle (converted from degrees when a coordinates file's header says inDegrees=yes).
pub fn read_motion(
    model: &Model,
    source: &MotionSource,
    rotational: &[bool],
) -> anyhow::Result<BalanceMotion> {
    let (nq, nv) = (model.nq(), model.nv());
    let mut digests: Vec<(String, String)> = Vec::new();
    let (coordinates, states_path, markers) = match source {
        MotionSource::Coordinates(p) => (Some(p.clone()), None, None),
        MotionSource::States(p) => (None, Some(p.clone()), None),
        MotionSource::Markers(p) => (None, None, Some(p.clone())),
    };
    let (time, q, v, a, input) = match (&coordinates, &states_path) {
        (None, None) => {
            let path = markers.as_ref().context("markers")?;
            let bytes =
                std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
            digests
                .push((path.display().to_string(), exodyn_report::provenance::sha256_hex(&bytes)));
            let (time, q) = marker_ik(model, path)?;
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
            // degrees → rad for the rotational coordinates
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
    Ok(BalanceMotion { time, q, v, a, input, digests })
}

/// Options of the study.
#[derive(Debug, Clone)]
pub struct BalanceStudyOptions {
    /// How the model was given, for the provenance.
    pub model_label: String,
    /// Stage boundaries t0,…,tn [s]; empty: found from the speed of `stage_point`.
    pub stages: Vec<f64>,
    /// Model frame whose speed finds the stages (default MT5).
    pub stage_point: Option<String>,
    /// How the stages are found from that speed.
    pub stage_method: StageMethod,
    /// Axes of the reported reactions.
    pub frame: ReactionFrame,
    /// The upper body's load, described for the provenance.
    pub upper_body: String,
    /// Also make the joint reactions over time as an STO.
    pub reactions: bool,
}

/// A study's outputs.
pub struct BalanceRun {
    /// CSV: stage, joint, quantity, start, end, peak, t_peak, max, t_max, min, t_min (s, N,
    /// N m).
    pub csv: String,
    /// Provenance of the outputs.
    pub provenance: Provenance,
    /// The joint reactions over time (STO text), when asked.
    pub reactions_sto: Option<String>,
    /// The stage boundaries [s], said (4 decimals, comma-separated).
    pub boundaries: String,
    /// The study (reactions, boundaries, peaks, the filter used).
    pub study: BalanceStudy,
}

/// The joint angles' low-pass cut-off [Hz] the study uses: none for given states or when
/// filtering is off.
pub fn angle_lowpass(motion: &BalanceMotion, lowpass_hz: f64, no_lowpass: bool) -> Option<f64> {
    (!no_lowpass && motion.v.is_none()).then_some(lowpass_hz)
}

/// Runs the study of `m` on `model` with the upper body's `loads`; `lowpass` from
/// [`angle_lowpass`]; `extra_digests` (the load files) are recorded after the motion's.
pub fn run_study(
    model: &Model,
    m: &BalanceMotion,
    loads: &[BodyLoad],
    lowpass: Option<f64>,
    extra_digests: &[(String, String)],
    o: &BalanceStudyOptions,
) -> anyhow::Result<BalanceRun> {
    let stage_spec = if o.stages.is_empty() {
        let name = o.stage_point.clone().unwrap_or_else(|| "MT5".into());
        let point = model.frame_id(&name).with_context(|| {
            format!(
                "--stage-point {name}: the model {} has no frame or marker {name} (give --stage-point FRAME or --stages t0,t1,...)",
                model.name()
            )
        })?;
        let method = o.stage_method;
        Stages::Detect { point, method }
    } else {
        Stages::Given(o.stages.clone())
    };
    let settings = BalanceSettings { lowpass_hz: lowpass, frame: o.frame };
    let (time, q, v, input) = (&m.time, &m.q, &m.v, &m.input);
    let motion = match (&m.v, &m.a) {
        (Some(v), Some(a)) => TrialMotion::States { time, q, v, a },
        _ => TrialMotion::Positions { time, q },
    };
    let study = balance_study(model, motion, loads, &stage_spec, &settings)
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
        .setting("model", &o.model_label)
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
                    o.stage_point.as_deref().unwrap_or("MT5")
                ),
            },
        )
        .setting("upper_body_load", &o.upper_body)
        .setting("reaction_frame", o.frame.name())
        .unit("time", "s")
        .unit("fx,fy,fz,fmag", "N")
        .unit("mx,my,mz,mmag", "N m")
        .convention("reactions: the force and moment the parent segment (or the ground) applies to the child through each joint, moment about the joint centre; fmag, mmag their magnitudes")
        .convention("stage k spans [t_(k-1), t_k]; a sample on a boundary belongs to both stages; peak = the value of largest magnitude");
    for (name, d) in m.digests.iter().chain(extra_digests) {
        prov.add_input_digest(name, d.clone());
    }
    let reactions_sto = if o.reactions {
        Some(exodyn_mocap::write_sto(&study.reactions.to_table()?, &prov.sto_lines())?)
    } else {
        None
    };
    Ok(BalanceRun { csv, provenance: prov, reactions_sto, boundaries, study })
}
/// Joint angles from a marker trial: the model's marker frames named as the trial's markers,
/// fitted frame by frame (warm start from the previous frame). Returns the frame times [s] and
/// the configurations (row-major).
pub fn marker_ik(model: &exodyn_model::Model, path: &Path) -> anyhow::Result<(Vec<f64>, Vec<f64>)> {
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
