//! Actuator requirements per joint (`exodyn device actuator`): peak/RMS torque, speed, power,
//! work and the torque–speed envelope of each joint's angle and moment over the window.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Context;
use exodyn_device::actuator::{ActuatorRequirements, requirements};
use exodyn_report::Provenance;

use super::table::provenance;
use super::window::{Analysis, Want, Window, input_paths, inputs, select, source_name};
use crate::UsageError;

/// Options of `exodyn device actuator`.
#[derive(Debug, Clone)]
pub struct ActuatorOptions {
    /// Input table with the moment columns (CSV/STO); or `window.analysis`.
    pub input: Option<PathBuf>,
    /// Table with the angle columns, if not in `input` (same rows and times).
    pub angles: Option<PathBuf>,
    /// Analysis folder and window.
    pub window: Window,
    /// Joints as NAME=ANGLE_COLUMN,MOMENT_COLUMN (angle in rad or deg as the file says, moment
    /// [N m]); with an analysis also just NAME.
    pub joints: Vec<String>,
    /// CSV angles are in degrees (an STO/MOT header's inDegrees decides for it).
    pub degrees: bool,
    /// Correction (safety) factor applied to the torque [-].
    pub factor: f64,
}

/// The requirements of every joint.
pub struct Actuator {
    /// CSV: one row per joint (torques N m, speeds rad/s, powers W, work J).
    pub csv: String,
    /// CSV of the torque–speed envelope: joint, speed [rad/s], torque [N m].
    pub envelope_csv: String,
    /// Provenance of both CSVs.
    pub provenance: Provenance,
    /// The input's name for messages (the file, or the analysis folder and side).
    pub source: String,
    /// The window, said.
    pub window: String,
    /// Rows of the window.
    pub rows: usize,
    /// Duration of the window [s].
    pub duration_s: f64,
    /// Per joint: its name and requirements.
    pub joints: Vec<(String, ActuatorRequirements)>,
}

/// The requirements of `o.joints` over the window.
pub fn actuator(o: &ActuatorOptions) -> anyhow::Result<Actuator> {
    let analysis = Analysis::open(&o.window)?;
    let (min, ain) = inputs(&o.input, &o.angles, analysis.as_ref())?;
    let scale = ain.angle_scale(o.degrees)?;
    let mut names = Vec::new();
    let mut wants = Vec::new();
    for spec in &o.joints {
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
    let sel = select(&wants, &o.window, analysis.as_ref())?;
    let time = &sel.time;
    let source = source_name(&o.input, analysis.as_ref());
    let mut out = String::from(
        "joint,factor,max_torque,min_torque,peak_torque,t_peak_torque,rms_torque,peak_speed,t_peak_speed,peak_positive_power,t_peak_positive_power,peak_negative_power,t_peak_negative_power,positive_work,negative_work,net_work\n",
    );
    let mut env = String::from("joint,speed,torque\n");
    let mut joints = Vec::with_capacity(names.len());
    for (k, name) in names.into_iter().enumerate() {
        let (angle, moment) = (&sel.values[2 * k], &sel.values[2 * k + 1]);
        let r = requirements(time, angle, moment, None, o.factor)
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
        joints.push((name, r));
    }
    let ins = input_paths(&o.input, &o.angles, analysis.as_ref());
    let prov = provenance(&ins.iter().map(PathBuf::as_path).collect::<Vec<_>>())?
        .setting("window", &sel.describe)
        .setting("input_angles_in", if scale != 1.0 { "deg (converted to rad)" } else { "rad" })
        .setting("factor", o.factor)
        .setting("joints", o.joints.join(" "))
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
    Ok(Actuator {
        csv: out,
        envelope_csv: env,
        provenance: prov,
        source,
        window: sel.describe,
        rows: time.len(),
        duration_s: time[time.len() - 1] - time[0],
        joints,
    })
}
