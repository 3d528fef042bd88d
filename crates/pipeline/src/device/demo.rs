//! The device part of `exodyn demo`: the seed 000 and 004 analyses on the swing states.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::Context;
use exodyn_device::passive::{SagittalAngles, SagittalJoint, riener_edrich_1999};
use exodyn_device::prosthesis::{KneeActuatorGeometry, plan};
use exodyn_device::uncertainty::uncertainty_bands;
use exodyn_model::SegmentId;

use crate::states::States;

/// Demo part of `exodyn demo`: Eq. 8 correction factors and actuator requirements of the
/// seven-segment swing states at `path` (an `exodyn dyn` states CSV of
/// `sample:seven_segment_swing`), passive moments over its angles, and a seed-004 style knee
/// actuator plan; returns the summary lines.
pub fn device_demo(path: &Path) -> anyhow::Result<String> {
    use exodyn_device::actuator::requirements as req;
    let states = States::read(path)?;
    let model = exodyn_model::samples::seven_segment_swing();
    let (nq, nv, rows) = (model.nq(), model.nv(), states.n_rows());
    let qc = states.columns("q:", model.q_names())?;
    let vc = states.columns("v:", model.dof_names())?;
    let ac = states.columns("a:", model.dof_names())?;
    let tc = states.column("time")?;
    let (mut q, mut v, mut a, mut t) =
        (vec![0.0; rows * nq], vec![0.0; rows * nv], vec![0.0; rows * nv], vec![0.0; rows]);
    for r in 0..rows {
        states.fill(r, &qc, &mut q[r * nq..(r + 1) * nq])?;
        states.fill(r, &vc, &mut v[r * nv..(r + 1) * nv])?;
        states.fill(r, &ac, &mut a[r * nv..(r + 1) * nv])?;
        states.fill(r, &[tc], &mut t[r..r + 1])?;
    }
    let segs: Vec<SegmentId> = (0..model.n_segments()).map(SegmentId).collect();
    let b = uncertainty_bands(&model, &q, &v, &a, &segs)?;
    let mut s =
        String::from("seed 000 Eq. 8, all segments uncertain, correction factors at 30/60/90 %:\n");
    let cf: Vec<Vec<f64>> = [0.3, 0.6, 0.9].iter().map(|&p| b.correction_factors(p)).collect();
    for (k, n) in model.dof_names().iter().enumerate() {
        let _ = writeln!(s, "  {n:<8} {:.3} {:.3} {:.3}", cf[0][k], cf[1][k], cf[2][k]);
    }
    let k = model.dof_names().iter().position(|n| n == "knee_l").context("knee_l")?;
    let knee: Vec<f64> = (0..rows).map(|r| q[r * nq + k]).collect();
    let tau: Vec<f64> = (0..rows).map(|r| b.nominal[r * nv + k]).collect();
    let r = req(&t, &knee, &tau, None, cf[2][k])?;
    let _ = writeln!(
        s,
        "knee_l actuator with the 90 % factor: peak {:.2} N m, rms {:.2} N m, peak speed {:.2} rad/s, net work {:.3} J",
        r.peak_torque.0, r.rms_torque, r.peak_speed.0, r.net_work
    );
    let hip: Vec<f64> = (0..rows).map(|r| q[r * nq + k - 1]).collect();
    let ankle: Vec<f64> = (0..rows).map(|r| q[r * nq + k + 1]).collect();
    let pm = (0..rows).map(|i| {
        riener_edrich_1999(SagittalJoint::Knee).moment(&SagittalAngles {
            hip: hip[i],
            knee: knee[i],
            ankle: ankle[i],
        })
    });
    let pk = pm.fold(0.0f64, |m, x| if x.abs() > m.abs() { x } else { m });
    let _ = writeln!(s, "passive knee moment (Riener & Edrich 1999) peak {pk:.2} N m");
    let g = KneeActuatorGeometry { thigh_point: [-0.04, 0.05], shank_point: [-0.03, -0.06] };
    let p = plan(&g, &t, &knee, &tau, exodyn_device::prosthesis::SEED004_STROKE_M, 1e-3)?;
    let _ = write!(
        s,
        "knee linear actuator D=(-0.04,0.05) E=(-0.03,-0.06) m: stroke {:.4} m of 0.053 m ({}), peak force {:.1} N",
        p.stroke,
        if p.within_stroke() { "fits" } else { "EXCEEDED" },
        p.peak_force.0
    );
    Ok(s)
}
