//! Gait analysis of a whole trial: markers located by label, gaps filled, filtered, kinematic
//! events for both feet (by [`GaitOptions::strike_method`] and [`GaitOptions::off_method`]),
//! plate events where plates are given and assigned, cycles, per-cycle spatio-temporal
//! parameters and their mean ± SD.
//!
//! Plate events replace the kinematic event of the same foot nearest to them (within
//! [`GaitOptions::merge_window_s`]); the difference between the two is reported for every
//! assigned contact, so the kinematic detector can be checked against the plates. With
//! [`GaitOptions::calibrate_events`] (the default) the kinematic events of strides off the
//! plates are first shifted by the median of those differences
//! ([`crate::calibrated_events`]), recorded in [`GaitReport::event_calibration`].

use exodyn_mocap::Trial;
use exodyn_signal::{ZeroLag, fill_gaps};

use crate::calibrated_events::{EventCalibration, PlateKinematicPair, calibrate, calibration};
use crate::cycles::{Cycle, cycles};
use crate::kinematic_events::{progression_direction, progression_direction_from_feet};
use crate::kinematic_method::{FootMarkers, KinematicMethod};
use crate::plate_events::{Assignment, assign_foot, contacts};
use crate::spatiotemporal::{CycleParameters, Trajectory, cycle_parameters, mean_sd};
use crate::{FootEvents, GaitError, Side};

/// Settings of [`analyze_trial`]; `Default` gives the CONVENTIONS.md defaults and
/// Plug-in-Gait marker names.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitOptions {
    /// Heel marker labels to try, left then right (the first present is used).
    pub heel: [Vec<String>; 2],
    /// Toe marker labels to try, left then right.
    pub toe: [Vec<String>; 2],
    /// Pelvis reference: the mean of the first of these groups whose markers are all present.
    pub pelvis: Vec<Vec<String>>,
    /// Vertical lab axis (0, 1, 2); `None`: the axis along which the pelvis is farthest from
    /// the heels.
    pub vertical: Option<usize>,
    /// Low-pass cut-off for the markers [Hz] (4th-order zero-lag Butterworth); `None`: none.
    pub lowpass_hz: Option<f64>,
    /// Longest gap filled by cubic spline [frames].
    pub max_gap_frames: usize,
    /// Plate contact threshold [N].
    pub threshold_n: f64,
    /// Shortest time between two events of the same kind and foot [s].
    pub min_event_interval_s: f64,
    /// Longest stride kept [s].
    pub max_stride_s: f64,
    /// A plate event replaces a kinematic event of the same foot within this time [s].
    pub merge_window_s: f64,
    /// Largest distance from the centre of pressure to the assigned foot [m].
    pub max_foot_distance_m: f64,
    /// Kinematic foot-strike detector (default: the one closest to the plates on the
    /// validation trials, docs/validation.md "Gait events").
    pub strike_method: KinematicMethod,
    /// Kinematic foot-off detector (default chosen the same way).
    pub off_method: KinematicMethod,
    /// Shift the kinematic events by the trial's median plate − kinematic offset per event type
    /// ([`crate::calibrated_events`]) where the trial has assigned plate contacts; without
    /// plates it has no effect. Default on.
    pub calibrate_events: bool,
}

impl Default for GaitOptions {
    fn default() -> Self {
        let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
        GaitOptions {
            // Plug-in Gait, Helen Hayes / Cortex, calcaneus sets, OpenSim example, Codamotion
            // (L.Heel, L.Toe), Qualisys (l_heel, L_HEEL, L_MT_1) names; case-insensitive.
            heel: [
                s(&["LHEE", "LCAL", "L.Heel", "LHeel", "L_Heel"]),
                s(&["RHEE", "RCAL", "R.Heel", "RHeel", "R_Heel"]),
            ],
            toe: [
                s(&["LTOE", "L.TO", "L.Toe.Tip", "LToe", "L.Toe", "L_Toe", "L_MT_1"]),
                s(&["RTOE", "R.TO", "R.Toe.Tip", "RToe", "R.Toe", "R_Toe", "R_MT_1"]),
            ],
            pelvis: vec![
                s(&["SACR"]),
                s(&["VSAC"]),
                s(&["V.Sacral"]),
                s(&["Sacrum"]),
                s(&["LPSI", "RPSI"]),
                s(&["L.PSIS", "R.PSIS"]),
                s(&["LASI", "RASI"]),
            ],
            vertical: None,
            lowpass_hz: Some(6.0),
            max_gap_frames: exodyn_signal::DEFAULT_MAX_GAP,
            threshold_n: crate::plate_events::DEFAULT_THRESHOLD_N,
            min_event_interval_s: 0.5,
            max_stride_s: 3.0,
            merge_window_s: 0.15,
            max_foot_distance_m: 0.3,
            strike_method: KinematicMethod::DEFAULT_STRIKE,
            off_method: KinematicMethod::DEFAULT_OFF,
            calibrate_events: true,
        }
    }
}

