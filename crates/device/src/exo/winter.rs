//! Winter (2009) Appendix A's stride as a study input: the folder of its tables as CSV
//! (`A2.Filtered_Marker_Kinematics.csv`, `A3.Linear_AngularKinematics.csv`,
//! `A4.RelJointAngularKinematics.csv`, `A5.ReactionForces_Moments.csv`).
//!
//! Mapping (Winter's subject walks toward +x, angles counter-clockwise positive): the hip is
//! the greater trochanter marker (A.2), `pelvis_tilt = θ_HAT − 90°` (A.3, the HAT's absolute
//! angle), `hip_flexion = θ_hip`, `knee_angle = −θ_knee` (Winter's knee flexion is positive),
//! `ankle_angle = θ_ankle` (A.4). Winter measured the right leg only: the left leg is the right
//! leg half a stride away (a symmetric gait): its thigh's absolute angle, knee and ankle angles
//! are the right ones at `t' = t ∓ T/2`, so its hip angle is `θ_hip(t') + θ_HAT(t') − θ_HAT(t)`
//! (Winter's HAT line runs from the greater trochanter, a femur marker, and swings ±9° over the
//! stride); its ground reaction is the right one at `t'`, the centre of pressure moved by the
//! hip's displacement `x_hip(t) − x_hip(t')` so that it keeps its place under the foot (after the stride's
//! second heel contact, where A.5 has no reactions, the right foot's are those one stride earlier,
//! one stride length ahead). Events: heel
//! contact right at frame 28, toe-off right at frame 70 (the table's HCR/TOR), the left ones
//! half a stride away. Winter's moments (A.5: on the foot at the ankle, on the leg at the knee,
//! on the thigh at the hip, counter-clockwise) are the generalised forces of those coordinates
//! and are returned as the reference.

use super::phases::{GaitEvent, Side};
use super::states::REQUIRED_COLUMNS;
use super::torques::GroundReactions;
use crate::DeviceError;
use exodyn_mocap::Table;
use std::path::Path;

/// Winter's stride as a coordinates table (degrees), ground reactions, events and his moments.
pub struct WinterStride {
    /// Coordinates (degrees; pelvis in m).
    pub table: Table,
    /// Ground reactions (right measured, left shifted).
    pub grf: GroundReactions,
    /// Events.
    pub events: Vec<GaitEvent>,
    /// Thigh (greater trochanter–knee) and shank (knee–ankle) lengths [m], mean over the
    /// frames of A.2's markers.
    pub lengths: [f64; 2],
    /// Winter's moments (A.5) per frame in the study's joint order (right hip, knee, ankle, then
    /// the left ones: the right ones half a stride later) [N m].
    pub moments: Vec<[f64; 6]>,
}

/// True when `dir` holds Winter's Appendix A tables.
pub fn is_winter_dir(dir: &Path) -> bool {
    dir.join("A4.RelJointAngularKinematics.csv").is_file()
}

fn rows(dir: &Path, name: &str, skip: usize) -> Result<Vec<Vec<f64>>, DeviceError> {
    let p = dir.join(name);
    let text = std::fs::read_to_string(&p).map_err(|e| DeviceError::InvalidInput {
        what: format!("{}: {e}", p.display()),
        hint: "Winter's Appendix A as CSV".into(),
    })?;
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate().skip(skip) {
        let f: Vec<f64> =
            line.split(',').map(|x| x.trim().parse::<f64>().unwrap_or(f64::NAN)).collect();
        if f.len() < 3 || !f[1].is_finite() {
            continue;
        }
        let _ = i;
        out.push(f);
    }
    if out.len() < 10 {
        return Err(DeviceError::InvalidInput {
            what: format!("{}: fewer than 10 data rows", p.display()),
            hint: "Winter's Appendix A table as CSV".into(),
        });
    }
    Ok(out)
}

fn lerp(t: &[f64], x: &[f64], at: f64) -> f64 {
    let n = t.len();
    let i = t.partition_point(|&v| v <= at).clamp(1, n - 1);
    let w = (at - t[i - 1]) / (t[i] - t[i - 1]);
    x[i - 1] + w * (x[i] - x[i - 1])
}

