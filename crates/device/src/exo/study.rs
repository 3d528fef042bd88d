//! Seed 000's whole study on one trial: states → phases → torques (model and components) →
//! validation → Eq. 8 bands and Monte Carlo → correction factors → ANFIS training data.

#![allow(clippy::needless_range_loop, clippy::too_many_arguments)] // index notation of the equations; solver entry points take the state and its options
use super::bands::{Bands, monte_carlo_sd};
use super::model::ExoParameters;
use super::normative::Normative;
use super::phases::{GaitEvent, Phase, Side, contacts_from_events, require_all_phases, schedule};
use super::states::{ModelStates, StateOptions, states_from_table};
use super::torques::{
    GroundReactions, Indeterminacy, JOINTS, PhaseSolver, trial_torques, uncertain_parameters,
};
use crate::DeviceError;
use crate::passive::{SagittalAngles, SagittalJoint, riener_edrich_1999, seed000_table1};
use exodyn_mocap::Table;

/// Where the gait events come from.
#[derive(Debug, Clone)]
pub enum EventSource {
    /// Force plates: a foot is on the ground while its vertical force exceeds the threshold [N].
    Plates {
        /// The measured ground reactions.
        grf: GroundReactions,
        /// Contact threshold [N].
        threshold: f64,
        /// The file (for messages).
        source: String,
    },
    /// Given events.
    Given {
        /// The events.
        events: Vec<GaitEvent>,
        /// The file (for messages).
        source: String,
    },
}

/// Options of a study.
#[derive(Debug, Clone)]
pub struct StudyOptions {
    /// Body mass [kg].
    pub mass_kg: f64,
    /// Body height [m].
    pub height_m: f64,
    /// Device segments as fractions of the human segments' mass and inertia (foot, shank,
    /// thigh, HAT).
    pub device_fractions: [f64; 4],
    /// Explicit device segments (override the fractions), foot, shank, thigh, HAT.
    pub device_explicit: [Option<super::model::SegmentInertia>; 4],
    /// Uncertainty fractions (seed 000: 0.3, 0.6, 0.9).
    pub fractions: Vec<f64>,
    /// Monte Carlo samples and seed.
    pub monte_carlo: Option<(usize, u64)>,
    /// Legs only (default) or the HAT too.
    pub legs_only: bool,
    /// Left and right segments share one uncertain parameter (seed 000) or each has its own.
    pub tied_sides: bool,
    /// Resolve indeterminate phases by least norm when no ground reactions are given.
    pub least_norm: bool,
    /// Trial → states.
    pub states: StateOptions,
    /// Rest angles of the Table 1 springs [rad] (hip, knee, ankle; seed 000 gives none: 0).
    pub rest_angles: [f64; 3],
    /// Measured thigh and shank lengths [m] replacing Table 2's scaled ones (the centres of
    /// mass scale with them).
    pub segment_lengths: Option<[f64; 2]>,
    /// Samples of the ANFIS band data sets (seed 000: 1272).
    pub anfis_band_samples: usize,
}

impl Default for StudyOptions {
    fn default() -> Self {
        StudyOptions {
            mass_kg: 70.0,
            height_m: 1.77,
            device_fractions: [0.0; 4],
            device_explicit: [None; 4],
            fractions: vec![0.3, 0.6, 0.9],
            monte_carlo: None,
            legs_only: true,
            tied_sides: true,
            least_norm: false,
            states: StateOptions::default(),
            rest_angles: [0.0; 3],
            segment_lengths: None,
            anfis_band_samples: 1272,
        }
    }
}

/// RMSE [N m/kg] of one joint in one phase against a reference, and the frame count.
#[derive(Debug, Clone, PartialEq)]
pub struct PhaseRmse {
    /// Phase name.
    pub phase: String,
    /// Joint (OpenSim coordinate name).
    pub joint: String,
    /// Frames compared.
    pub frames: usize,
    /// RMSE [N m/kg].
    pub rmse: f64,
}