/// Vertical force and centre of pressure of one force plate, sampled at its own rate, lab
/// frame [N, m]. Filled by the caller from the C3D force-platform processing.
#[derive(Debug, Clone, PartialEq)]
pub struct PlateSignal {
    /// Plate number (1-based, as in the file).
    pub number: usize,
    /// Sampling rate [Hz].
    pub rate_hz: f64,
    /// Vertical force on the foot [N] (positive in contact).
    pub fz: Vec<f64>,
    /// Centre of pressure per sample [m] (NaN without contact).
    pub cop: Vec<[f64; 3]>,
}

/// One plate contact and what became of it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PlateContactReport {
    /// Plate number.
    pub plate: usize,
    /// Foot strike time [s] (None: the record starts in contact).
    pub strike_s: Option<f64>,
    /// Foot off time [s] (None: the record ends in contact).
    pub off_s: Option<f64>,
    /// Assigned foot, or why none.
    pub assignment: Assignment,
    /// Plate strike − nearest kinematic strike of that foot [s].
    pub strike_minus_kinematic_s: Option<f64>,
    /// Plate off − nearest kinematic off of that foot [s].
    pub off_minus_kinematic_s: Option<f64>,
}

/// Mean ± SD of one parameter over cycles.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SummaryRow {
    /// "Left", "Right" or "Both".
    pub side: String,
    /// Parameter name.
    pub quantity: String,
    /// Unit.
    pub unit: String,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub sd: f64,
    /// Number of cycles with a value.
    pub n: usize,
}

/// Everything [`analyze_trial`] finds.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct GaitReport {
    /// Vertical axis used (0 x, 1 y, 2 z).
    pub vertical_axis: usize,
    /// Unit direction of progression.
    pub direction: [f64; 3],
    /// Pelvis markers used.
    pub pelvis_markers: Vec<String>,
    /// Kinematic foot-strike detector used.
    pub strike_method: KinematicMethod,
    /// Kinematic foot-off detector used.
    pub off_method: KinematicMethod,
    /// Events of the left foot [s from the first frame].
    pub left: FootEvents,
    /// Events of the right foot.
    pub right: FootEvents,
    /// Kinematic events of the left foot ([`GaitReport::strike_method`],
    /// [`GaitReport::off_method`]), before plate events replaced any.
    pub left_kinematic: FootEvents,
    /// Kinematic events of the right foot.
    pub right_kinematic: FootEvents,
    /// Offsets added to the kinematic events before the plate events replaced the ones they
    /// match ([`GaitOptions::calibrate_events`]); `None` when off or no plate contact was
    /// assigned and matched.
    pub event_calibration: Option<EventCalibration>,
    /// Plate contacts.
    pub plate_contacts: Vec<PlateContactReport>,
    /// Cycles of both sides.
    pub cycles: Vec<Cycle>,
    /// Spatio-temporal parameters per cycle.
    pub parameters: Vec<CycleParameters>,
    /// Perry's gait phases of each cycle whose four inner events are known
    /// ([`crate::phases::perry_phases`]).
    pub phases: Vec<crate::phases::CyclePhases>,
    /// Time of the trial's first frame in this report's time base [s]: 0 as [`analyze_trial`]
    /// returns it (times from the first frame), the trial's own time of that frame after
    /// [`GaitReport::in_trial_time`].
    pub first_frame_time_s: f64,
    /// Mean ± SD per side and both sides.
    pub summary: Vec<SummaryRow>,
    /// Things the user should know (gaps left, plates unassigned, too few cycles).
    pub warnings: Vec<String>,
}

