//! OpenSim's ground frame for a lab trial: y up, x forward (the direction of progression), z to
//! the right (`z = x × y`). A Vicon-style C3D is z up with any horizontal progression; OpenSim
//! shows such a trial lying on its side unless it is rotated.
//!
//! The rotation is a signed permutation of the lab axes: the vertical axis is given (C3D files
//! are z up; `--vertical`), the forward axis is the lab's horizontal axis (±) nearest to the
//! progression direction, detected from the displacement of the markers' centroid between the
//! first and the last frame where all markers used are present, or given. Snapping to a lab axis
//! keeps the rotation exact (no rounding of coordinates) and keeps the lab's walkway lines
//! straight; walking at an angle to the lab axes is reported.

use crate::Trial;

/// A signed lab axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    /// 0 = x, 1 = y, 2 = z.
    pub index: usize,
    /// +1 or −1.
    pub sign: f64,
}

impl Axis {
    /// Parses `x`, `+x`, `-y`, … (case-insensitive).
    pub fn parse(s: &str) -> Result<Axis, String> {
        let t = s.trim().to_ascii_lowercase();
        let (sign, rest) = match t.strip_prefix('-') {
            Some(r) => (-1.0, r),
            None => (1.0, t.strip_prefix('+').unwrap_or(&t)),
        };
        let index = match rest {
            "x" => 0,
            "y" => 1,
            "z" => 2,
            _ => return Err(format!("axis {s:?}: give x, y or z, optionally signed (+x, -y)")),
        };
        Ok(Axis { index, sign })
    }

    /// The unit vector.
    pub fn vector(self) -> [f64; 3] {
        let mut v = [0.0; 3];
        v[self.index] = self.sign;
        v
    }

    /// `+x`, `-y`, …
    pub fn name(self) -> String {
        format!("{}{}", if self.sign > 0.0 { '+' } else { '-' }, ["x", "y", "z"][self.index])
    }
}

/// The rotation from lab coordinates to OpenSim's ground: `p_opensim = R p_lab`.
#[derive(Debug, Clone, PartialEq)]
pub struct OpenSimFrame {
    /// Rows: OpenSim's x (forward), y (up) and z (right) in lab coordinates.
    pub r: [[f64; 3]; 3],
    /// The lab's forward axis.
    pub forward: Axis,
    /// The lab's vertical axis.
    pub up: Axis,
    /// Angle between the detected progression and the forward axis [deg] (0 when given).
    pub off_axis_deg: f64,
    /// How the forward axis was chosen.
    pub source: String,
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

impl OpenSimFrame {
    /// The frame with the given lab vertical and forward axes (which must differ).
    pub fn new(up: Axis, forward: Axis, off_axis_deg: f64, source: String) -> Result<Self, String> {
        if up.index == forward.index {
            return Err(format!(
                "the forward axis {} is the vertical axis {}",
                forward.name(),
                up.name()
            ));
        }
        let x = forward.vector();
        let y = up.vector();
        let z = cross(x, y);
        Ok(OpenSimFrame { r: [x, y, z], forward, up, off_axis_deg, source })
    }

    /// Rotates a point or a vector.
    pub fn apply(&self, p: [f64; 3]) -> [f64; 3] {
        let r = &self.r;
        [
            r[0][0] * p[0] + r[0][1] * p[1] + r[0][2] * p[2],
            r[1][0] * p[0] + r[1][1] * p[1] + r[1][2] * p[2],
            r[2][0] * p[0] + r[2][1] * p[1] + r[2][2] * p[2],
        ]
    }

    /// One line for summaries and provenance, e.g.
    /// `OpenSim ground: x = lab -y (progression, 1.2° off), y = lab +z, z = lab -x`.
    pub fn describe(&self) -> String {
        let lab = |row: [f64; 3]| {
            let i = (0..3).find(|&i| row[i] != 0.0).unwrap_or(0);
            Axis { index: i, sign: row[i] }.name()
        };
        format!(
            "OpenSim ground frame: x = lab {} ({}), y = lab {} (up), z = lab {}",
            lab(self.r[0]),
            self.source,
            lab(self.r[1]),
            lab(self.r[2])
        )
    }

