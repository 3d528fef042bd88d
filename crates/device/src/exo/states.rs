//! From a trial's coordinates to the model's states (q, v, a per frame).
//!
//! Input: an OpenSim coordinates table (`.mot`/`.sto`, e.g. an IK result), angles in degrees or
//! radians as its header's `inDegrees` says, with the columns [`REQUIRED_COLUMNS`]. Each column
//! is low-pass filtered and differentiated as OpenSim's Inverse Dynamics tool does
//! (`exodyn_signal::opensim_id_kinematics`: padded 4th-order IIR low-pass, default 6 Hz, then
//! the quintic interpolating spline and its derivatives at the samples).
//!
//! Mapping to the model (signs): the joint angles are copied with OpenSim's signs (hip flexion
//! +, knee extension + i.e. flexion −, ankle dorsiflexion +; the model's joints are defined so);
//! the HAT's angle is `pelvis_tilt` (default), or with [`StateOptions::hat_follows_lumbar`]
//! `pelvis_tilt + lumbar_extension` (the trunk's) with the model's hip angles the thighs'
//! angles relative to it, `hip_flexion − lumbar_extension` (the hip torque, an interaction
//! moment about z, is the same physical moment either way); the model's base
//! translation is the hip centre, `p_hip = p_pelvis + R(tilt) o` with the hip's offset `o` in
//! the pelvis frame (default gait2354's (−0.0707, −0.0661) m), and its velocity and
//! acceleration follow by the chain rule: `ṗ_hip = ṗ + θ̇ ẑ × R o`,
//! `p̈_hip = p̈ + θ̈ ẑ × R o − θ̇² R o`.

use crate::DeviceError;
use exodyn_mocap::Table;
use exodyn_model::Model;

/// The coordinates a trial must have, in the model's q order.
pub const REQUIRED_COLUMNS: [&str; 9] = [
    "pelvis_tx",
    "pelvis_ty",
    "pelvis_tilt",
    "hip_flexion_r",
    "knee_angle_r",
    "ankle_angle_r",
    "hip_flexion_l",
    "knee_angle_l",
    "ankle_angle_l",
];

/// How the trial's coordinates are filtered and mapped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateOptions {
    /// Low-pass cutoff [Hz] (`None`: no filter, the spline interpolates the samples).
    pub cutoff_hz: Option<f64>,
    /// The hip centre in the pelvis frame (x forward, y up) [m].
    pub hip_offset: [f64; 2],
    /// Kinematics as OpenSim's ID tool computes them (padded IIR + quintic spline, as in the
    /// module docs) instead of the default for evenly sampled trials: a 4th-order zero-lag
    /// Butterworth low-pass at `cutoff_hz` and central differences (O(n), 5–10× faster); uneven
    /// times always take the spline.
    pub opensim_kinematics: bool,
    /// The one-segment HAT turns with the trunk (`pelvis_tilt + lumbar_extension`) instead of
    /// the pelvis.
    pub hat_follows_lumbar: bool,
    /// Read `lumbar_extension` (filtered and differentiated as the other coordinates) into
    /// [`ModelStates::lumbar`] for a kinematically driven torso
    /// ([`super::ExoParameters::with_driven_torso`]); the HAT keeps the pelvis's angle.
    pub driven_torso: bool,
}

impl Default for StateOptions {
    fn default() -> Self {
        StateOptions {
            cutoff_hz: Some(6.0),
            hip_offset: [-0.0707, -0.0661],
            opensim_kinematics: false,
            hat_follows_lumbar: false,
            driven_torso: false,
        }
    }
}

/// The model's states over a trial, row-major `[frame * 9 + k]` in q order.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelStates {
    /// Times [s].
    pub times: Vec<f64>,
    /// Coordinates [m, rad].
    pub q: Vec<f64>,
    /// Velocities [m/s, rad/s].
    pub v: Vec<f64>,
    /// Accelerations [m/s², rad/s²].
    pub a: Vec<f64>,
    /// Per frame `lumbar_extension`, its velocity and acceleration [rad, rad/s, rad/s²] when
    /// [`StateOptions::driven_torso`] (empty otherwise).
    pub lumbar: Vec<[f64; 3]>,
}

