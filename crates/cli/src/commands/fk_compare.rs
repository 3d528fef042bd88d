//! `exodyn fk-compare TRIAL --model M --states STATES -o rmse.csv`: forward kinematics of a
//! model's markers (end effectors) against the measured markers of a trial, RMSE per marker and
//! axis (seed 001 Fig. 4: C7 and both heels, with the pelvis as the reference).

use super::effort::read_states;
use crate::exit::UsageError;
use anyhow::{Context, bail};
use exodyn_dynamics::{Workspace, fk_positions, frame_pose};
use exodyn_gait::trial_analysis::{GaitOptions, marker_trajectory};
use exodyn_kinetics::segment_frame::fit_rigid;
use exodyn_model::FrameKind;
use exodyn_report::Provenance;
use nalgebra::Vector3;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Arguments of `exodyn fk-compare`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Trial with the measured markers: .c3d or .trc.
    pub trial: PathBuf,
    /// Model with markers (frames of kind marker): a file or `sample:NAME`.
    #[arg(short, long)]
    pub model: String,
    /// The model's states over the trial (as for `effort tme`: STO/MOT with inDegrees, or CSV).
    #[arg(long)]
    pub states: PathBuf,
    /// Markers to compare (comma-separated); default: every model marker the trial has.
    #[arg(long, value_delimiter = ',', value_name = "A,B,C")]
    pub markers: Option<Vec<String>>,
    /// Compare in this segment's frame: at each frame the measured markers are moved by the
    /// rigid transformation that best fits the segment's own markers (≥ 3) onto the model's, as
    /// seed 001 compares with the pelvis as the reference. Default: the lab.
    #[arg(long, value_name = "SEGMENT")]
    pub reference: Option<String>,
    /// Low-pass cut-off [Hz] of the measured markers (default: none).
    #[arg(long = "lowpass-hz", alias = "filter-hz", value_name = "HZ")]
    pub filter_hz: Option<f64>,
    /// Rotational coordinates of a CSV states file are in degrees.
    #[arg(long)]
    pub degrees: bool,
    /// Output CSV: marker, rmse_x, rmse_y, rmse_z, rmse [m], frames.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Overwrite the output.
    #[arg(long)]
    pub force: bool,
}

