//! Seed 002's balance-recovery study on any model: the trial's joint angles (filtered, 6 Hz by
//! default, as the paper asks for its marker wobble) → velocities and accelerations → joint
//! reactions with the upper body's load (Eq. 11, the engine's RNEA backward pass) → stages
//! ([`crate::balance_stages`]) → the peak forces and moments of every joint per stage
//! ([`crate::balance::stage_peaks`]).

use exodyn_dynamics::{Workspace, fk, frame_velocity};
use exodyn_kinetics::body_load::BodyLoad;
use exodyn_kinetics::configuration_rates::configuration_rates;
use exodyn_kinetics::joint_reactions::{ModelReactions, ReactionFrame, ReactionTable};
use exodyn_model::{FrameId, Model};
use exodyn_signal::ZeroLag;

use crate::DeviceError;
use crate::balance::{StagePeak, stage_peaks};
use crate::balance_stages::{StageMethod, check_stages_in_trial, detect_stages};

/// The default low-pass cut-off of the joint angles [Hz] (seed 002 asks for a filter against
/// the markers' wobble; 6 Hz is CONVENTIONS.md's default for kinematics).
pub const DEFAULT_LOWPASS_HZ: f64 = 6.0;

/// The motion of a trial.
#[derive(Debug, Clone, Copy)]
pub enum TrialMotion<'a> {
    /// Configurations only (row-major, `model.nq()` per frame) at uniformly spaced `time`:
    /// filtered (if asked), then differentiated by central differences on the joint manifolds;
    /// the first and last frame are dropped.
    Positions {
        /// Frame times [s] (uniform).
        time: &'a [f64],
        /// Configurations.
        q: &'a [f64],
    },
    /// Configurations, velocities and accelerations given (no filtering, no differences).
    States {
        /// Frame times [s].
        time: &'a [f64],
        /// Configurations, `nq` per frame.
        q: &'a [f64],
        /// Velocities, `nv` per frame.
        v: &'a [f64],
        /// Accelerations, `nv` per frame.
        a: &'a [f64],
    },
}

/// How the stages are set.
#[derive(Debug, Clone, PartialEq)]
pub enum Stages {
    /// Given boundaries [s] (first to last; must lie inside the trial).
    Given(Vec<f64>),
    /// Found from the speed of a model frame.
    Detect {
        /// The frame whose speed is used (e.g. the stepping foot's marker).
        point: FrameId,
        /// The detector.
        method: StageMethod,
    },
}

/// Settings of [`balance_study`].
#[derive(Debug, Clone, PartialEq)]
pub struct BalanceSettings {
    /// Low-pass cut-off of the joint angles [Hz] ([`TrialMotion::Positions`] only); `None`: none.
    pub lowpass_hz: Option<f64>,
    /// Axes of the reported reactions.
    pub frame: ReactionFrame,
}

impl Default for BalanceSettings {
    fn default() -> Self {
        BalanceSettings { lowpass_hz: Some(DEFAULT_LOWPASS_HZ), frame: ReactionFrame::World }
    }
}

/// What [`balance_study`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct BalanceStudy {
    /// The joint reactions at the analysed frames.
    pub reactions: ReactionTable,
    /// Stage boundaries [s].
    pub boundaries: Vec<f64>,
    /// Peaks per stage and reaction column (stage-major, columns in the table's order).
    pub peaks: Vec<StagePeak>,
    /// How the angles were filtered (for the output header).
    pub filter: String,
}

fn dev(e: impl std::fmt::Display) -> DeviceError {
    DeviceError::Dynamics(e.to_string())
}

