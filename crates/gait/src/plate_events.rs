//! Foot strike and foot off from a force plate, and which foot made the contact.
//!
//! A contact starts at the first sample whose vertical force reaches the threshold and ends at
//! the first sample below it again (theory Eq. G1). Event times are the linearly interpolated
//! threshold crossings. The foot is the one whose marker (heel/toe midpoint, or a foot frame
//! origin) is nearest to the mean centre of pressure during the contact (Eq. G2); a contact is
//! left unassigned when no foot is near enough or both are about equally near (two feet on one
//! plate), because inverse dynamics with the wrong or a shared load would be wrong.

use crate::{GaitError, Side};

/// Default contact threshold on the vertical force [N] (CONVENTIONS.md).
pub const DEFAULT_THRESHOLD_N: f64 = 20.0;

/// One contact on a plate, in samples of the force signal.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Contact {
    /// First sample at or above the threshold.
    pub on_sample: usize,
    /// First sample below the threshold after the contact (`n` when the record ends first).
    pub off_sample: usize,
    /// Interpolated foot-strike time [s]; `None` when the record starts during the contact.
    pub strike_time: Option<f64>,
    /// Interpolated foot-off time [s]; `None` when the record ends during the contact.
    pub off_time: Option<f64>,
}

/// Contacts of a vertical-force signal `fz` [N] sampled at `rate_hz`, with the force at or above
/// `threshold_n` for at least `min_duration_s`. The sign of `fz` is taken as given: pass the
/// force the foot exerts upward on the body (positive in contact).
pub fn contacts(
    fz: &[f64],
    rate_hz: f64,
    threshold_n: f64,
    min_duration_s: f64,
) -> Result<Vec<Contact>, GaitError> {
    if !(rate_hz.is_finite() && rate_hz > 0.0) {
        return Err(GaitError::InvalidInput {
            what: format!("sampling rate {rate_hz} Hz"),
            hint: "must be positive".into(),
        });
    }
    if !(threshold_n.is_finite() && threshold_n > 0.0) {
        return Err(GaitError::InvalidInput {
            what: format!("threshold {threshold_n} N"),
            hint: "must be positive".into(),
        });
    }
    let dt = 1.0 / rate_hz;
    let above = |k: usize| fz.get(k).is_some_and(|f| *f >= threshold_n);
    // Linear crossing between samples k−1 and k.
    let crossing = |k: usize| -> f64 {
        let (a, b) = (fz[k - 1], fz[k]);
        let frac = if (b - a).abs() > 0.0 && a.is_finite() && b.is_finite() {
            ((threshold_n - a) / (b - a)).clamp(0.0, 1.0)
        } else {
            1.0
        };
        (k as f64 - 1.0 + frac) * dt
    };
    let mut out = Vec::new();
    let mut k = 0;
    let n = fz.len();
    while k < n {
        if !above(k) {
            k += 1;
            continue;
        }
        let on = k;
        while k < n && above(k) {
            k += 1;
        }
        let off = k;
        if (off - on) as f64 * dt >= min_duration_s {
            out.push(Contact {
                on_sample: on,
                off_sample: off,
                strike_time: (on > 0).then(|| crossing(on)),
                off_time: (off < n).then(|| crossing(off)),
            });
        }
    }
    Ok(out)
}

/// Outcome of the foot assignment of a contact.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub enum Assignment {
    /// The contact belongs to this foot.
    Foot(Side),
    /// No foot could be assigned; the reason says why.
    Unassigned(String),
}

/// Assigns a contact to the foot nearest to its mean centre of pressure, all as horizontal
/// (floor-plane) coordinates [m]. `left`/`right` are the feet's positions averaged over the
/// contact (`None` when the markers are missing). Unassigned when the nearest foot is farther
/// than `max_distance_m`, or when the other foot is within `ambiguity_m` of being as near.
pub fn assign_foot(
    cop: [f64; 2],
    left: Option<[f64; 2]>,
    right: Option<[f64; 2]>,
    max_distance_m: f64,
    ambiguity_m: f64,
) -> Assignment {
    let dist = |p: Option<[f64; 2]>| {
        p.map(|p| (p[0] - cop[0]).hypot(p[1] - cop[1])).filter(|d| d.is_finite())
    };
    let (dl, dr) = (dist(left), dist(right));
    let (side, near, other) = match (dl, dr) {
        (None, None) => return Assignment::Unassigned("no foot markers during the contact".into()),
        (Some(l), None) => (Side::Left, l, None),
        (None, Some(r)) => (Side::Right, r, None),
        (Some(l), Some(r)) if l <= r => (Side::Left, l, Some(r)),
        (Some(l), Some(r)) => (Side::Right, r, Some(l)),
    };
    if near > max_distance_m {
        return Assignment::Unassigned(format!(
            "nearest foot ({}) is {near:.3} m from the centre of pressure (limit {max_distance_m} m)",
            side.name()
        ));
    }
    if let Some(o) = other
        && o - near < ambiguity_m
    {
        return Assignment::Unassigned(format!(
            "both feet are near the centre of pressure ({near:.3} m and {o:.3} m): two feet on one plate?"
        ));
    }
    Assignment::Foot(side)
}