    /// Rotates a trial's markers and force-plate corners in place (the plates' analog
    /// channels are in plate axes and stay as they are).
    pub fn rotate_trial(&self, trial: &mut Trial) {
        for p in trial.markers.xyz.chunks_exact_mut(3) {
            let q = self.apply([p[0], p[1], p[2]]);
            p.copy_from_slice(&q);
        }
        for fp in &mut trial.force_plates {
            for c in &mut fp.corners {
                *c = self.apply(*c);
            }
        }
    }
}

/// The OpenSim frame of `trial`: `up` is the lab vertical; `forward`, if given, the lab forward
/// axis, else the horizontal lab axis nearest to the centroid's progression (see the module
/// docs). Errors (with what to do) when the markers do not move at least 0.2 m horizontally.
pub fn opensim_frame(
    trial: &Trial,
    up: Axis,
    forward: Option<Axis>,
) -> Result<OpenSimFrame, String> {
    if let Some(f) = forward {
        return OpenSimFrame::new(up, f, 0.0, "given".into());
    }
    let m = &trial.markers;
    let nm = m.n_markers();
    let present = |f: usize, k: usize| m.get(f, k).iter().all(|v| v.is_finite());
    let full = |f: usize| (0..nm).filter(|&k| present(f, k)).count();
    // the first and last frames with the most markers, and the markers present in both
    let best = (0..m.n_frames).map(full).max().unwrap_or(0);
    let first = (0..m.n_frames).find(|&f| best > 0 && full(f) * 2 >= best);
    let last = (0..m.n_frames).rev().find(|&f| best > 0 && full(f) * 2 >= best);
    let (Some(a), Some(b)) = (first, last) else {
        return Err("no frame has markers, so the progression direction is unknown (hint: give --forward AXIS, e.g. --forward +x)".into());
    };
    let used: Vec<usize> = (0..nm).filter(|&k| present(a, k) && present(b, k)).collect();
    if used.is_empty() || a == b {
        return Err("no marker is present in two different frames, so the progression direction is unknown (hint: give --forward AXIS)".into());
    }
    let centroid = |f: usize| {
        let mut c = [0.0; 3];
        for &k in &used {
            let p = m.get(f, k);
            for i in 0..3 {
                c[i] += p[i] / used.len() as f64;
            }
        }
        c
    };
    let (ca, cb) = (centroid(a), centroid(b));
    let mut d = [cb[0] - ca[0], cb[1] - ca[1], cb[2] - ca[2]];
    d[up.index] = 0.0;
    let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() * trial.point_units.to_metres();
    if len.is_nan() || len < 0.2 {
        return Err(format!(
            "the markers' centroid moves {len:.3} m horizontally from frame {} to {} (treadmill or standing trial?), so the progression direction is not detected (hint: give --forward AXIS, e.g. --forward +x)",
            trial.first_frame + a,
            trial.first_frame + b
        ));
    }
    let (mut index, mut big) = (usize::MAX, 0.0f64);
    for (i, v) in d.iter().enumerate() {
        if i != up.index && v.abs() > big {
            (index, big) = (i, v.abs());
        }
    }
    let sign = d[index].signum();
    let norm = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    let off = (big / norm).clamp(-1.0, 1.0).acos().to_degrees();
    OpenSimFrame::new(
        up,
        Axis { index, sign },
        off,
        format!(
            "progression of the markers' centroid, frames {}..{}, {len:.2} m, {off:.1}° off the axis",
            trial.first_frame + a,
            trial.first_frame + b
        ),
    )
}

#[cfg(test)]
#[path = "tests/lab_frame_unit.rs"]
mod tests;