/// Runs the study (see the module docs). `loads` are indexed by the trial's frames.
pub fn balance_study(
    model: &Model,
    motion: TrialMotion,
    loads: &[BodyLoad],
    stages: &Stages,
    settings: &BalanceSettings,
) -> Result<BalanceStudy, DeviceError> {
    let (nq, nv) = (model.nq(), model.nv());
    let time = match motion {
        TrialMotion::Positions { time, .. } | TrialMotion::States { time, .. } => time,
    };
    let n = time.len();
    for l in loads {
        l.check(n).map_err(|e| DeviceError::InvalidInput {
            what: e.to_string(),
            hint: "check the upper-body load".into(),
        })?;
    }
    // q, v, a per analysed frame, with the trial frame index
    let mut frames: Vec<usize> = Vec::with_capacity(n);
    let (mut qs, mut vs, mut as_) = (Vec::new(), Vec::new(), Vec::new());
    let filter;
    match motion {
        TrialMotion::Positions { time, q } => {
            crate::error::check_len("q (nq per frame)", q, n * nq)?;
            if n < 3 {
                return Err(DeviceError::TooFewSamples {
                    found: n,
                    needed: 3,
                    context: " for central differences".into(),
                });
            }
            let h = (time[n - 1] - time[0]) / (n - 1) as f64;
            if !(h.is_finite() && h > 0.0)
                || time.windows(2).any(|w| ((w[1] - w[0]) - h).abs() > 1e-3 * h)
            {
                return Err(DeviceError::InvalidInput {
                    what: "trial times".into(),
                    hint: "the coordinates must be sampled at a uniform rate".into(),
                });
            }
            if let Some(k) = q.iter().position(|x| !x.is_finite()) {
                return Err(DeviceError::NotFinite {
                    what: format!("coordinate {}", model.q_names()[k % nq]),
                    sample: k / nq,
                });
            }
            let mut qf = q.to_vec();
            filter = match settings.lowpass_hz {
                Some(fc) => {
                    let mut f = ZeroLag::lowpass(4, fc, 1.0 / h).map_err(|e| {
                        DeviceError::InvalidInput {
                            what: format!("low-pass {fc} Hz at {} Hz", 1.0 / h),
                            hint: format!("{e}"),
                        }
                    })?;
                    let mut x = vec![0.0; n];
                    for c in 0..nq {
                        for (r, xi) in x.iter_mut().enumerate() {
                            *xi = qf[r * nq + c];
                        }
                        f.filter_in_place(&mut x).map_err(dev)?;
                        for (r, xi) in x.iter().enumerate() {
                            qf[r * nq + c] = *xi;
                        }
                    }
                    for r in 0..n {
                        model.normalize_q(&mut qf[r * nq..(r + 1) * nq]);
                    }
                    f.description.clone()
                }
                None => "none".into(),
            };
            let (mut v, mut a) = (vec![0.0; nv], vec![0.0; nv]);
            for k in 1..n - 1 {
                configuration_rates(
                    model,
                    &qf[(k - 1) * nq..k * nq],
                    &qf[k * nq..(k + 1) * nq],
                    &qf[(k + 1) * nq..(k + 2) * nq],
                    h,
                    &mut v,
                    &mut a,
                )
                .map_err(dev)?;
                frames.push(k);
                qs.extend_from_slice(&qf[k * nq..(k + 1) * nq]);
                vs.extend_from_slice(&v);
                as_.extend_from_slice(&a);
            }
        }
        TrialMotion::States { q, v, a, .. } => {
            crate::error::check_len("q (nq per frame)", q, n * nq)?;
            crate::error::check_len("v (nv per frame)", v, n * nv)?;
            crate::error::check_len("a (nv per frame)", a, n * nv)?;
            for (what, x, w) in [("q", q, nq), ("v", v, nv), ("a", a, nv)] {
                if let Some(k) = x.iter().position(|x| !x.is_finite()) {
                    return Err(DeviceError::NotFinite { what: what.into(), sample: k / w.max(1) });
                }
            }
            frames.extend(0..n);
            qs.extend_from_slice(q);
            vs.extend_from_slice(v);
            as_.extend_from_slice(a);
            filter = "none (velocities and accelerations given)".into();
        }
    }
    let nf = frames.len();
    let t: Vec<f64> = frames.iter().map(|&k| time[k]).collect();

    // reactions per analysed frame
    let mut solver = ModelReactions::new(model);
    let mut ws = Workspace::new(model);
    let mut table = ReactionTable::new(model, settings.frame);
    let mut ext = Vec::with_capacity(loads.len());
    for (i, &k) in frames.iter().enumerate() {
        let (q, v, a) =
            (&qs[i * nq..(i + 1) * nq], &vs[i * nv..(i + 1) * nv], &as_[i * nv..(i + 1) * nv]);
        ext.clear();
        for l in loads {
            ext.push(l.at(model, &mut ws, k, q, v, a).map_err(dev)?);
        }
        let f = solver.solve(model, q, v, a, &ext, settings.frame).map_err(dev)?;
        table.push(t[i], f);
    }

    // stages
    let boundaries = match stages {
        Stages::Given(b) => {
            // against the trial's own span (half a sample either side): with positions the
            // first and last frame are not analysed, but are part of the trial
            let tol = if n > 1 { 0.5 * (time[n - 1] - time[0]) / (n - 1) as f64 } else { 0.0 };
            check_stages_in_trial(b, time[0], time[n - 1], tol)?;
            b.clone()
        }
        Stages::Detect { point, method } => {
            let zeros = vec![0.0; nv];
            let mut speed = Vec::with_capacity(nf);
            for i in 0..nf {
                fk(model, &mut ws, &qs[i * nq..(i + 1) * nq], &vs[i * nv..(i + 1) * nv], &zeros)
                    .map_err(dev)?;
                speed.push(frame_velocity(model, &ws, *point).map_err(dev)?.lin.norm());
            }
            detect_stages(&t, &speed, *method)?
        }
    };
    let w = table.labels.len();
    let columns: Vec<Vec<f64>> =
        (0..w).map(|c| table.values.chunks(w).map(|r| r[c]).collect()).collect();
    let series: Vec<(&str, &[f64])> =
        table.labels.iter().map(String::as_str).zip(columns.iter().map(Vec::as_slice)).collect();
    let peaks = stage_peaks(&t, &series, &boundaries)?;
    Ok(BalanceStudy { reactions: table, boundaries, peaks, filter })
}