/// Reads the folder (see the module docs).
pub fn winter_stride(dir: &Path) -> Result<WinterStride, DeviceError> {
    let a2 = rows(dir, "A2.Filtered_Marker_Kinematics.csv", 4)?;
    let a3 = rows(dir, "A3.Linear_AngularKinematics.csv", 4)?;
    let a4 = rows(dir, "A4.RelJointAngularKinematics.csv", 4)?;
    let a5 = rows(dir, "A5.ReactionForces_Moments.csv", 5)?;
    let n = a4.len().min(a2.len()).min(a3.len()).min(a5.len());
    let col = |r: &Vec<Vec<f64>>, c: usize| -> Vec<f64> {
        r[..n].iter().map(|x| x.get(c).copied().unwrap_or(f64::NAN)).collect()
    };
    let t = col(&a4, 2);
    let (hx, hy) = (col(&a2, 10), col(&a2, 13));
    let hat = col(&a3, 33);
    let (kx, ky, ax, ay) = (col(&a2, 17), col(&a2, 20), col(&a2, 31), col(&a2, 34));
    let mean_dist = |x0: &[f64], y0: &[f64], x1: &[f64], y1: &[f64]| {
        (0..n).map(|i| ((x0[i] - x1[i]).powi(2) + (y0[i] - y1[i]).powi(2)).sqrt()).sum::<f64>()
            / n as f64
    };
    let lengths = [mean_dist(&hx, &hy, &kx, &ky), mean_dist(&kx, &ky, &ax, &ay)];
    let (ank, kne, hip) = (col(&a4, 3), col(&a4, 6), col(&a4, 9));
    let (rx, ry, cop) = (col(&a5, 3), col(&a5, 4), col(&a5, 7));
    let (m_ank, m_kne, m_hip) = (col(&a5, 8), col(&a5, 15), col(&a5, 23));
    for (name, c) in [
        ("A2 hip x", &hx),
        ("A3 HAT theta", &hat),
        ("A4 hip theta", &hip),
        ("A5 hip moment", &m_hip),
    ] {
        if c.iter().any(|v| !v.is_finite()) {
            return Err(DeviceError::InvalidInput {
                what: format!("{}: column {name} is not numeric throughout", dir.display()),
                hint: "Winter's Appendix A tables as CSV (csv/ of the shared data)".into(),
            });
        }
    }
    // stride: heel contact right at frame 28 (row 27) to frame 97 (row 96)
    let (hs0, to0, hs1) = (t[27], t[69], t[96]);
    let period = hs1 - hs0;
    let stride_len = lerp(&t, &hx, hs1) - lerp(&t, &hx, hs0);
    let half = 0.5 * period;
    // the right leg's value half a stride earlier (or later when before the data)
    let shifted = |x: &[f64], at: f64| -> f64 {
        let s = if at - half >= t[0] { at - half } else { at + half };
        lerp(&t, x, s)
    };
    let mut table = Table::new(
        "Winter (2009) Appendix A stride",
        REQUIRED_COLUMNS.iter().map(|s| s.to_string()).collect(),
        true,
    );
    let mut samples = Vec::with_capacity(n);
    let mut moments = Vec::with_capacity(n);
    for i in 0..n {
        let row = [
            hx[i],
            hy[i],
            hat[i] - 90.0,
            hip[i],
            -kne[i],
            ank[i],
            // the left thigh's absolute angle is the right one's half a stride away; the HAT
            // (greater trochanter to rib cage, A.3) is the current one, so the relative hip
            // angle is θ_thigh(t') − θ_HAT(t) = θ_hip(t') + θ_HAT(t') − θ_HAT(t)
            shifted(&hip, t[i]) + shifted(&hat, t[i]) - hat[i],
            -shifted(&kne, t[i]),
            shifted(&ank, t[i]),
        ];
        table.push_row(t[i], &row).map_err(|e| DeviceError::InvalidInput {
            what: format!("{}: {e}", dir.display()),
            hint: String::new(),
        })?;
        // A.5 has no reactions after the stride's second heel contact: one stride earlier there
        let right = if t[i] > hs1 {
            let (ts, y) = (t[i] - period, lerp(&t, &ry, t[i] - period));
            [
                lerp(&t, &rx, ts),
                y,
                if y > 0.0 { lerp(&t, &cop, ts) + stride_len } else { 0.0 },
                0.0,
                0.0,
            ]
        } else {
            [rx[i], ry[i], if ry[i] > 0.0 { cop[i] } else { 0.0 }, 0.0, 0.0]
        };
        // the left foot is the right one moved by the hip's displacement over the shift (its
        // centre of pressure likewise, so that it keeps its place under the foot)
        let dx = hx[i] - shifted(&hx, t[i]);
        let ly = shifted(&ry, t[i]);
        let left = [
            shifted(&rx, t[i]),
            ly,
            if ly > 0.0 { shifted(&cop, t[i]) + dx } else { 0.0 },
            0.0,
            0.0,
        ];
        samples.push([right, left]);
        moments.push([
            m_hip[i],
            m_kne[i],
            m_ank[i],
            shifted(&m_hip, t[i]),
            shifted(&m_kne, t[i]),
            shifted(&m_ank, t[i]),
        ]);
    }
    let mut events = Vec::new();
    for (time, side, hs) in
        [(hs0, Side::Right, true), (to0, Side::Right, false), (hs1, Side::Right, true)]
    {
        events.push(GaitEvent { time, side, heel_strike: hs });
        for s in [-half, half] {
            let tt = time + s;
            if tt >= t[0]
                && tt <= t[n - 1]
                && !events.iter().any(|e| e.side == Side::Left && (e.time - tt).abs() < 1e-6)
            {
                events.push(GaitEvent { time: tt, side: Side::Left, heel_strike: hs });
            }
        }
    }
    Ok(WinterStride {
        table,
        grf: GroundReactions { times: t.clone(), samples },
        events,
        lengths,
        moments,
    })
}