/// One correction-factor row.
#[derive(Debug, Clone, PartialEq)]
pub struct CorrectionRow {
    /// Joint.
    pub joint: String,
    /// Uncertainty fraction.
    pub fraction: f64,
    /// (a) peak ratio.
    pub peak_ratio: f64,
    /// (b) envelope factor (NaN without normative data).
    pub envelope_factor: f64,
}

/// Everything a study computes.
#[derive(Debug, Clone)]
pub struct StudyResult {
    /// The model parameters used.
    pub params: ExoParameters,
    /// The states.
    pub states: ModelStates,
    /// Phase of each frame.
    pub phases: Vec<Phase>,
    /// Model joint torques with the device segments (inertial + gravitational) [N m].
    pub torques: Vec<[f64; 6]>,
    /// Human-only model torques [N m] (what the validation compares).
    pub human_torques: Vec<[f64; 6]>,
    /// Passive elastic moments of the paraplegic joints (Eq. 4), OpenSim signs [N m].
    pub passive: Vec<[f64; 6]>,
    /// Table 1 stiffness and damping torques the actuator must add, OpenSim signs [N m].
    pub stiffness_damping: Vec<[f64; 6]>,
    /// Actuator torque: torques − passive + stiffness_damping [N m].
    pub actuator: Vec<[f64; 6]>,
    /// Measured-GRF inverse dynamics of the same model (when plates were given) [N m].
    pub measured_id: Option<Vec<[f64; 6]>>,
    /// RMSE against the measured-GRF ID, per phase and joint.
    pub rmse_measured: Vec<PhaseRmse>,
    /// Eq. 8 bands.
    pub bands: Bands,
    /// Names of the uncertain parameters.
    pub parameter_names: Vec<String>,
    /// Monte Carlo SD per fraction `[fraction][frame][joint]` (when asked).
    pub monte_carlo: Option<Vec<Vec<[f64; 6]>>>,
    /// Correction factors.
    pub corrections: Vec<CorrectionRow>,
}

/// Contact flags from force plates.
pub fn contacts_from_grf(times: &[f64], grf: &GroundReactions, threshold: f64) -> Vec<[bool; 2]> {
    times
        .iter()
        .map(|&t| [grf.at(Side::Right, t)[1] > threshold, grf.at(Side::Left, t)[1] > threshold])
        .collect()
}

/// Foot-flat flags: the foot's angle in the world (`tilt + hip + knee + ankle`) within `tol`
/// [rad] of its median over the frames where it alone is on the ground.
pub fn flat_feet(states: &ModelStates, contact: &[[bool; 2]], tol: f64) -> Vec<[bool; 2]> {
    let n = states.n_frames();
    let angle = |f: usize, k: usize| {
        let q = states.frame(f).0;
        q[2] + q[3 + 3 * k] + q[4 + 3 * k] + q[5 + 3 * k]
    };
    let mut reference = [0.0; 2];
    for k in 0..2 {
        let mut a: Vec<f64> =
            (0..n).filter(|&f| contact[f][k] && !contact[f][1 - k]).map(|f| angle(f, k)).collect();
        if !a.is_empty() {
            a.sort_by(f64::total_cmp);
            reference[k] = a[a.len() / 2];
        }
    }
    (0..n).map(|f| std::array::from_fn(|k| (angle(f, k) - reference[k]).abs() < tol)).collect()
}

