//! `exodyn ik`: least-squares inverse kinematics of a marker trial (Levenberg–Marquardt with the
//! engine's Jacobians, warm-started frame to frame), two model sources in one command:
//!
//! - `--model M.osim [--setup Setup_IK.xml] [--start T --end T]`: OpenSim's IK problem
//!   (docs/theory/opensim-ik.md): the setup's weighted marker and coordinate tasks, the model's
//!   locked and clamped coordinates; writes a `.mot` as OpenSim's IK tool does (time, then the
//!   coordinates in OpenSim's order, rotational ones in degrees, `inDegrees=yes`), which
//!   `exodyn id --coordinates` reads; `--marker-errors` writes OpenSim's
//!   `total_squared_error`, `marker_error_RMS`, `marker_error_max` per frame.
//! - `--model lower_body_3d` (preset, the default): the preset's markers with unit weights,
//!   generalized coordinates in rad and m (quaternions for spherical joints) and the marker RMS
//!   error per frame. The preset is not scaled to the subject yet: on real trials the marker
//!   errors show the mismatch.
//! - `--model FILE.toml`: an exodyn model file (docs/model-format.md), e.g. the subject's
//!   `lower_body_3d_scaled.toml` that `exodyn analyze --model lower_body_3d` writes, used as
//!   given: its marker frames (`kind = "marker"`) found in the trial, unit weights; the same
//!   output as the preset's.

use std::path::{Path, PathBuf};

use anyhow::Context;
use exodyn_kinetics::ik::{IkOptions, MarkerIk};
use exodyn_kinetics::presets::{lower_body_3d, lower_body_3d_markers};
use exodyn_model::{JointModel, Model};
use exodyn_report::{OutputSet, Provenance, write_atomic};
use nalgebra::Vector3;

use crate::commands::gait::read_any_trial;
use crate::exit::UsageError;
use exodyn_pipeline::analyze::initial_pelvis;
use exodyn_pipeline::ik::{OsimIkOptions, osim_ik};
use exodyn_pipeline::toml_input::{is_toml, read_toml_model};

/// Arguments of `exodyn ik`.
#[derive(clap::Args)]
pub struct Args {
    /// Marker trial (.c3d or .trc), lab frame y up (OpenSim convention) unless --z-up.
    pub trial: PathBuf,
    /// Model: an OpenSim model file (.osim, with its MarkerSet), an exodyn model file (.toml with
    /// marker frames, e.g. the lower_body_3d_scaled.toml of `exodyn analyze`), or the preset
    /// lower_body_3d (Plug-in-Gait-like markers RASI LASI RPSI LPSI, per side THI KNE TIB ANK
    /// HEE TOE MT5).
    #[arg(long, default_value = "lower_body_3d")]
    pub model: String,
    /// .osim only: OpenSim IK setup (InverseKinematicsTool XML): marker and coordinate task
    /// weights, time range. Without it every model marker in the trial has weight 1.
    #[arg(long)]
    pub setup: Option<PathBuf>,
    /// .osim only: first time solved [s] (default: the setup's time range, else the trial's).
    #[arg(long)]
    pub start: Option<f64>,
    /// .osim only: last time solved [s] (default: the setup's time range, else the trial's).
    #[arg(long)]
    pub end: Option<f64>,
    /// .osim only: coordinates file for from_file coordinate tasks (default: the setup's
    /// <coordinate_file>).
    #[arg(long)]
    pub coordinates: Option<PathBuf>,
    /// .osim only: also write per-frame marker errors (.sto: total_squared_error [m²],
    /// marker_error_RMS [m], marker_error_max [m], as OpenSim's _ik_marker_errors.sto).
    #[arg(long)]
    pub marker_errors: Option<PathBuf>,
    /// The trial's lab frame has z up (Vicon): rotate it to y up before solving.
    #[arg(long)]
    pub z_up: bool,
    /// Output .mot file: .osim: OpenSim's IK layout (degrees); preset or .toml: generalized coordinates
    /// in rad and m plus marker_rms_m per frame.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Replace an existing output file.
    #[arg(long)]
    pub force: bool,
}

