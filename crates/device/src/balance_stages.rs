//! Stages of a balance-recovery motion found from the motion (seed 002 §II: I beginning forward
//! unbalance, II swing of the leg forward, III striding to regain balance).
//!
//! Two detectors on the speed of a point (the stepping foot, the hip or the centre of mass):
//! - [`StageMethod::Threshold`]: the stepping foot's swing is where its speed exceeds a
//!   threshold; stage II runs from the first up-crossing to the last down-crossing after the
//!   speed's maximum: boundaries `t_first, t_on, t_off, t_last`.
//! - [`StageMethod::Minima`]: the `n − 1` deepest interior local minima of the speed (e.g. the
//!   hip's or the centre of mass's) split the trial into `n` stages.

use crate::DeviceError;

/// How [`detect_stages`] finds the boundaries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StageMethod {
    /// Three stages around the interval where the speed exceeds `threshold` [m/s]
    /// (`None`: 10 % of the speed's maximum).
    Threshold(Option<f64>),
    /// `stages` stages split at the deepest interior local minima of the speed.
    Minima(usize),
}

/// Default threshold as a fraction of the peak speed.
pub const DEFAULT_THRESHOLD_FRACTION: f64 = 0.1;

/// Stage boundaries [s] (first and last sample times included) from `speed` [m/s] sampled at
/// `time` [s]. An error when the motion has no such structure (the speed never crosses the
/// threshold, too few minima), naming what was looked for.
pub fn detect_stages(
    time: &[f64],
    speed: &[f64],
    method: StageMethod,
) -> Result<Vec<f64>, DeviceError> {
    let n = time.len();
    if n < 3 {
        return Err(DeviceError::TooFewSamples {
            found: n,
            needed: 3,
            context: " to find the stages".into(),
        });
    }
    if speed.len() != n {
        return Err(DeviceError::Mismatch {
            what: format!("{} speeds for {n} times", speed.len()),
        });
    }
    if let Some(k) = speed.iter().position(|s| !s.is_finite()) {
        return Err(DeviceError::NotFinite { what: "speed".into(), sample: k });
    }
    let (t0, t1) = (time[0], time[n - 1]);
    match method {
        StageMethod::Threshold(thr) => {
            let (imax, vmax) = speed
                .iter()
                .copied()
                .enumerate()
                .fold((0, f64::NEG_INFINITY), |b, (i, s)| if s > b.1 { (i, s) } else { b });
            let thr = thr.unwrap_or(DEFAULT_THRESHOLD_FRACTION * vmax);
            if !(thr.is_finite() && thr > 0.0) || vmax <= thr {
                return Err(DeviceError::InvalidInput {
                    what: format!("stage threshold {thr} m/s (peak speed {vmax} m/s)"),
                    hint: "the point never moves faster than the threshold; give a lower --stage-threshold, another --stage-point, or --stages".into(),
                });
            }
            // the up-crossing before the maximum and the down-crossing after it
            let on = (0..imax).rev().find(|&i| speed[i] <= thr);
            let off = (imax + 1..n).find(|&i| speed[i] <= thr);
            let (Some(on), Some(off)) = (on, off) else {
                return Err(DeviceError::InvalidInput {
                    what: format!("the speed is above {thr} m/s at the start or the end of the trial"),
                    hint: "the swing must start and end inside the trial; give --stages or a higher --stage-threshold".into(),
                });
            };
            let cross = |i: usize, j: usize| {
                // linear interpolation of the crossing between samples i and j
                let (a, b) = (speed[i] - thr, speed[j] - thr);
                if a == b { time[i] } else { time[i] + (time[j] - time[i]) * a / (a - b) }
            };
            Ok(vec![t0, cross(on, on + 1), cross(off - 1, off), t1])
        }
        StageMethod::Minima(stages) => {
            if stages < 2 {
                return Err(DeviceError::InvalidInput {
                    what: format!("{stages} stages"),
                    hint: "ask for at least two stages".into(),
                });
            }
            let mut minima: Vec<usize> = (1..n - 1)
                .filter(|&i| speed[i] < speed[i - 1] && speed[i] <= speed[i + 1])
                .collect();
            if minima.len() < stages - 1 {
                return Err(DeviceError::InvalidInput {
                    what: format!("{} interior speed minima for {stages} stages", minima.len()),
                    hint: "give --stages, or use the threshold method".into(),
                });
            }
            minima.sort_by(|&a, &b| speed[a].total_cmp(&speed[b]));
            minima.truncate(stages - 1);
            minima.sort_unstable();
            let mut b = vec![t0];
            b.extend(minima.iter().map(|&i| time[i]));
            b.push(t1);
            Ok(b)
        }
    }
}

/// Checks user-given stage boundaries against the trial's time span (`tolerance` [s] either
/// side, e.g. half a sample): an error names the boundary outside the trial.
pub fn check_stages_in_trial(
    boundaries: &[f64],
    first: f64,
    last: f64,
    tolerance: f64,
) -> Result<(), DeviceError> {
    for &b in boundaries {
        if !(b.is_finite() && b >= first - tolerance && b <= last + tolerance) {
            return Err(DeviceError::InvalidInput {
                what: format!("stage boundary {b} s is outside the trial ({first} s to {last} s)"),
                hint: "give boundaries within the trial's time span".into(),
            });
        }
    }
    Ok(())
}