/// Runs the study on a coordinates table (`source` names it in messages).
pub fn run_study(
    table: &Table,
    source: &str,
    events: &EventSource,
    normative: Option<&Normative>,
    opts: &StudyOptions,
) -> Result<StudyResult, DeviceError> {
    if !(opts.mass_kg > 0.0
        && opts.mass_kg.is_finite()
        && opts.height_m > 0.0
        && opts.height_m.is_finite())
    {
        return Err(DeviceError::InvalidInput {
            what: format!("mass {} kg, height {} m", opts.mass_kg, opts.height_m),
            hint: "both must be positive".into(),
        });
    }
    let mut human = ExoParameters::scaled(opts.mass_kg, opts.height_m);
    if let Some([lt, ls]) = opts.segment_lengths {
        human.l_gt *= lt / human.l_t;
        human.l_gs *= ls / human.l_s;
        human.l_t = lt;
        human.l_s = ls;
    }
    if opts.states.driven_torso {
        human = human.with_driven_torso(opts.height_m);
    }
    let mut params = human.clone().with_device_fractions(opts.device_fractions);
    for (k, e) in opts.device_explicit.iter().enumerate() {
        if let Some(e) = e {
            params.device[k] = *e;
        }
    }
    let mut solver_h = PhaseSolver::new(&human)?;
    let states = states_from_table(&solver_h.model, table, source, &opts.states)?;
    let (contact, grf, ev_source) = match events {
        EventSource::Plates { grf, threshold, source } => {
            (contacts_from_grf(&states.times, grf, *threshold), Some(grf), source.as_str())
        }
        EventSource::Given { events, source } => {
            (contacts_from_events(&states.times, events), None, source.as_str())
        }
    };
    let flat = flat_feet(&states, &contact, 3f64.to_radians());
    let phases = schedule(&states.times, &contact, &flat, ev_source)?;
    require_all_phases(&phases, ev_source)?;
    let how = match (grf, opts.least_norm) {
        (Some(g), _) => Indeterminacy::Measured(g),
        (None, true) => Indeterminacy::LeastNorm,
        (None, false) => Indeterminacy::Refuse,
    };
    let human_torques = trial_torques(&mut solver_h, &states, &phases, how).map_err(|e| {
        DeviceError::InvalidInput {
            what: format!("{source} with events from {ev_source}: {e}"),
            hint: "".into(),
        }
    })?;
    let mut solver = PhaseSolver::new(&params)?;
    let torques = if params == human {
        human_torques.clone()
    } else {
        trial_torques(&mut solver, &states, &phases, how)?
    };
    // passive and visco-elastic components (CONVENTIONS signs inside, OpenSim signs out:
    // the knee's OpenSim angle is −flexion)
    let n = states.n_frames();
    let conv = [1.0, -1.0, 1.0];
    let mut passive = Vec::with_capacity(n);
    let mut sd = Vec::with_capacity(n);
    let models: Vec<_> = SagittalJoint::ALL.iter().map(|j| riener_edrich_1999(*j)).collect();
    let springs: Vec<_> = SagittalJoint::ALL
        .iter()
        .enumerate()
        .map(|(k, j)| {
            let mut s = seed000_table1(*j);
            s.rest_angle = opts.rest_angles[k];
            s
        })
        .collect();
    for f in 0..n {
        let (q, v, _) = states.frame(f);
        let mut p = [0.0; 6];
        let mut s = [0.0; 6];
        for side in 0..2 {
            let o = 3 + 3 * side;
            let ang = SagittalAngles { hip: q[o], knee: -q[o + 1], ankle: q[o + 2] };
            for j in 0..3 {
                p[3 * side + j] = conv[j] * models[j].moment(&ang);
                let (th, w) = (conv[j] * q[o + j], conv[j] * v[o + j]);
                s[3 * side + j] = conv[j] * springs[j].torque(th, w);
            }
        }
        passive.push(p);
        sd.push(s);
    }
    let actuator =
        (0..n).map(|f| std::array::from_fn(|k| torques[f][k] - passive[f][k] + sd[f][k])).collect();
    // validation against the measured-GRF ID of the same (human) model
    let mut rmse_measured = Vec::new();
    let measured_id = match grf {
        Some(g) => {
            let mut fext = Vec::new();
            let mut out = Vec::with_capacity(n);
            for f in 0..n {
                solver_h.set_lumbar(states.lumbar(f));
                out.push(solver_h.measured_id(states.frame(f), states.times[f], g, &mut fext)?.0);
            }
            rmse_measured = phase_rmse(&phases, &human_torques, &out, opts.mass_kg);
            Some(out)
        }
        None => None,
    };
    // Eq. 8 over the trial (the device model: its uncertain segments around the device values)
    let uparams = uncertain_parameters(&solver.model, &human, opts.legs_only, opts.tied_sides);
    let mut scaled = Vec::with_capacity(n);
    let mut buf = vec![0.0; uparams.len() * 6];
    let mut scratch = Vec::new();
    for f in 0..n {
        solver.set_lumbar(states.lumbar(f));
        solver.sensitivities(
            phases[f],
            states.frame(f),
            states.times[f],
            how,
            &uparams,
            &mut buf,
            &mut scratch,
        )?;
        let row: Vec<f64> =
            buf.iter().enumerate().map(|(i, s)| s * uparams[i / 6].unit_uncertainty).collect();
        scaled.push(row);
    }
    let bands = Bands::new(torques.clone(), scaled);
    let monte_carlo = opts.monte_carlo.map(|(count, seed)| {
        opts.fractions.iter().map(|&fr| monte_carlo_sd(&bands, fr, count, seed)).collect()
    });
    let mut corrections = Vec::new();
    for (k, joint) in JOINTS.iter().enumerate() {
        for &fr in &opts.fractions {
            let env = normative.map_or(f64::NAN, |nm| nm.envelope_peak(k % 3) * opts.mass_kg);
            let mean = normative.map_or(f64::NAN, |nm| nm.mean_peak(k % 3) * opts.mass_kg);
            corrections.push(CorrectionRow {
                joint: joint.to_string(),
                fraction: fr,
                peak_ratio: bands.peak_ratio(k, fr),
                envelope_factor: bands.envelope_factor(k, fr, mean, env),
            });
        }
    }
    Ok(StudyResult {
        params,
        states,
        phases,
        torques,
        human_torques,
        passive,
        stiffness_damping: sd,
        actuator,
        measured_id,
        rmse_measured,
        parameter_names: uparams.iter().map(|p| p.name.clone()).collect(),
        bands,
        monte_carlo,
        corrections,
    })
}