/// Plate signals from the trial's own force platforms (C3D FORCE_PLATFORM group), through the
/// mocap force-plate processing: the force component along each plate's normal (as a
/// magnitude, so the contact test does not depend on the plate's sign convention) and the
/// centre of pressure in the lab [m]. Returns the processing's warnings too.
pub fn plate_signals(
    trial: &Trial,
    threshold_n: f64,
) -> Result<(Vec<PlateSignal>, Vec<String>), exodyn_mocap::forceplate::PlateError> {
    let opts = exodyn_mocap::forceplate::PlateOptions { threshold_n, ..Default::default() };
    let (loads, warnings) = exodyn_mocap::forceplate::all_plate_loads(trial, &opts)?;
    let plates = loads
        .iter()
        .enumerate()
        .map(|(k, l)| {
            let n = l.axes[2];
            PlateSignal {
                number: k + 1,
                rate_hz: l.rate_hz,
                fz: l
                    .force_n
                    .iter()
                    .map(|f| (f[0] * n[0] + f[1] * n[1] + f[2] * n[2]).abs())
                    .collect(),
                cop: l.cop_m.clone(),
            }
        })
        .collect();
    Ok((plates, warnings))
}

/// A marker label and its trajectory [m] per frame.
pub type LabelledTrajectory = (String, Vec<[f64; 3]>);

/// The first of `labels` present in the trial (exact, or after a `Subject:` prefix,
/// case-insensitive), as (label, trajectory in metres with gaps up to
/// [`GaitOptions::max_gap_frames`] filled and, when `opts.lowpass_hz` is set, each run of valid
/// frames low-pass filtered). Warnings about remaining gaps go to `warnings`.
pub fn marker_trajectory(
    trial: &Trial,
    labels: &[String],
    opts: &GaitOptions,
    warnings: &mut Vec<String>,
) -> Result<Option<LabelledTrajectory>, GaitError> {
    let Some(index) = labels.iter().find_map(|l| find_label(trial, l)) else { return Ok(None) };
    let mut filter = match opts.lowpass_hz {
        Some(fc) => {
            Some(ZeroLag::lowpass(4, fc, trial.rate_hz).map_err(|e| GaitError::InvalidInput {
                what: format!("low-pass cut-off {fc} Hz at {} Hz", trial.rate_hz),
                hint: e.to_string(),
            })?)
        }
        None => None,
    };
    let label = trial.markers.labels.get(index).cloned().unwrap_or_default();
    Ok(Some((label, trajectory(trial, index, opts, &mut filter, warnings))))
}

fn find_label(trial: &Trial, label: &str) -> Option<usize> {
    let m = &trial.markers;
    m.index_of(label).or_else(|| {
        m.labels.iter().position(|l| {
            let short = l.rsplit(':').next().unwrap_or(l);
            short.trim().eq_ignore_ascii_case(label)
        })
    })
}