/// Runs `exodyn fk-compare`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let m = super::model::load_model(&args.model)?;
    let model = &m.model;
    let states = read_states(&args.states, model, args.degrees)?;
    let trial = super::gait::read_any_trial(&args.trial)?;
    let model_markers: Vec<(String, usize)> = model
        .frames()
        .iter()
        .enumerate()
        .filter(|(_, f)| f.kind == FrameKind::Marker)
        .map(|(i, f)| (f.name.clone(), i))
        .collect();
    if model_markers.is_empty() {
        bail!("model {}: it has no markers (frames of kind marker) to compare", args.model);
    }
    let opts = GaitOptions { lowpass_hz: args.filter_hz, ..Default::default() };
    let mut warnings = Vec::new();
    let mut measured = |name: &str| {
        marker_trajectory(&trial, &[name.to_string()], &opts, &mut warnings).map(|t| t.map(|x| x.1))
    };
    let names: Vec<String> = match &args.markers {
        Some(v) => v.clone(),
        None => model_markers.iter().map(|(n, _)| n.clone()).collect(),
    };
    let mut compared = Vec::new();
    for n in &names {
        let Some(&(_, fi)) = model_markers.iter().find(|(k, _)| k == n) else {
            return Err(UsageError(format!(
                "--markers {n}: not a marker of model {} (markers: {})",
                args.model,
                model_markers.iter().map(|(k, _)| k.as_str()).collect::<Vec<_>>().join(", ")
            ))
            .into());
        };
        match measured(n)? {
            Some(t) => compared.push((n.clone(), fi, t)),
            None if args.markers.is_some() => {
                bail!("{}: marker `{n}` is not in the trial", args.trial.display())
            }
            None => {}
        }
    }
    if compared.is_empty() {
        bail!(
            "{}: none of the model's markers ({}) is in the trial",
            args.trial.display(),
            model_markers.iter().map(|(k, _)| k.as_str()).collect::<Vec<_>>().join(", ")
        );
    }
    // the reference segment's markers, for the per-frame alignment
    let reference: Option<Vec<(usize, Vec<[f64; 3]>)>> = match &args.reference {
        None => None,
        Some(seg) => {
            let sid = model.segment_id(seg).ok_or_else(|| {
                anyhow::anyhow!("--reference {seg}: model {} has no such segment", args.model)
            })?;
            let mut v = Vec::new();
            for (n, fi) in &model_markers {
                if model.frames()[*fi].segment == sid
                    && let Some(t) = measured(n)?
                {
                    v.push((*fi, t));
                }
            }
            if v.len() < 3 {
                bail!(
                    "--reference {seg}: {} of its markers are in the trial; 3 are needed to align it",
                    v.len()
                );
            }
            Some(v)
        }
    };
    let rate = trial.rate_hz;
    let t0 = trial.first_frame.saturating_sub(1) as f64 / rate;
    let n_frames = trial.markers.n_frames;
    let mut ws = Workspace::new(model);
    let mut sums = vec![[0.0f64; 3]; compared.len()];
    let mut counts = vec![0usize; compared.len()];
    let mut unmatched = 0usize;
    let mut model_ref = Vec::new();
    let mut meas_ref = Vec::new();
    for (t, q) in states.time.iter().zip(&states.q) {
        // the trial frame at the state's time (C3D time: first frame / rate)
        let f = ((t - t0) * rate).round();
        if !(f >= 0.0 && (f as usize) < n_frames && ((t - t0) * rate - f).abs() < 0.25) {
            unmatched += 1;
            continue;
        }
        let f = f as usize;
        fk_positions(model, &mut ws, q)?;
        let pos = |fi: usize, ws: &Workspace| -> anyhow::Result<Vector3<f64>> {
            Ok(frame_pose(model, ws, exodyn_model::FrameId(fi))?.trans)
        };
        // measured → model alignment of the reference segment
        let align = match &reference {
            None => None,
            Some(r) => {
                model_ref.clear();
                meas_ref.clear();
                for (fi, traj) in r {
                    model_ref.push(pos(*fi, &ws)?);
                    meas_ref.push(Vector3::from(traj[f]));
                }
                fit_rigid(&meas_ref, &model_ref).ok().map(|fit| fit.frame)
            }
        };
        if reference.is_some() && align.is_none() {
            continue;
        }
        for (k, (_, fi, traj)) in compared.iter().enumerate() {
            let mut p = Vector3::from(traj[f]);
            if !p.iter().all(|x| x.is_finite()) {
                continue;
            }
            if let Some(a) = &align {
                p = a.to_lab(&p);
            }
            let d = pos(*fi, &ws)? - p;
            for a in 0..3 {
                sums[k][a] += d[a] * d[a];
            }
            counts[k] += 1;
        }
    }
    if counts.iter().all(|&c| c == 0) {
        bail!(
            "{} and {}: no state row falls on a trial frame (states {:.3}..{:.3} s; trial {:.3}..{:.3} s at {rate} Hz)",
            args.states.display(),
            args.trial.display(),
            states.time.first().copied().unwrap_or(f64::NAN),
            states.time.last().copied().unwrap_or(f64::NAN),
            t0,
            t0 + (n_frames.max(1) - 1) as f64 / rate
        );
    }
    let mut csv = String::from("marker,rmse_x,rmse_y,rmse_z,rmse,frames\n");
    println!(
        "forward kinematics of {} against {} ({} state rows{}), frame: {}",
        args.model,
        args.trial.display(),
        states.time.len(),
        if unmatched > 0 { format!(", {unmatched} off the trial's frames") } else { String::new() },
        args.reference.as_deref().unwrap_or("lab")
    );
    println!("  marker          rmse x      y      z    3-D [mm]  frames");
    for (k, (n, ..)) in compared.iter().enumerate() {
        let c = counts[k].max(1) as f64;
        let r = [sums[k][0] / c, sums[k][1] / c, sums[k][2] / c].map(f64::sqrt);
        let total = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
        let _ = writeln!(csv, "{n},{},{},{},{total},{}", r[0], r[1], r[2], counts[k]);
        println!(
            "  {n:<12} {:>8.1} {:>6.1} {:>6.1} {:>9.1}  {:>6}",
            1e3 * r[0],
            1e3 * r[1],
            1e3 * r[2],
            1e3 * total,
            counts[k]
        );
    }
    let mut prov = Provenance::for_this_run();
    prov.add_input(&args.trial)
        .with_context(|| format!("{}: cannot read", args.trial.display()))?;
    prov.add_input(&args.states)
        .with_context(|| format!("{}: cannot read", args.states.display()))?;
    let prov = prov
        .unit("rmse", "m")
        .setting("model", &args.model)
        .setting("reference", args.reference.as_deref().unwrap_or("lab"))
        .setting("filter_hz", args.filter_hz.map_or("none".into(), |f| f.to_string()))
        .convention("RMSE over the frames where the marker is measured, model forward kinematics minus measured, per lab axis (or the reference segment's aligned frame)");
    exodyn_report::write_with_sidecar(&args.output, csv.as_str(), &prov, args.force)?;
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    println!("wrote {}", args.output.display());
    Ok(())
}
