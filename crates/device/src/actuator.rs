//! Actuator requirements of one joint from its angle and moment over a motion: peak and RMS
//! torque, peak speed, peak positive/negative power, work, and the torque–speed envelope a
//! motor–gearbox must cover (seed 000 §3: actuator design from the joint torques, with a
//! correction factor).

use crate::DeviceError;
use crate::error::{check_finite, check_len};

/// `dθ/dt` by second-order finite differences on a possibly non-uniform time grid
/// (three-point formulas, one-sided at the ends) [unit of `x` per s].
pub fn derivative(time: &[f64], x: &[f64]) -> Result<Vec<f64>, DeviceError> {
    let n = time.len();
    check_len("series", x, n)?;
    check_time(time, 3)?;
    check_finite("series", x)?;
    let mut d = vec![0.0; n];
    let three = |i: usize, h1: f64, h2: f64, at: usize| -> f64 {
        let (f0, f1, f2) = (x[i], x[i + 1], x[i + 2]);
        match at {
            0 => {
                -(2.0 * h1 + h2) / (h1 * (h1 + h2)) * f0 + (h1 + h2) / (h1 * h2) * f1
                    - h1 / (h2 * (h1 + h2)) * f2
            }
            1 => {
                -h2 / (h1 * (h1 + h2)) * f0
                    + (h2 - h1) / (h1 * h2) * f1
                    + h1 / (h2 * (h1 + h2)) * f2
            }
            _ => {
                h2 / (h1 * (h1 + h2)) * f0 - (h1 + h2) / (h1 * h2) * f1
                    + (2.0 * h2 + h1) / (h2 * (h1 + h2)) * f2
            }
        }
    };
    for (i, di) in d.iter_mut().enumerate() {
        let (start, at) = match i {
            0 => (0, 0),
            _ if i == n - 1 => (n - 3, 2),
            _ => (i - 1, 1),
        };
        let (h1, h2) = (time[start + 1] - time[start], time[start + 2] - time[start + 1]);
        *di = three(start, h1, h2, at);
    }
    Ok(d)
}

/// Checks time is finite, strictly increasing and has at least `needed` samples.
pub(crate) fn check_time(time: &[f64], needed: usize) -> Result<(), DeviceError> {
    if time.len() < needed {
        return Err(DeviceError::TooFewSamples {
            found: time.len(),
            needed,
            context: String::new(),
        });
    }
    check_finite("time", time)?;
    if let Some(i) = time.windows(2).position(|w| w[1] <= w[0]) {
        return Err(DeviceError::InvalidInput {
            what: format!("time is not strictly increasing at sample {}", i + 1),
            hint: "sort the rows by time and remove duplicates".into(),
        });
    }
    Ok(())
}

/// What an actuator of one joint must deliver, with the correction factor applied to the
/// torque (so to power and work too; speeds are unchanged).
#[derive(Debug, Clone, PartialEq)]
pub struct ActuatorRequirements {
    /// The correction (safety) factor applied to the torque [−].
    pub factor: f64,
    /// Largest positive torque [N m].
    pub max_torque: f64,
    /// Most negative torque [N m].
    pub min_torque: f64,
    /// Peak absolute torque [N m] and its time [s].
    pub peak_torque: (f64, f64),
    /// RMS torque over the series, `√(∫τ² dt / T)` (trapezoid) [N m].
    pub rms_torque: f64,
    /// Peak absolute joint speed [rad/s] and its time [s].
    pub peak_speed: (f64, f64),
    /// Peak positive power `τ θ̇` (generation) [W] and its time [s] (0 if never positive).
    pub peak_positive_power: (f64, f64),
    /// Most negative power (absorption) [W] and its time [s] (0 if never negative).
    pub peak_negative_power: (f64, f64),
    /// Positive work `∫ τ dθ` over the intervals where it is positive [J].
    pub positive_work: f64,
    /// Negative work over the intervals where it is negative [J] (≤ 0).
    pub negative_work: f64,
    /// Net work `∫ τ dθ` over the series (per cycle when the series is one cycle) [J].
    pub net_work: f64,
    /// Torque–speed envelope: the operating points `(|θ̇|, |τ|)` not exceeded in both speed and
    /// torque by another, by increasing speed [rad/s, N m]. A motor–gearbox curve above every
    /// point covers the motion.
    pub envelope: Vec<(f64, f64)>,
}