/// Marker trajectory in metres, gaps filled up to `max_gap`, each valid run filtered.
fn trajectory(
    trial: &Trial,
    index: usize,
    opts: &GaitOptions,
    filter: &mut Option<ZeroLag>,
    warnings: &mut Vec<String>,
) -> Vec<[f64; 3]> {
    let n = trial.markers.n_frames;
    let scale = trial.to_metres();
    let label = trial.markers.labels.get(index).cloned().unwrap_or_default();
    // A point stored as exactly (0, 0, 0) is a gap (Qualisys and others write missing markers
    // so, with a valid residual), as BTK and Vicon Nexus read it.
    let raw = |f: usize, a: usize| {
        let i = (f * trial.markers.n_markers() + index) * 3 + a;
        trial.markers.xyz.get(i).copied().unwrap_or(f64::NAN)
    };
    let mut axes: Vec<Vec<f64>> =
        (0..3)
            .map(|a| {
                (0..n)
                    .map(|f| {
                        if (0..3).all(|b| raw(f, b) == 0.0) { f64::NAN } else { raw(f, a) * scale }
                    })
                    .collect()
            })
            .collect();
    for (a, x) in axes.iter_mut().enumerate() {
        if let Ok(r) = fill_gaps(x, opts.max_gap_frames)
            && r.missing() > 0
            && a == 0
        {
            warnings.push(format!(
                "marker {label}: {} frames missing after filling gaps up to {} frames",
                r.missing(),
                opts.max_gap_frames
            ));
        }
        // Each run of valid frames between the gaps left is filtered on its own (a run too short
        // for the filter's padding stays unfiltered and is reported).
        if let Some(f) = filter.as_mut() {
            let mut short = 0;
            let mut k = 0;
            while k < n {
                if !x[k].is_finite() {
                    k += 1;
                    continue;
                }
                let start = k;
                while k < n && x[k].is_finite() {
                    k += 1;
                }
                if f.filter_in_place(&mut x[start..k]).is_err() {
                    short += k - start;
                }
            }
            if short > 0 && a == 0 {
                warnings.push(format!(
                    "marker {label}: {short} frames in runs too short to filter; used unfiltered"
                ));
            }
        }
    }
    (0..n).map(|f| [axes[0][f], axes[1][f], axes[2][f]]).collect()
}

