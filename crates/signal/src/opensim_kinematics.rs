//! Coordinate kinematics as OpenSim's Inverse Dynamics tool computes them
//! (docs/theory/signal.md, §4 and §7): pad and low-pass filter the coordinate
//! ([`opensim_storage_lowpass`]), fit the natural quintic interpolating spline over the padded
//! samples (OpenSim's `GCVSplineSet(5, …)` with error variance 0), and evaluate q, q̇, q̈ at the
//! padded samples' own times from the last one at or before `t_start` to the last one at or
//! before `t_end` (`Storage::findIndex`). Those are the times of OpenSim's
//! `inverse_dynamics.sto` rows (e.g. 0.39999976 s, not 0.4 s, for the Gait2354 example,
//! because of OpenSim's resampling at the smallest time step).

use crate::error::{Result, SignalError};
use crate::opensim_iir::opensim_storage_lowpass;
use crate::smoothing_spline::SmoothingSpline;

/// q, q̇, q̈ of one coordinate at OpenSim's ID output times. Units: those of the input per
/// second and per second squared (OpenSim converts degrees to radians before splining, which
/// scales all three alike).
#[derive(Debug, Clone, PartialEq)]
pub struct OpensimKinematics {
    /// Output times, s.
    pub times: Vec<f64>,
    /// Filtered coordinate.
    pub q: Vec<f64>,
    /// First derivative.
    pub qd: Vec<f64>,
    /// Second derivative.
    pub qdd: Vec<f64>,
}

/// See the module documentation. `cutoff_hz = None` skips the filter (OpenSim's
/// `lowpass_cutoff_frequency_for_coordinates = -1`; no padding then either).
pub fn opensim_id_kinematics(
    times: &[f64],
    q: &[f64],
    cutoff_hz: Option<f64>,
    t_start: f64,
    t_end: f64,
) -> Result<OpensimKinematics> {
    let (t, y) = match cutoff_hz {
        Some(fc) => opensim_storage_lowpass(times, q, fc)?,
        None => (times.to_vec(), q.to_vec()),
    };
    let spline = SmoothingSpline::interpolate(&t, &y, 3)?;
    let last_at_or_before = |x: f64| t.iter().rposition(|&ti| ti <= x);
    let (Some(i0), Some(i1)) = (last_at_or_before(t_start), last_at_or_before(t_end)) else {
        return Err(SignalError::BadParameter {
            name: "ID time range (s)",
            value: format!("{t_start}..{t_end}"),
            hint: "must start at or after the first sample",
        });
    };
    if i1 < i0 {
        return Err(SignalError::BadParameter {
            name: "ID time range (s)",
            value: format!("{t_start}..{t_end}"),
            hint: "the end must not be before the start",
        });
    }
    let out_t = t[i0..=i1].to_vec();
    let mut k = OpensimKinematics {
        q: Vec::with_capacity(out_t.len()),
        qd: Vec::with_capacity(out_t.len()),
        qdd: Vec::with_capacity(out_t.len()),
        times: out_t,
    };
    for &ti in &k.times {
        let [a, b, c] = spline.eval_derivatives(ti);
        k.q.push(a);
        k.qd.push(b);
        k.qdd.push(c);
    }
    Ok(k)
}