/// Runs `exodyn ik`: the OpenSim problem for a `.osim` model, the preset otherwise.
pub fn run(args: Args) -> anyhow::Result<()> {
    let is_osim =
        Path::new(&args.model).extension().is_some_and(|e| e.eq_ignore_ascii_case("osim"));
    if is_osim {
        return run_osim(args);
    }
    if args.setup.is_some()
        || args.start.is_some()
        || args.end.is_some()
        || args.coordinates.is_some()
        || args.marker_errors.is_some()
    {
        return Err(UsageError(
            "--setup, --start, --end, --coordinates and --marker-errors need a .osim model".into(),
        )
        .into());
    }
    let trial_path = args.trial.clone();
    if is_toml(&args.model) {
        // The model file beside the trial (each read once).
        let path = PathBuf::from(&args.model);
        let (file, trial) = std::thread::scope(|scope| {
            let job = scope.spawn(|| read_toml_model(&path));
            let trial = read_trial_once(&trial_path);
            let file = job.join().unwrap_or_else(|_| {
                Err(anyhow::anyhow!("reading {}: the reader failed", path.display()))
            });
            (file, trial)
        });
        let (file, (trial, trial_digest)) = (file?, trial?);
        let names = file.marker_names();
        if names.is_empty() {
            anyhow::bail!(
                "{}: the model has no marker frames, so IK has nothing to track (hint: add [[frame]] tables with kind = \"marker\" named as the trial's markers, docs/model-format.md; or use the lower_body_3d_scaled.toml that `exodyn analyze --model lower_body_3d` writes)",
                file.path.display()
            );
        }
        let setting = format!("{} (exodyn model file, used as given)", file.describe());
        let digests = [file.digest(), (trial_path.display().to_string(), trial_digest)];
        return solve_markers(&args, &trial, &file.model, &names, setting, &digests);
    }
    if args.model != "lower_body_3d" {
        return Err(UsageError(format!(
            "--model {}: the available preset is lower_body_3d; or give an exodyn model file (.toml) or an OpenSim model (.osim)",
            args.model
        ))
        .into());
    }
    let (trial, digest) = read_trial_once(&args.trial)?;
    let model = lower_body_3d().compile().context("compiling the lower_body_3d preset")?;
    let names = lower_body_3d_markers();
    let digests = [(args.trial.display().to_string(), digest)];
    solve_markers(&args, &trial, &model, &names, "lower_body_3d preset (unscaled)".into(), &digests)
}

/// A marker trial and the SHA-256 of the bytes it was parsed from (a C3D or TRC is read once;
/// another format through [`read_any_trial`], then digested).
fn read_trial_once(path: &Path) -> anyhow::Result<(exodyn_mocap::Trial, String)> {
    let is = |e: &str| path.extension().is_some_and(|x| x.eq_ignore_ascii_case(e));
    if !(is("c3d") || is("trc")) {
        let trial = read_any_trial(path)?;
        let bytes = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
        return Ok((trial, exodyn_report::provenance::sha256_hex(&bytes)));
    }
    let bytes = std::fs::read(path).with_context(|| format!("reading trial {}", path.display()))?;
    let digest = exodyn_report::provenance::sha256_hex(&bytes);
    let trial = if is("c3d") {
        let f = exodyn_mocap::c3d::read_c3d_bytes(&bytes)
            .map_err(|e| e.in_file(path))
            .with_context(|| format!("reading trial {}", path.display()))?;
        for w in &f.warnings {
            eprintln!("warning: {}: {w}", path.display());
        }
        f.trial
    } else {
        let text = exodyn_mocap::io::text_from_slice(&bytes);
        exodyn_mocap::trc::parse_trc(&text, path)
            .with_context(|| format!("reading trial {}", path.display()))?
            .0
    };
    Ok((trial, digest))
}