/// Analyses the gait of `trial` (see the module doc). Plates are optional; without them, or
/// when none is assigned, the events are kinematic.
pub fn analyze_trial(
    trial: &Trial,
    plates: &[PlateSignal],
    opts: &GaitOptions,
) -> Result<GaitReport, GaitError> {
    let rate = trial.rate_hz;
    if !(rate.is_finite() && rate > 0.0) {
        return Err(GaitError::InvalidInput {
            what: format!("frame rate {rate} Hz"),
            hint: "the trial has no valid frame rate".into(),
        });
    }
    let mut warnings = Vec::new();
    let mut filter = match opts.lowpass_hz {
        Some(fc) => Some(ZeroLag::lowpass(4, fc, rate).map_err(|e| GaitError::InvalidInput {
            what: format!("low-pass cut-off {fc} Hz at {rate} Hz"),
            hint: e.to_string(),
        })?),
        None => None,
    };
    let need = |labels: &[String], wanted: &str, option: &str| {
        labels.iter().find_map(|l| find_label(trial, l)).ok_or_else(|| GaitError::MissingMarker {
            wanted: wanted.into(),
            tried: labels.join(", "),
            option: option.into(),
        })
    };
    let heel_idx =
        [need(&opts.heel[0], "left heel", "heel")?, need(&opts.heel[1], "right heel", "heel")?];
    let toe_idx = [need(&opts.toe[0], "left toe", "toe")?, need(&opts.toe[1], "right toe", "toe")?];
    let Some((pelvis_labels, pelvis_idx)) = opts.pelvis.iter().find_map(|group| {
        let idx: Option<Vec<usize>> = group.iter().map(|l| find_label(trial, l)).collect();
        idx.filter(|v| !v.is_empty()).map(|v| (group.clone(), v))
    }) else {
        return Err(GaitError::MissingMarker {
            wanted: "pelvis".into(),
            tried: opts.pelvis.iter().map(|g| g.join("+")).collect::<Vec<_>>().join(", "),
            option: "pelvis".into(),
        });
    };
    let heel: Vec<Vec<[f64; 3]>> =
        heel_idx.iter().map(|&i| trajectory(trial, i, opts, &mut filter, &mut warnings)).collect();
    let toe: Vec<Vec<[f64; 3]>> =
        toe_idx.iter().map(|&i| trajectory(trial, i, opts, &mut filter, &mut warnings)).collect();
    let pel_parts: Vec<Vec<[f64; 3]>> = pelvis_idx
        .iter()
        .map(|&i| trajectory(trial, i, opts, &mut filter, &mut warnings))
        .collect();
    let n = trial.markers.n_frames;
    let pelvis: Vec<[f64; 3]> = (0..n)
        .map(|f| {
            let mut p = [0.0; 3];
            for part in &pel_parts {
                for a in 0..3 {
                    p[a] += part[f][a] / pel_parts.len() as f64;
                }
            }
            p
        })
        .collect();
    let vertical = match opts.vertical {
        Some(v) if v < 3 => v,
        Some(v) => {
            return Err(GaitError::InvalidInput {
                what: format!("vertical axis {v}"),
                hint: "0, 1 or 2".into(),
            });
        }
        None => {
            // The axis with the largest mean |pelvis − heel| (the pelvis is ~0.9 m above the heels).
            let mut sum = [0.0f64; 3];
            for f in 0..n {
                for a in 0..3 {
                    let d = pelvis[f][a] - 0.5 * (heel[0][f][a] + heel[1][f][a]);
                    if d.is_finite() {
                        sum[a] += d;
                    }
                }
            }
            (0..3).max_by(|&a, &b| sum[a].abs().total_cmp(&sum[b].abs())).unwrap_or(1)
        }
    };
    // Overground: the pelvis travels; treadmill: it stays, and the feet give the direction.
    let (direction, treadmill) = match progression_direction(&pelvis, vertical) {
        Ok(d) if travelled(&pelvis, vertical) > 0.5 => (d, false),
        _ => (
            progression_direction_from_feet(
                &pelvis,
                [&heel[0], &heel[1]],
                [&toe[0], &toe[1]],
                vertical,
            )?,
            true,
        ),
    };
    if treadmill {
        warnings.push("the pelvis travels less than 0.5 m: treated as treadmill walking (direction of progression from the feet)".into());
    }
    let methods = [opts.strike_method, opts.off_method];
    if treadmill && methods.contains(&KinematicMethod::Ghoussayni) {
        return Err(GaitError::InvalidInput {
            what: "Ghoussayni events on a treadmill trial".into(),
            hint: "its speed threshold is for overground walking (the stance foot moves with the belt); choose another kinematic method".into(),
        });
    }
    let mut kin: Vec<FootEvents> = Vec::with_capacity(2);
    for s in 0..2 {
        let markers = FootMarkers {
            heel: &heel[s],
            toe: &toe[s],
            pelvis: &pelvis,
            rate_hz: rate,
            direction,
            vertical,
            min_interval_s: opts.min_event_interval_s,
        };
        let strikes = opts.strike_method.detect(&markers)?;
        let offs = if opts.off_method == opts.strike_method {
            strikes.foot_offs.clone()
        } else {
            opts.off_method.detect(&markers)?.foot_offs
        };
        kin.push(FootEvents { foot_strikes: strikes.foot_strikes, foot_offs: offs });
    }
    // Plate events (side, strike?, time) to merge once the kinematic events are calibrated, and
    // the plate/kinematic pairs the calibration is estimated from.
    let mut plate_events: Vec<(usize, bool, f64)> = Vec::new();
    let (mut strike_pairs, mut off_pairs) = (Vec::new(), Vec::new());

    // Plate events, assigned to the nearest heel/toe midpoint over the contact.
    let mut plate_reports = Vec::new();
    let horizontal = |p: [f64; 3]| {
        let axes: Vec<usize> = (0..3).filter(|&a| a != vertical).collect();
        [p[axes[0]], p[axes[1]]]
    };
    for plate in plates {
        for c in contacts(&plate.fz, plate.rate_hz, opts.threshold_n, 0.1)? {
            // Assign on the first 20 % of the contact (loading response): the other foot is
            // then a step away, whereas averaged over stance the swing foot passes the plate.
            let t0 = c.on_sample as f64 / plate.rate_hz;
            let t1 = c.off_sample as f64 / plate.rate_hz;
            let t_end = t0 + 0.2 * (t1 - t0);
            let (f0, f1) = (
                (t0 * rate).ceil() as usize,
                ((t_end * rate).floor() as usize).min(n.saturating_sub(1)),
            );
            let (mut dist, mut cnt) = ([0.0f64; 2], 0usize);
            for f in f0..=f1.max(f0) {
                let k = ((f as f64 / rate) * plate.rate_hz).round() as usize;
                let Some(cop) = plate.cop.get(k).filter(|p| p.iter().all(|v| v.is_finite())) else {
                    continue;
                };
                let cop = horizontal(*cop);
                let d: Vec<f64> = (0..2)
                    .map(|s| match (heel[s].get(f), toe[s].get(f)) {
                        (Some(h), Some(t)) => segment_distance(cop, horizontal(*h), horizontal(*t)),
                        _ => f64::NAN,
                    })
                    .collect();
                if d.iter().all(|v| v.is_finite()) {
                    dist[0] += d[0];
                    dist[1] += d[1];
                    cnt += 1;
                }
            }
            let assignment = if cnt == 0 {
                Assignment::Unassigned("no frame with both the centre of pressure and all foot markers at the start of the contact".into())
            } else {
                // Distances to each foot's heel–toe segment: pass them as points at that
                // distance from the centre of pressure.
                let (dl, dr) = (dist[0] / cnt as f64, dist[1] / cnt as f64);
                assign_foot(
                    [0.0, 0.0],
                    Some([dl, 0.0]),
                    Some([dr, 0.0]),
                    opts.max_foot_distance_m,
                    0.05,
                )
            };
            let mut report = PlateContactReport {
                plate: plate.number,
                strike_s: c.strike_time,
                off_s: c.off_time,
                assignment: assignment.clone(),
                strike_minus_kinematic_s: None,
                off_minus_kinematic_s: None,
            };
            if let Assignment::Foot(side) = assignment {
                let s = if side == Side::Left { 0 } else { 1 };
                let nearest = |times: &[f64], t: f64| {
                    times
                        .iter()
                        .copied()
                        .min_by(|a, b| (a - t).abs().total_cmp(&(b - t).abs()))
                        .filter(|k| (k - t).abs() <= opts.merge_window_s)
                };
                if let Some(t) = c.strike_time {
                    let k = nearest(&kin[s].foot_strikes, t);
                    report.strike_minus_kinematic_s = k.map(|k| t - k);
                    if let Some(k) = k {
                        strike_pairs.push(PlateKinematicPair { side, plate_s: t, kinematic_s: k });
                    }
                    plate_events.push((s, true, t));
                }
                if let Some(t) = c.off_time {
                    let k = nearest(&kin[s].foot_offs, t);
                    report.off_minus_kinematic_s = k.map(|k| t - k);
                    if let Some(k) = k {
                        off_pairs.push(PlateKinematicPair { side, plate_s: t, kinematic_s: k });
                    }
                    plate_events.push((s, false, t));
                }
            } else if let Assignment::Unassigned(why) = &assignment {
                warnings.push(format!(
                    "plate {} contact at {:.3} s not assigned: {why}",
                    plate.number, t0
                ));
            }
            plate_reports.push(report);
        }
    }
    let event_calibration = (opts.calibrate_events
        && !(strike_pairs.is_empty() && off_pairs.is_empty()))
    .then(|| calibration(&strike_pairs, &off_pairs));
    let mut events: Vec<FootEvents> = match &event_calibration {
        Some(cal) => {
            vec![calibrate(&kin[0], Side::Left, cal), calibrate(&kin[1], Side::Right, cal)]
        }
        None => kin.clone(),
    };
    for (s, strike, t) in plate_events {
        if let Some(e) = events.get_mut(s) {
            let times = if strike { &mut e.foot_strikes } else { &mut e.foot_offs };
            replace_or_insert(times, t, opts.merge_window_s);
        }
    }

    let mut all_cycles = Vec::new();
    let mut params = Vec::new();
    for (s, side) in [(0usize, Side::Left), (1, Side::Right)] {
        let cyc = cycles(side, &events[s], &events[1 - s], opts.max_stride_s);
        for c in &cyc {
            let own = Trajectory { positions: &heel[s], rate_hz: rate };
            let other = Trajectory { positions: &heel[1 - s], rate_hz: rate };
            let mut p = cycle_parameters(c, own, other, direction, vertical)?;
            let pel = Trajectory { positions: &pelvis, rate_hz: rate };
            if let Some((lat, vert)) =
                crate::pelvis_excursion::pelvis_excursion(pel, c, direction, vertical)
            {
                p.pelvis_lateral_m = Some(lat);
                p.pelvis_vertical_m = Some(vert);
            }
            params.push(p);
        }
        all_cycles.extend(cyc);
    }
    if treadmill {
        belt_correction(
            &mut params,
            &all_cycles,
            [&heel[0], &heel[1]],
            [&toe[0], &toe[1]],
            direction,
            rate,
            &mut warnings,
        );
    }
    if params.is_empty() {
        warnings
            .push("no complete gait cycle (two foot strikes of the same foot) in the trial".into());
    }
    let summary = summarize(&params);
    let phases = all_cycles.iter().filter_map(crate::phases::perry_phases).collect();
    let [left, right] = [events[0].clone(), events[1].clone()];
    let [left_kinematic, right_kinematic] = [kin[0].clone(), kin[1].clone()];
    Ok(GaitReport {
        vertical_axis: vertical,
        direction,
        pelvis_markers: pelvis_labels,
        strike_method: opts.strike_method,
        off_method: opts.off_method,
        left,
        right,
        left_kinematic,
        right_kinematic,
        event_calibration,
        plate_contacts: plate_reports,
        cycles: all_cycles,
        parameters: params,
        phases,
        first_frame_time_s: 0.0,
        summary,
        warnings,
    })
}

