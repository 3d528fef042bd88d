//! OpenSim's inverse kinematics on an `.osim` model as a library call (`exodyn ik --model
//! M.osim`): the model (read and compiled beside the trial and the IK setup), OpenSim's IK
//! problem (weighted markers, coordinate tasks, locked and clamped coordinates,
//! `exodyn_kinetics::osim_ik`) solved frame by frame, and OpenSim's `.mot` layout of the result
//! (coordinates in OpenSim's order, rotational in degrees) with the marker errors.

use std::path::PathBuf;

use anyhow::Context;
use exodyn_kinetics::ik_tasks::IkSetup;
use exodyn_kinetics::osim_ik::{IkTrialResult, opensim_options};
use exodyn_model::osim::MotionType;
use exodyn_report::Provenance;

use crate::UsageError;
use crate::gait_step::read_any_trial;
use crate::osim_input::{bind_osim_ik, read_model_beside};

/// Options of OpenSim IK (`exodyn ik` with a `.osim` model, without its outputs).
#[derive(Debug, Clone, Default)]
pub struct OsimIkOptions {
    /// The OpenSim model (.osim).
    pub model: PathBuf,
    /// Marker trial (.trc, .c3d), in the model's frame as OpenSim expects it (y up).
    pub trial: PathBuf,
    /// OpenSim IK setup (InverseKinematicsTool XML): marker weights, coordinate tasks, time
    /// range. Default: every model marker found in the trial at weight 1.
    pub setup: Option<PathBuf>,
    /// Coordinates file for the setup's from-file coordinate tasks (default: the setup's).
    pub coordinates: Option<PathBuf>,
    /// First time to solve [s] (default: the setup's range, else the first frame).
    pub start: Option<f64>,
    /// Last time to solve [s] (default: the setup's range, else the last frame).
    pub end: Option<f64>,
}