/// Eq. 8 over a trial: the exact sensitivities of every frame (under its phase) times the
/// parameters' unit uncertainties, with the nominal torques `nominal`.
pub fn first_order_bands(
    solver: &mut PhaseSolver,
    states: &ModelStates,
    phases: &[Phase],
    how: Indeterminacy,
    uparams: &[super::torques::UncertainParameter],
    nominal: Vec<[f64; 6]>,
) -> Result<Bands, DeviceError> {
    let n = states.n_frames();
    let mut scaled = Vec::with_capacity(n);
    let mut buf = vec![0.0; uparams.len() * 6];
    let mut scratch = Vec::new();
    for f in 0..n {
        solver.set_lumbar(states.lumbar(f));
        solver.sensitivities(
            phases[f],
            states.frame(f),
            states.times[f],
            how,
            uparams,
            &mut buf,
            &mut scratch,
        )?;
        scaled.push(
            buf.iter().enumerate().map(|(i, s)| s * uparams[i / 6].unit_uncertainty).collect(),
        );
    }
    Ok(Bands::new(nominal, scaled))
}

/// RMSE [N m/kg] per phase name and joint between two torque series.
pub fn phase_rmse(phases: &[Phase], a: &[[f64; 6]], b: &[[f64; 6]], mass: f64) -> Vec<PhaseRmse> {
    let mut names: Vec<&str> = Vec::new();
    for p in phases {
        if !names.contains(&p.name()) {
            names.push(p.name());
        }
    }
    let mut out = Vec::new();
    for name in names {
        let idx: Vec<usize> = (0..phases.len()).filter(|&f| phases[f].name() == name).collect();
        for (k, j) in JOINTS.iter().enumerate() {
            let s: f64 = idx.iter().map(|&f| (a[f][k] - b[f][k]).powi(2)).sum();
            out.push(PhaseRmse {
                phase: name.into(),
                joint: j.to_string(),
                frames: idx.len(),
                rmse: (s / idx.len() as f64).sqrt() / mass,
            });
        }
    }
    out
}