impl GaitReport {
    /// The report with every time moved to the trial's own time base, in which the first frame
    /// is at `first_frame_time_s` [s] (a C3D's `(first_frame − 1) / rate`, as the STO files of
    /// `exodyn analyze` use): events, plate contacts, cycles, parameters' start times, phases.
    /// Durations and percentages are unchanged.
    pub fn in_trial_time(&self, first_frame_time_s: f64) -> GaitReport {
        let dt = first_frame_time_s - self.first_frame_time_s;
        let shift = |e: &FootEvents| FootEvents {
            foot_strikes: e.foot_strikes.iter().map(|t| t + dt).collect(),
            foot_offs: e.foot_offs.iter().map(|t| t + dt).collect(),
        };
        let mut r = self.clone();
        r.left = shift(&self.left);
        r.right = shift(&self.right);
        r.left_kinematic = shift(&self.left_kinematic);
        r.right_kinematic = shift(&self.right_kinematic);
        for c in &mut r.plate_contacts {
            c.strike_s = c.strike_s.map(|t| t + dt);
            c.off_s = c.off_s.map(|t| t + dt);
        }
        for c in &mut r.cycles {
            c.start += dt;
            c.end += dt;
            for t in [&mut c.foot_off, &mut c.opposite_foot_off, &mut c.opposite_foot_strike] {
                *t = t.map(|t| t + dt);
            }
        }
        for p in &mut r.parameters {
            p.start_s += dt;
        }
        for c in &mut r.phases {
            c.start_s += dt;
            for p in &mut c.phases {
                p.start_s += dt;
                p.end_s += dt;
            }
        }
        r.first_frame_time_s = first_frame_time_s;
        r
    }
}