impl ModelStates {
    /// Number of frames.
    pub fn n_frames(&self) -> usize {
        self.times.len()
    }

    /// The state of frame `f`.
    pub fn frame(&self, f: usize) -> (&[f64], &[f64], &[f64]) {
        let r = f * 9..(f + 1) * 9;
        (&self.q[r.clone()], &self.v[r.clone()], &self.a[r])
    }

    /// The driven torso's lumbar state of frame `f` ([0; 3] without one).
    pub fn lumbar(&self, f: usize) -> [f64; 3] {
        self.lumbar.get(f).copied().unwrap_or([0.0; 3])
    }
}

/// States from a coordinates table; `source` names the file in messages.
pub fn states_from_table(
    model: &Model,
    table: &Table,
    source: &str,
    options: &StateOptions,
) -> Result<ModelStates, DeviceError> {
    if model.nq() != 9 || model.nv() != 9 {
        return Err(DeviceError::Mismatch { what: "the exo model has 9 coordinates".into() });
    }
    let mut cols = Vec::with_capacity(9);
    for name in REQUIRED_COLUMNS {
        let c = table.column_by_name(name).ok_or_else(|| DeviceError::InvalidInput {
            what: format!("{source}: no column `{name}`"),
            hint: format!(
                "a coordinates file needs the columns {} (OpenSim gait model names)",
                REQUIRED_COLUMNS.join(", ")
            ),
        })?;
        if let Some(i) = c.iter().position(|x| !x.is_finite()) {
            return Err(DeviceError::InvalidInput {
                what: format!(
                    "{source}: column `{name}` is not a finite number at row {} (t = {} s)",
                    i + 1,
                    table.time[i]
                ),
                hint: "fill or trim the gap first".into(),
            });
        }
        cols.push(c);
    }
    let n = table.time.len();
    if n < 4 {
        return Err(DeviceError::TooFewSamples {
            found: n,
            needed: 4,
            context: format!(" in {source}"),
        });
    }
    let deg = if table.in_degrees { std::f64::consts::PI / 180.0 } else { 1.0 };
    let (t0, t1) = (table.time[0], table.time[n - 1]);
    let dt = (t1 - t0) / (n - 1) as f64;
    let even = dt > 0.0
        && table
            .time
            .iter()
            .enumerate()
            .all(|(i, t)| (t - (t0 + i as f64 * dt)).abs() < 1e-6 * dt.max(1e-3));
    let kinematics =
        |x: &[f64]| -> Result<exodyn_signal::OpensimKinematics, exodyn_signal::SignalError> {
            if even && !options.opensim_kinematics {
                fast_kinematics(&table.time, x, dt, options.cutoff_hz)
            } else {
                exodyn_signal::opensim_id_kinematics(&table.time, x, options.cutoff_hz, t0, t1)
            }
        };
    let mut kin = Vec::with_capacity(9);
    for (k, c) in cols.iter().enumerate() {
        let scale = if k < 2 { 1.0 } else { deg };
        let x: Vec<f64> = c.iter().map(|v| v * scale).collect();
        let r = kinematics(&x).map_err(|e| DeviceError::InvalidInput {
            what: format!("{source}: column `{}`: {e}", REQUIRED_COLUMNS[k]),
            hint: "the times must increase; a cutoff must be below half the sampling rate".into(),
        })?;
        kin.push(r);
    }
    if options.driven_torso && options.hat_follows_lumbar {
        return Err(DeviceError::InvalidInput {
            what: "a driven torso and a HAT that follows lumbar_extension".into(),
            hint: "choose one".into(),
        });
    }
    let wants_lumbar = options.hat_follows_lumbar || options.driven_torso;
    if options.driven_torso && table.column_index("lumbar_extension").is_none() {
        return Err(DeviceError::InvalidInput {
            what: format!("{source}: no column `lumbar_extension` for the driven torso"),
            hint: "give a coordinates file with the lumbar angle, or drop the driven torso".into(),
        });
    }
    let lumbar = match table.column_by_name("lumbar_extension").filter(|_| wants_lumbar) {
        Some(c) => {
            let x: Vec<f64> = c.iter().map(|v| v * deg).collect();
            if let Some(i) = x.iter().position(|v| !v.is_finite()) {
                return Err(DeviceError::InvalidInput {
                    what: format!(
                        "{source}: column `lumbar_extension` is not a finite number at row {}",
                        i + 1
                    ),
                    hint: "fill or trim the gap first".into(),
                });
            }
            Some(kinematics(&x).map_err(|e| DeviceError::InvalidInput {
                what: format!("{source}: column `lumbar_extension`: {e}"),
                hint: "the times must increase".into(),
            })?)
        }
        None => None,
    };
    let times = kin[0].times.clone();
    let frames = times.len();
    let mut s = ModelStates {
        times,
        q: vec![0.0; frames * 9],
        v: vec![0.0; frames * 9],
        a: vec![0.0; frames * 9],
        lumbar: Vec::new(),
    };
    if let (Some(l), true) = (&lumbar, options.driven_torso) {
        s.lumbar = (0..frames).map(|f| [l.q[f], l.qd[f], l.qdd[f]]).collect();
    }
    let [ox, oy] = options.hip_offset;
    for f in 0..frames {
        for (k, kk) in kin.iter().enumerate() {
            s.q[f * 9 + k] = kk.q[f];
            s.v[f * 9 + k] = kk.qd[f];
            s.a[f * 9 + k] = kk.qdd[f];
        }
        let (th, w, al) = (s.q[f * 9 + 2], s.v[f * 9 + 2], s.a[f * 9 + 2]);
        let (sn, cs) = th.sin_cos();
        let r = [cs * ox - sn * oy, sn * ox + cs * oy]; // R o
        let zr = [-r[1], r[0]]; // ẑ × R o
        for d in 0..2 {
            s.q[f * 9 + d] += r[d];
            s.v[f * 9 + d] += w * zr[d];
            s.a[f * 9 + d] += al * zr[d] - w * w * r[d];
        }
        if let (Some(l), true) = (&lumbar, options.hat_follows_lumbar) {
            let (lq, lv, la) = (l.q[f], l.qd[f], l.qdd[f]);
            for (x, d) in [(&mut s.q, lq), (&mut s.v, lv), (&mut s.a, la)] {
                x[f * 9 + 2] += d;
                x[f * 9 + 3] -= d;
                x[f * 9 + 6] -= d;
            }
        }
    }
    Ok(s)
}

/// Zero-lag 4th-order Butterworth low-pass (none without a cutoff) and central differences on
/// evenly sampled data.
fn fast_kinematics(
    times: &[f64],
    x: &[f64],
    dt: f64,
    cutoff_hz: Option<f64>,
) -> Result<exodyn_signal::OpensimKinematics, exodyn_signal::SignalError> {
    let q = match cutoff_hz {
        Some(fc) => {
            let mut f = exodyn_signal::ZeroLag::lowpass(4, fc, 1.0 / dt)?;
            exodyn_signal::filtfilt(&mut f, x)?
        }
        None => x.to_vec(),
    };
    let mut qd = vec![0.0; q.len()];
    let mut qdd = vec![0.0; q.len()];
    exodyn_signal::central_difference(&q, dt, &mut qd)?;
    exodyn_signal::second_difference(&q, dt, &mut qdd)?;
    Ok(exodyn_signal::OpensimKinematics { times: times.to_vec(), q, qd, qdd })
}
