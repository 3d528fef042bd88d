//! Foot strike and foot off from markers: Zeni, Richards & Higginson (2008) *Gait Posture*
//! 27:710–714. With `d` the unit horizontal direction of progression and the pelvis centre
//! (sacrum, or mean of the pelvic markers) as reference (theory Eq. G3):
//! foot strike = local maximum of `(heel − pelvis) · d` (the heel furthest ahead),
//! foot off = local minimum of `(toe − pelvis) · d` (the toe furthest behind).
//! Extrema are refined to sub-frame times by a parabola through three samples.

use crate::{FootEvents, GaitError};

/// Direction of progression: the pelvis displacement between its first and last valid
/// samples, projected on the floor (`vertical` axis removed), as a unit vector.
pub fn progression_direction(pelvis: &[[f64; 3]], vertical: usize) -> Result<[f64; 3], GaitError> {
    if vertical > 2 {
        return Err(GaitError::InvalidInput {
            what: format!("vertical axis {vertical}"),
            hint: "0, 1 or 2".into(),
        });
    }
    let valid = |p: &&[f64; 3]| p.iter().all(|v| v.is_finite());
    let (Some(first), Some(last)) = (pelvis.iter().find(valid), pelvis.iter().rev().find(valid))
    else {
        return Err(GaitError::TooFewSamples { what: "pelvis".into(), found: 0, needed: 2 });
    };
    let mut d = [last[0] - first[0], last[1] - first[1], last[2] - first[2]];
    d[vertical] = 0.0;
    let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    if n.is_nan() || n <= 0.1 {
        return Err(GaitError::NoProgression { distance_m: n });
    }
    Ok(d.map(|v| v / n))
}

/// Direction of progression from the feet, for treadmill walking where the pelvis stays in
/// place: the principal horizontal axis of the heels' motion relative to the pelvis (the feet
/// swing back and forth along it), signed so that the toes are ahead of the heels on average.
pub fn progression_direction_from_feet(
    pelvis: &[[f64; 3]],
    heels: [&[[f64; 3]]; 2],
    toes: [&[[f64; 3]]; 2],
    vertical: usize,
) -> Result<[f64; 3], GaitError> {
    if vertical > 2 {
        return Err(GaitError::InvalidInput {
            what: format!("vertical axis {vertical}"),
            hint: "0, 1 or 2".into(),
        });
    }
    let (a, b) = match vertical {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    };
    // 2×2 covariance of the horizontal heel-minus-pelvis positions.
    let mut pts = Vec::new();
    for heel in heels {
        for (h, p) in heel.iter().zip(pelvis) {
            let (u, v) = (h[a] - p[a], h[b] - p[b]);
            if u.is_finite() && v.is_finite() {
                pts.push((u, v));
            }
        }
    }
    if pts.len() < 10 {
        return Err(GaitError::TooFewSamples {
            what: "heels relative to the pelvis".into(),
            found: pts.len(),
            needed: 10,
        });
    }
    let n = pts.len() as f64;
    let (mu, mv) =
        (pts.iter().map(|p| p.0).sum::<f64>() / n, pts.iter().map(|p| p.1).sum::<f64>() / n);
    let (mut suu, mut svv, mut suv) = (0.0, 0.0, 0.0);
    for (u, v) in &pts {
        suu += (u - mu) * (u - mu);
        svv += (v - mv) * (v - mv);
        suv += (u - mu) * (v - mv);
    }
    // Principal axis angle of a symmetric 2×2 matrix.
    let angle = 0.5 * (2.0 * suv).atan2(suu - svv);
    let mut d = [0.0; 3];
    d[a] = angle.cos();
    d[b] = angle.sin();
    if !(suu + svv).is_finite() || suu + svv < 1e-8 * n {
        return Err(GaitError::NoProgression { distance_m: 0.0 });
    }
    // Sign: toes ahead of heels.
    let mut ahead = 0.0;
    for (heel, toe) in heels.iter().zip(toes) {
        for (h, t) in heel.iter().zip(toe) {
            let s = (t[a] - h[a]) * d[a] + (t[b] - h[b]) * d[b];
            if s.is_finite() {
                ahead += s;
            }
        }
    }
    if ahead < 0.0 {
        d = d.map(|v| -v);
    }
    Ok(d)
}

/// Zeni events of one foot. `heel`, `toe`, `pelvis` are lab positions [m] per frame (NaN in
/// gaps), `rate_hz` the frame rate, `direction` the unit direction of progression, and
/// `min_interval_s` the shortest time between two events of the same kind (0.5 s suits
/// walking). Returns times [s] from the first frame.
pub fn zeni_events(
    heel: &[[f64; 3]],
    toe: &[[f64; 3]],
    pelvis: &[[f64; 3]],
    rate_hz: f64,
    direction: [f64; 3],
    min_interval_s: f64,
) -> Result<FootEvents, GaitError> {
    if !(rate_hz.is_finite() && rate_hz > 0.0) {
        return Err(GaitError::InvalidInput {
            what: format!("frame rate {rate_hz} Hz"),
            hint: "must be positive".into(),
        });
    }
    let n = pelvis.len();
    if heel.len() != n || toe.len() != n {
        return Err(GaitError::InvalidInput {
            what: format!("{} heel, {} toe, {n} pelvis frames", heel.len(), toe.len()),
            hint: "give the same frames for all markers".into(),
        });
    }
    let rel = |m: &[[f64; 3]]| -> Vec<f64> {
        m.iter()
            .zip(pelvis)
            .map(|(a, p)| (0..3).map(|i| (a[i] - p[i]) * direction[i]).sum::<f64>())
            .collect()
    };
    let heel_rel = rel(heel);
    let toe_rel = rel(toe);
    let valid = heel_rel.iter().filter(|v| v.is_finite()).count();
    if valid < 5 {
        return Err(GaitError::TooFewSamples {
            what: "heel relative to pelvis".into(),
            found: valid,
            needed: 5,
        });
    }
    let window = ((min_interval_s * rate_hz) as usize).max(1);
    let strikes = extrema(&heel_rel, window, 1.0)
        .into_iter()
        .filter(|&(_, v)| v > 0.0)
        .map(|(t, _)| t / rate_hz);
    let offs = extrema(&toe_rel, window, -1.0)
        .into_iter()
        .filter(|&(_, v)| v < 0.0)
        .map(|(t, _)| t / rate_hz);
    Ok(FootEvents { foot_strikes: strikes.collect(), foot_offs: offs.collect() })
}

/// Local extrema of `sign · x` that are the largest within ±`window` samples (NaN samples never
/// qualify and no extremum is taken next to a gap or at the ends), as (sub-sample index, value).
fn extrema(x: &[f64], window: usize, sign: f64) -> Vec<(f64, f64)> {
    let n = x.len();
    let mut out = Vec::new();
    for k in 1..n.saturating_sub(1) {
        let v = sign * x[k];
        let (a, b) = (sign * x[k - 1], sign * x[k + 1]);
        if !(v.is_finite() && a.is_finite() && b.is_finite()) || v < a || v <= b {
            continue;
        }
        let lo = k.saturating_sub(window);
        let hi = (k + window).min(n - 1);
        if (lo..=hi).any(|j| j != k && sign * x[j] > v) {
            continue;
        }
        // Parabola through (k−1, a), (k, v), (k+1, b): vertex offset (a − b) / 2(a − 2v + b).
        let den = a - 2.0 * v + b;
        let off = if den.abs() > 0.0 { (0.5 * (a - b) / den).clamp(-0.5, 0.5) } else { 0.0 };
        out.push((k as f64 + off, x[k]));
    }
    out
}
