//! Excursions of the pelvis centre over a gait cycle: its lateral and vertical ranges, the
//! "lateral hip displacement" and "vertical hip displacement" of seed 001's Table 2
//! (`001_94cce2797cee93b4.txt`: 0.125 m and 0.058 m in ARGO gait, 0.05 m normal).
//!
//! Over the cycle's frames, with `l` the horizontal unit vector across the walkway
//! (`vertical × direction`) and `u` the vertical: lateral = max(p·l) − min(p·l), vertical =
//! max(p·u) − min(p·u), `p` the pelvis centre (the mean of the pelvis markers). A frame with a
//! missing pelvis is skipped; `None` when fewer than half of the cycle's frames remain.

use crate::cycles::Cycle;
use crate::spatiotemporal::Trajectory;

/// `(lateral, vertical)` ranges [m] of `pelvis` over `cycle` (module doc).
pub fn pelvis_excursion(
    pelvis: Trajectory<'_>,
    cycle: &Cycle,
    direction: [f64; 3],
    vertical: usize,
) -> Option<(f64, f64)> {
    if vertical > 2 || pelvis.rate_hz.is_nan() || pelvis.rate_hz <= 0.0 {
        return None;
    }
    let mut up = [0.0; 3];
    up[vertical] = 1.0;
    let lateral = [
        up[1] * direction[2] - up[2] * direction[1],
        up[2] * direction[0] - up[0] * direction[2],
        up[0] * direction[1] - up[1] * direction[0],
    ];
    let first = (cycle.start * pelvis.rate_hz).ceil().max(0.0) as usize;
    let last = ((cycle.end * pelvis.rate_hz).floor() as usize)
        .min(pelvis.positions.len().saturating_sub(1));
    if last <= first {
        return None;
    }
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    let mut used = 0usize;
    for p in &pelvis.positions[first..=last] {
        if !p.iter().all(|x| x.is_finite()) {
            continue;
        }
        used += 1;
        let v = [lateral[0] * p[0] + lateral[1] * p[1] + lateral[2] * p[2], p[vertical]];
        for k in 0..2 {
            lo[k] = lo[k].min(v[k]);
            hi[k] = hi[k].max(v[k]);
        }
    }
    // at least half of the cycle's last - first + 1 frames
    (2 * used > last - first).then(|| (hi[0] - lo[0], hi[1] - lo[1]))
}

#[cfg(test)]
#[path = "tests/pelvis_excursion_unit.rs"]
mod tests;