/// Horizontal distance from `p` to the segment `a`–`b`.
fn segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let ab = [b[0] - a[0], b[1] - a[1]];
    let ap = [p[0] - a[0], p[1] - a[1]];
    let len2 = ab[0] * ab[0] + ab[1] * ab[1];
    let u = if len2 > 0.0 { ((ap[0] * ab[0] + ap[1] * ab[1]) / len2).clamp(0.0, 1.0) } else { 0.0 };
    (ap[0] - u * ab[0]).hypot(ap[1] - u * ab[1])
}

/// Treadmill: the belt carries the stance foot backwards, so a stride measured in the lab is
/// short by the belt travel. The belt speed is the backward speed of the heel–toe midpoint over
/// the middle third of stance (foot flat); stride length += v_belt T and speed = length / T.
fn belt_correction(
    params: &mut [CycleParameters],
    cycles: &[Cycle],
    heel: [&[[f64; 3]]; 2],
    toe: [&[[f64; 3]]; 2],
    d: [f64; 3],
    rate: f64,
    warnings: &mut Vec<String>,
) {
    let mut speeds = Vec::new();
    for (p, c) in params.iter_mut().zip(cycles) {
        let s = if c.side == Side::Left { 0 } else { 1 };
        let Some(fo) = c.foot_off else { continue };
        let (t0, t1) = (c.start + (fo - c.start) / 3.0, c.start + 2.0 * (fo - c.start) / 3.0);
        let at = |t: f64| {
            let h = Trajectory { positions: heel[s], rate_hz: rate }.at(t)?;
            let o = Trajectory { positions: toe[s], rate_hz: rate }.at(t)?;
            Some((0..3).map(|a| 0.5 * (h[a] + o[a]) * d[a]).sum::<f64>())
        };
        let (Some(x0), Some(x1)) = (at(t0), at(t1)) else { continue };
        let v_belt = -(x1 - x0) / (t1 - t0);
        // each step gains the belt travel over its own duration, so they still add up
        if let (Some(l), Some(ofs)) = (p.step_length_m.as_mut(), c.opposite_foot_strike) {
            *l += v_belt * (c.end - ofs);
        }
        if let (Some(l), Some(ofs)) = (p.opposite_step_length_m.as_mut(), c.opposite_foot_strike) {
            *l += v_belt * (ofs - c.start);
        }
        if let Some(l) = p.stride_length_m.as_mut() {
            *l += v_belt * p.stride_time_s;
            p.speed_m_per_s = Some(*l / p.stride_time_s);
        }
        speeds.push(v_belt);
    }
    if let Some((m, sd)) = mean_sd(speeds.iter().map(|v| Some(*v))) {
        warnings.push(format!("belt speed estimated from the stance foot: {m:.3} ± {sd:.3} m/s; stride length and speed include it"));
    }
}