/// IK of the trial's markers named `names` (model marker frames) over `model`, unit weights,
/// warm-started frame to frame; writes the coordinates and the marker RMS per frame.
/// `model_setting` names the model in the provenance; `digests` are the `(path, SHA-256)` of the
/// files read (the model file when there is one, the trial).
fn solve_markers(
    args: &Args,
    trial: &exodyn_mocap::Trial,
    model: &Model,
    names: &[String],
    model_setting: String,
    digests: &[(String, String)],
) -> anyhow::Result<()> {
    // Trial column of each model marker (exact label, or after a `Subject:` prefix).
    let columns: Vec<Option<usize>> = names
        .iter()
        .map(|n| {
            trial
                .markers
                .labels
                .iter()
                .position(|l| l.rsplit(':').next().unwrap_or(l).trim().eq_ignore_ascii_case(n))
        })
        .collect();
    let missing: Vec<&str> =
        names.iter().zip(&columns).filter(|(_, c)| c.is_none()).map(|(n, _)| n.as_str()).collect();
    let found = columns.iter().filter(|c| c.is_some()).count();
    if found < 6 {
        anyhow::bail!(
            "{}: only {found} of the model's {} markers are in the trial (missing: {}); IK needs at least 6",
            args.trial.display(),
            names.len(),
            missing.join(" ")
        );
    }
    let mut ik = MarkerIk::new(model, names, &vec![1.0; names.len()])?;
    let scale = trial.to_metres();
    let n = trial.markers.n_frames;
    let nm = trial.markers.n_markers();
    let mut cols: Vec<String> = model.q_names().to_vec();
    cols.push("marker_rms_m".into());
    let mut table = exodyn_mocap::Table::new("Coordinates", cols, false);
    let mut q = model.neutral_q();
    let mut targets = vec![Vector3::zeros(); names.len()];
    let t0 = exodyn_mocap::io::frame_time(trial, 0);
    let (mut solved, mut rms_sum, mut worst) = (0usize, 0.0, 0.0f64);
    let mut row = vec![0.0; model.nq() + 1];
    let mut started = false;
    // Markers on the root segment, for the first frame's start.
    let on_root: Vec<bool> = names
        .iter()
        .map(|n| {
            model
                .frame_id(n)
                .and_then(|f| model.frames().get(f.0))
                .is_some_and(|f| f.segment.0 == 0)
        })
        .collect();
    let free_root = model.joints().first().is_some_and(|j| matches!(j.model, JointModel::Free));
    for f in 0..n {
        for (t, c) in targets.iter_mut().zip(&columns) {
            *t = match c {
                Some(m) => {
                    let i = (f * nm + m) * 3;
                    let p = trial
                        .markers
                        .xyz
                        .get(i..i + 3)
                        .map_or([f64::NAN; 3], |s| [s[0] * scale, s[1] * scale, s[2] * scale]);
                    // z up → y up: (x, y, z) → (x, z, −y).
                    if args.z_up {
                        Vector3::new(p[0], p[2], -p[1])
                    } else {
                        Vector3::new(p[0], p[1], p[2])
                    }
                }
                None => Vector3::new(f64::NAN, f64::NAN, f64::NAN),
            };
        }
        if !started && free_root {
            // Start the floating root at the pelvis pose of its four markers (as `exodyn analyze`
            // does), else at the centroid of the root's markers seen in the first frame.
            started = initial_pelvis(model, names, &targets, &mut q);
            let seen: Vec<&Vector3<f64>> = targets
                .iter()
                .zip(&on_root)
                .filter(|(p, root)| **root && p.iter().all(|v| v.is_finite()))
                .map(|(p, _)| p)
                .collect();
            if !started && !seen.is_empty() {
                let c = seen.iter().fold(Vector3::zeros(), |a, p| a + **p) / seen.len() as f64;
                let po = model.joints()[0].q_offset; // ok: free_root says joint 0 exists
                if let Some(t) = q.get_mut(po..po + 3) {
                    t.copy_from_slice(&[c.x, c.y - 0.05, c.z]);
                }
                started = true;
            }
        }
        let rms = match ik.solve(model, &mut q, &targets, &IkOptions::default()) {
            Ok(r) => {
                solved += 1;
                rms_sum += r.rms;
                worst = worst.max(r.rms);
                r.rms
            }
            Err(_) => f64::NAN, // too few markers in this frame: the row is kept, rms NaN
        };
        row[..model.nq()].copy_from_slice(&q);
        row[model.nq()] = rms;
        table.push_row(t0 + f as f64 / trial.rate_hz, &row)?;
    }
    let mut prov = Provenance::for_this_run()
        .unit("angles", "quaternion components / rad")
        .unit("translations", "m")
        .unit("marker_rms_m", "m")
        .setting("model", model_setting)
        .setting("markers", format!("{found} of the model's {} marker frames found in the trial", names.len()))
        .setting("solver", "Levenberg-Marquardt, unit weights, warm start; first frame from the pelvis markers' pose")
        .setting("marker_filter", "none (the trial's markers as recorded)")
        .setting("lab_frame", if args.z_up { "z up rotated to y up" } else { "y up" })
        .convention("coordinates as the engine defines them (spherical and free joints as unit quaternions w, x, y, z)");
    for (name, digest) in digests {
        prov.add_input_digest(name, digest.clone());
    }
    let text = exodyn_mocap::write_sto(&table, &prov.sto_lines())?;
    write_atomic(&args.output, text.as_bytes(), args.force)?;
    println!(
        "IK: {solved} of {n} frames solved, marker RMS mean {:.4} m, worst {:.4} m ({} of {} model markers found{})",
        if solved > 0 { rms_sum / solved as f64 } else { f64::NAN },
        worst,
        found,
        names.len(),
        if missing.is_empty() {
            String::new()
        } else {
            format!("; missing: {}", missing.join(" "))
        }
    );
    println!("wrote {}", args.output.display());
    Ok(())
}