/// The single-support stance-leg RMSEs: for `single_support_r` the right joints, for
/// `single_support_l` the left ones, pooled per joint kind (hip, knee, ankle) [N m/kg].
pub fn stance_leg_rmse(phases: &[Phase], a: &[[f64; 6]], b: &[[f64; 6]], mass: f64) -> [f64; 3] {
    let mut s = [0.0; 3];
    let mut n = 0usize;
    for (f, p) in phases.iter().enumerate() {
        let o = match p {
            Phase::SingleSupport(Side::Right) => 0,
            Phase::SingleSupport(Side::Left) => 3,
            _ => continue,
        };
        n += 1;
        for j in 0..3 {
            s[j] += (a[f][o + j] - b[f][o + j]).powi(2);
        }
    }
    s.map(|x| (x / n.max(1) as f64).sqrt() / mass)
}

/// Appends `v` in its shortest round-trip form (Ryū: integers keep a `.0`, large and small
/// magnitudes take an exponent, NaN is `NaN`), 2–3× faster than `Display` for the study's
/// CSV writers (tens of thousands of numbers per run).
pub fn push_f64(out: &mut String, v: f64) {
    out.push_str(ryu::Buffer::new().format(v));
}

/// Appends the values comma-separated and a newline.
pub fn push_row(out: &mut String, values: &[f64]) {
    for (i, v) in values.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        push_f64(out, *v);
    }
    out.push('\n');
}

/// ANFIS training data of joint `k` over the trial: `angle,velocity,acceleration,moment`
/// columns named `<joint>_angle, ...` (rad, rad/s, rad/s², N m).
pub fn anfis_csv(result: &StudyResult, k: usize) -> String {
    let j = JOINTS[k];
    let mut s = format!("{j}_angle,{j}_velocity,{j}_acceleration,{j}_moment\n");
    s.reserve(result.states.n_frames() * 80);
    for f in 0..result.states.n_frames() {
        let (q, v, a) = result.states.frame(f);
        let d = 3 + k;
        push_row(&mut s, &[q[d], v[d], a[d], result.actuator[f][k]]);
    }
    s
}

/// The band variant of the ANFIS data (seed 000: "two sets of 1272 data points related to the
/// upper and lower bounds of the CGA data"): the trial's kinematics of joint `k` resampled to
/// `samples` points over the trial and the moment at the upper (`upper`) or lower bound —
/// normative mean ± SD times the mass at the same cycle percent (frames mapped linearly from
/// the first to the last frame as 0–100 %), or without normative data the model's torque ± the
/// Eq. 8 band at fraction `fraction`.
pub fn anfis_band_csv(
    result: &StudyResult,
    k: usize,
    upper: bool,
    samples: usize,
    normative: Option<&Normative>,
    mass: f64,
    fraction: f64,
) -> String {
    let j = JOINTS[k];
    let mut s = format!("{j}_angle,{j}_velocity,{j}_acceleration,{j}_moment\n");
    let n = result.states.n_frames();
    let sign = if upper { 1.0 } else { -1.0 };
    for i in 0..samples {
        let x = i as f64 * (n - 1) as f64 / (samples - 1).max(1) as f64;
        let f0 = (x.floor() as usize).min(n - 1);
        let f1 = (f0 + 1).min(n - 1);
        let w = x - f0 as f64;
        let lerp = |a: f64, b: f64| a + w * (b - a);
        let d = 3 + k;
        let (q0, v0, a0) = result.states.frame(f0);
        let (q1, v1, a1) = result.states.frame(f1);
        let m = match normative {
            Some(nm) => {
                let (mean, sd) = nm.at(k % 3, 100.0 * x / (n - 1).max(1) as f64);
                (mean + sign * sd) * mass
            }
            None => {
                let t = lerp(result.actuator[f0][k], result.actuator[f1][k]);
                let u = lerp(
                    result.bands.unit_uncertainty[f0][k],
                    result.bands.unit_uncertainty[f1][k],
                );
                t + sign * fraction * u
            }
        };
        push_row(&mut s, &[lerp(q0[d], q1[d]), lerp(v0[d], v1[d]), lerp(a0[d], a1[d]), m]);
    }
    s
}