/// Requirements from `time` [s], `angle` [rad], `moment` [N m] and optionally the angular
/// velocity [rad/s] (else differentiated from `angle` with [`derivative`]); `factor` ≥ 1
/// scales the torque (e.g. a correction factor from [`crate::uncertainty`]).
pub fn requirements(
    time: &[f64],
    angle: &[f64],
    moment: &[f64],
    velocity: Option<&[f64]>,
    factor: f64,
) -> Result<ActuatorRequirements, DeviceError> {
    let n = time.len();
    check_time(time, 3)?;
    check_len("angle", angle, n)?;
    check_len("moment", moment, n)?;
    check_finite("angle", angle)?;
    check_finite("moment", moment)?;
    if !(factor.is_finite() && factor > 0.0) {
        return Err(DeviceError::InvalidInput {
            what: format!("correction factor {factor}"),
            hint: "give a positive factor, e.g. 1.3".into(),
        });
    }
    let w = match velocity {
        Some(v) => {
            check_len("velocity", v, n)?;
            check_finite("velocity", v)?;
            v.to_vec()
        }
        None => derivative(time, angle)?,
    };
    let tau = |i: usize| factor * moment[i];
    let argmax = |f: &dyn Fn(usize) -> f64| {
        (0..n).fold((f64::NEG_INFINITY, 0.0), |b, i| if f(i) > b.0 { (f(i), time[i]) } else { b })
    };
    let max_torque = argmax(&|i| tau(i)).0;
    let min_torque = -argmax(&|i| -tau(i)).0;
    let peak_torque = argmax(&|i| tau(i).abs());
    let peak_speed = argmax(&|i| w[i].abs());
    let pp = argmax(&|i| tau(i) * w[i]);
    let pn = argmax(&|i| -tau(i) * w[i]);
    let peak_positive_power = if pp.0 > 0.0 { pp } else { (0.0, 0.0) };
    let peak_negative_power = if pn.0 > 0.0 { (-pn.0, pn.1) } else { (0.0, 0.0) };
    let (mut sq, mut pos, mut neg) = (0.0, 0.0, 0.0);
    for i in 0..n - 1 {
        let dt = time[i + 1] - time[i];
        sq += 0.5 * (tau(i) * tau(i) + tau(i + 1) * tau(i + 1)) * dt;
        // ∫ τ dθ by the trapezoid rule: exact for τ linear in θ (a spring)
        let dw = 0.5 * (tau(i) + tau(i + 1)) * (angle[i + 1] - angle[i]);
        if dw > 0.0 { pos += dw } else { neg += dw }
    }
    let rms_torque = (sq / (time[n - 1] - time[0])).sqrt();
    Ok(ActuatorRequirements {
        factor,
        max_torque,
        min_torque,
        peak_torque,
        rms_torque,
        peak_speed,
        peak_positive_power,
        peak_negative_power,
        positive_work: pos,
        negative_work: neg,
        net_work: pos + neg,
        envelope: envelope((0..n).map(|i| (w[i].abs(), tau(i).abs()))),
    })
}

/// The non-dominated operating points `(speed, torque)`: none has another point with both a
/// higher speed and a higher torque. Sorted by increasing speed (and so decreasing torque).
pub fn envelope(points: impl Iterator<Item = (f64, f64)>) -> Vec<(f64, f64)> {
    let mut p: Vec<(f64, f64)> = points.collect();
    p.sort_by(|a, b| b.0.total_cmp(&a.0).then(b.1.total_cmp(&a.1)));
    let mut out = Vec::new();
    let mut best = f64::NEG_INFINITY;
    for (s, t) in p {
        if t > best {
            out.push((s, t));
            best = t;
        }
    }
    out.reverse();
    out
}