/// Horizontal distance between the first and last valid pelvis positions [m].
fn travelled(pelvis: &[[f64; 3]], vertical: usize) -> f64 {
    let valid = |p: &&[f64; 3]| p.iter().all(|v| v.is_finite());
    match (pelvis.iter().find(valid), pelvis.iter().rev().find(valid)) {
        (Some(a), Some(b)) => {
            (0..3).filter(|&i| i != vertical).map(|i| (b[i] - a[i]).powi(2)).sum::<f64>().sqrt()
        }
        _ => 0.0,
    }
}

fn replace_or_insert(times: &mut Vec<f64>, t: f64, window: f64) {
    if let Some(i) = times.iter().position(|k| (k - t).abs() <= window) {
        times[i] = t; // ok: i from position()
    } else {
        times.push(t);
        times.sort_by(f64::total_cmp);
    }
}

fn summarize(params: &[CycleParameters]) -> Vec<SummaryRow> {
    type Getter = fn(&CycleParameters) -> Option<f64>;
    let quantities: [(&str, &str, Getter); 15] = [
        ("stride_time", "s", |p| Some(p.stride_time_s)),
        ("cadence", "steps/min", |p| Some(p.cadence_steps_per_min)),
        ("stride_length", "m", |p| p.stride_length_m),
        ("step_length", "m", |p| p.step_length_m),
        ("step_pct_stride", "% stride", |p| {
            p.step_length_m.zip(p.stride_length_m).map(|(s, l)| 100.0 * s / l)
        }),
        ("speed", "m/s", |p| p.speed_m_per_s),
        ("stance", "% cycle", |p| p.stance_pct),
        ("swing", "% cycle", |p| p.swing_pct),
        ("stance_time", "s", |p| p.stance_s),
        ("swing_time", "s", |p| p.swing_s),
        ("double_support", "% cycle", |p| p.double_support_pct),
        ("single_support", "% cycle", |p| p.single_support_pct),
        ("base_width", "m", |p| p.base_width_m),
        ("pelvis_lateral", "m", |p| p.pelvis_lateral_m),
        ("pelvis_vertical", "m", |p| p.pelvis_vertical_m),
    ];
    let mut rows = Vec::new();
    for side in ["Left", "Right", "Both"] {
        let chosen: Vec<&CycleParameters> =
            params.iter().filter(|p| side == "Both" || p.side.name() == side).collect();
        for (name, unit, get) in quantities.iter() {
            let vals: Vec<Option<f64>> = chosen.iter().map(|p| get(p)).collect();
            let n = vals.iter().flatten().count();
            if let Some((mean, sd)) = mean_sd(vals) {
                rows.push(SummaryRow {
                    side: side.into(),
                    quantity: name.to_string(),
                    unit: unit.to_string(),
                    mean,
                    sd,
                    n,
                });
            }
        }
    }
    rows
}