/// The result of [`osim_ik`].
#[derive(Debug, Clone)]
pub struct OsimIkRun {
    /// Coordinates over time: OpenSim's order, rotational [deg], translational [m].
    pub coordinates: exodyn_mocap::Table,
    /// The `.mot` text of [`OsimIkRun::coordinates`], provenance in its header.
    pub coordinates_sto: String,
    /// Marker errors per frame: total squared error [m²], RMS [m], max [m].
    pub marker_errors: exodyn_mocap::Table,
    /// The `.sto` text of [`OsimIkRun::marker_errors`].
    pub marker_errors_sto: String,
    /// The solver's per-frame result (q in the model's units, iterations, failures).
    pub solution: IkTrialResult,
    /// Markers tracked.
    pub markers: Vec<String>,
    /// Number of coordinate tasks.
    pub coordinate_tasks: usize,
    /// Markers of the model not tracked, with the reason.
    pub untracked: Vec<(String, &'static str)>,
    /// The reader's note on what of the model was skipped.
    pub skipped: Option<String>,
    /// Warnings of the trial reader (`FILE: warning`).
    pub read_warnings: Vec<String>,
}

/// Solves OpenSim's IK problem of `args.model` on the markers of `args.trial`.
pub fn osim_ik(args: &OsimIkOptions) -> anyhow::Result<OsimIkRun> {
    for (name, v) in [("--start", args.start), ("--end", args.end)] {
        if v.is_some_and(|t| !t.is_finite()) {
            return Err(UsageError(format!("{name} must be a finite time in s")).into());
        }
    }
    let model_path = args.model.clone();
    let ((osim, model, model_digest), (setup, trial, digests)) =
        read_model_beside(&model_path, || -> anyhow::Result<_> {
            let setup = match &args.setup {
                Some(p) => Some(IkSetup::read(p)?),
                None => None,
            };
            let (trial, read_warnings) = read_any_trial(&args.trial)?;
            let mut digests = Vec::new();
            for p in std::iter::once(&args.trial).chain(&args.setup) {
                let bytes = std::fs::read(p).with_context(|| format!("reading {}", p.display()))?;
                digests
                    .push((p.display().to_string(), exodyn_report::provenance::sha256_hex(&bytes)));
            }
            Ok((setup, (trial, read_warnings), digests))
        })?;
    let (trial, read_warnings) = trial;
    let range = setup.as_ref().and_then(|s| s.time_range);
    let start = args.start.or(range.map(|r| r[0]));
    let end = args.end.or(range.map(|r| r[1]));
    if let (Some(s), Some(e)) = (start, end)
        && s > e
    {
        return Err(UsageError(format!("start {s} s is after end {e} s")).into());
    }
    let labels = trial.markers.labels.clone();
    let mut problem =
        bind_osim_ik(&osim, &model, setup.as_ref(), &labels, &model_path, &args.trial)?;
    let coordinates_file =
        args.coordinates.clone().or_else(|| setup.as_ref().and_then(|s| s.coordinate_file.clone()));
    let coordinates = match (&coordinates_file, problem.from_file.is_empty()) {
        (Some(p), false) => Some(exodyn_mocap::read_sto(p)?),
        _ => None,
    };
    let r = problem.solve_trial(
        &osim,
        &model,
        &trial,
        (start, end),
        coordinates.as_ref(),
        &opensim_options(),
    )?;
    if r.time.is_empty() {
        anyhow::bail!(
            "{}: no frame between {} s and {} s (hint: check --start/--end or the setup's time_range)",
            args.trial.display(),
            start.map_or("the start".into(), |t| t.to_string()),
            end.map_or("the end".into(), |t| t.to_string())
        );
    }

    // OpenSim's IK .mot: coordinates in OpenSim's order, rotational in degrees
    let names: Vec<String> = osim.coordinates.iter().map(|c| c.name.clone()).collect();
    let index: Vec<(usize, f64)> = osim
        .coordinates
        .iter()
        .map(|c| {
            let i = model
                .q_index(&c.name)
                .with_context(|| format!("coordinate {} is not in the compiled model", c.name))?;
            let f =
                if c.motion == MotionType::Rotational { 180.0 / std::f64::consts::PI } else { 1.0 };
            Ok((i, f))
        })
        .collect::<anyhow::Result<_>>()?;
    let mut table = exodyn_mocap::Table::new("Coordinates", names, true);
    let nq = model.nq();
    let mut row = vec![0.0; index.len()];
    for (k, &t) in r.time.iter().enumerate() {
        let q = &r.q[k * nq..(k + 1) * nq];
        for (v, &(i, f)) in row.iter_mut().zip(&index) {
            *v = q[i] * f;
        }
        table.push_row(t, &row)?;
    }
    let weights = problem
        .markers
        .iter()
        .zip(&problem.weights)
        .map(|(m, w)| format!("{m}={w}"))
        .collect::<Vec<_>>()
        .join(" ");
    let tasks = problem
        .coordinate_tasks
        .iter()
        .map(|(c, w, v)| if v.is_nan() { format!("{c}={w}@file") } else { format!("{c}={w}@{v}") })
        .collect::<Vec<_>>()
        .join(" ");
    let mut prov = Provenance::for_this_run()
        .unit("time", "s")
        .unit("rotational coordinates", "deg")
        .unit("translational coordinates", "m")
        .setting("model", model_path.display().to_string())
        .setting("solver", "Levenberg-Marquardt, analytic point Jacobians, warm start from the previous frame (first frame from the default values), stop at a step below 1e-10 or a relative cost decrease below 1e-10; clamped coordinates by active set + projection (docs/theory/opensim-ik.md)")
        .setting("marker_weights", weights)
        .setting("coordinate_tasks (name=weight@reference rad or m)", if tasks.is_empty() { "none".to_string() } else { tasks })
        .setting("locked", if problem.locked.is_empty() { "none".to_string() } else { problem.locked.join(" ") })
        .setting("clamped", if problem.clamped.is_empty() { "none".to_string() } else { problem.clamped.join(" ") })
        .setting("time_range", format!("{} {}", r.time[0], r.time[r.time.len() - 1]))
        .setting("marker_filter", "none (as OpenSim's IK tool)")
        .convention("coordinates as OpenSim defines them (columns in OpenSim's coordinate order; joint angles of the child body relative to the parent)")
        .convention("lab frame: the trial's own (OpenSim: y up)");
    for (name, digest) in std::iter::once(model_digest).chain(digests) {
        prov.add_input_digest(&name, digest);
    }
    if let (Some(p), Some(_)) = (&coordinates_file, &coordinates) {
        prov.add_input(p)?;
    }
    let lines = prov.sto_lines();
    let coordinates_sto = exodyn_mocap::write_sto(&table, &lines)?;
    let errors = {
        let mut errors = exodyn_mocap::Table::new(
            "Model Marker Errors from IK",
            vec![
                "total_squared_error".into(),
                "marker_error_RMS".into(),
                "marker_error_max".into(),
            ],
            false,
        );
        for (k, &t) in r.time.iter().enumerate() {
            errors.push_row(t, &[r.squared_error[k], r.rms[k], r.max[k]])?;
        }
        errors
    };
    let mut lines = lines.clone();
    lines.push("# units: total_squared_error m^2 (unweighted sum over the markers used), marker_error_RMS m, marker_error_max m".into());
    let errors_sto = exodyn_mocap::write_sto(&errors, &lines)?;
    Ok(OsimIkRun {
        coordinates: table,
        coordinates_sto,
        marker_errors: errors,
        marker_errors_sto: errors_sto,
        solution: r,
        markers: problem.markers.clone(),
        coordinate_tasks: problem.coordinate_tasks.len(),
        untracked: problem.untracked.clone(),
        skipped: osim.skipped_note(),
        read_warnings,
    })
}