/// `exodyn ik` on an OpenSim model: OpenSim's IK problem, OpenSim's .mot layout
/// ([`exodyn_pipeline::ik::osim_ik`]).
fn run_osim(args: Args) -> anyhow::Result<()> {
    if args.z_up {
        return Err(UsageError(
            "--z-up is for presets; .osim models use the trial's frame as OpenSim does".into(),
        )
        .into());
    }
    let started = std::time::Instant::now();
    let run = osim_ik(&OsimIkOptions {
        model: PathBuf::from(&args.model),
        trial: args.trial.clone(),
        setup: args.setup.clone(),
        coordinates: args.coordinates.clone(),
        start: args.start,
        end: args.end,
    })?;
    let elapsed = started.elapsed();
    for w in &run.read_warnings {
        eprintln!("warning: {w}");
    }
    let mut out = OutputSet::new(args.force);
    out.add(&args.output, run.coordinates_sto.as_str())?;
    if let Some(path) = &args.marker_errors {
        out.add(path, run.marker_errors_sto.as_str())?;
    }
    out.commit()?;
    let r = &run.solution;

    let solved: Vec<usize> = (0..r.time.len()).filter(|&k| r.rms[k].is_finite()).collect();
    let mean = |v: &[f64]| solved.iter().map(|&k| v[k]).sum::<f64>() / solved.len().max(1) as f64;
    let (worst_k, worst) = solved
        .iter()
        .map(|&k| (k, r.max[k]))
        .fold((0, 0.0f64), |a, b| if b.1 > a.1 { b } else { a });
    println!(
        "exodyn ik: {} of {} frames solved ({:.3}–{:.3} s), {} markers tracked, {} coordinate tasks, in {:.1} ms",
        solved.len(),
        r.time.len(),
        r.time[0],
        r.time[r.time.len() - 1],
        run.markers.len(),
        run.coordinate_tasks,
        elapsed.as_secs_f64() * 1e3
    );
    println!(
        "  marker error: RMS mean {:.2} mm (max over frames {:.2} mm), largest {:.2} mm at t = {:.3} s",
        mean(&r.rms) * 1e3,
        solved.iter().map(|&k| r.rms[k]).fold(0.0, f64::max) * 1e3,
        worst * 1e3,
        r.time[worst_k]
    );
    println!(
        "  iterations per frame: mean {:.1}, max {}",
        solved.iter().map(|&k| r.iterations[k] as f64).sum::<f64>() / solved.len().max(1) as f64,
        r.iterations.iter().max().copied().unwrap_or(0)
    );
    for (name, why) in &run.untracked {
        println!("  not tracked: {name} ({why})");
    }
    for (t, e) in r.failed.iter().take(5) {
        println!("  frame at t = {t:.3} s not solved: {e}");
    }
    if let Some(s) = &run.skipped {
        println!("  {s}");
    }
    println!("  wrote {}", args.output.display());
    if let Some(p) = &args.marker_errors {
        println!("  wrote {}", p.display());
    }
    Ok(())
}
