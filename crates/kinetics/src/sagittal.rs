//! Sagittal-plane (2-D) kinematics and inverse dynamics of one leg, the Winter-like model:
//! foot, shank and thigh as rigid segments in the plane spanned by the direction of
//! progression `d` and the vertical `up`; joint centres hip (e.g. by regression), knee and
//! ankle (lateral markers or medial/lateral midpoints), heel and toe markers for the foot;
//! the pelvis line (mid-ASIS minus sacrum) for pelvic tilt. This is the model that reproduces
//! Winter's Appendix A (docs/validation.md) applied to any marker set that names those points.
//!
//! Angles (theory Eqs. S1–S5), with `a(v)` the angle of a plane vector counter-clockwise from
//! `d`: segment angles `θ_thigh = a(knee − hip) + 90°`, `θ_shank = a(ankle − knee) + 90°`
//! (distal end forward positive), `θ_foot = a(toe − heel)`; pelvic tilt (anterior +)
//! `= −a(asis − sacrum)`; hip flexion `= θ_thigh + tilt`, knee flexion `= θ_thigh − θ_shank`,
//! ankle dorsiflexion `= θ_foot − θ_shank` (relative to the heel–toe line: no static offset).
//! Moments are internal, flexion (dorsiflexion) positive: hip `= +M_z` on the thigh, knee
//! `= −M_z` on the shank, ankle `= +M_z` on the foot, with `M_z` about `d × up`. Power
//! `P = M_z (ω_distal − ω_proximal)` is independent of the sign choice.

use nalgebra::{Matrix3, Rotation3, Vector3};

use crate::KineticsError;
use crate::newton_euler::{JointLoad, SegmentState, Wrench, solve_chain};
use crate::segment_kinematics::differentiate;

/// Mass properties of one segment for the planar model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarSegment {
    /// Mass [kg].
    pub mass: f64,
    /// Centre of mass position from the proximal point as a fraction of the proximal–distal
    /// distance (foot: from the ankle towards the toe marker).
    pub com_fraction: f64,
    /// Moment of inertia about the centre of mass, flexion axis [kg·m²].
    pub inertia: f64,
}

/// Marker and joint-centre trajectories of one leg, lab frame [m], one entry per frame.
#[derive(Debug, Clone, Copy)]
pub struct LegPoints<'a> {
    /// Hip joint centre.
    pub hip: &'a [[f64; 3]],
    /// Knee joint centre.
    pub knee: &'a [[f64; 3]],
    /// Ankle joint centre.
    pub ankle: &'a [[f64; 3]],
    /// Heel marker.
    pub heel: &'a [[f64; 3]],
    /// Toe marker.
    pub toe: &'a [[f64; 3]],
    /// Mid-point of the two ASIS markers.
    pub asis: &'a [[f64; 3]],
    /// Sacrum (or mid-PSIS).
    pub sacrum: &'a [[f64; 3]],
}

/// Per-frame results for one leg. Angles [rad], moments [N·m], powers [W], forces [N] (lab,
/// projected on the plane: forward, up); NaN where unknown (gaps; kinetics where the ground
/// reaction is unknown).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SagittalLeg {
    /// Anterior pelvic tilt.
    pub pelvic_tilt: Vec<f64>,
    /// Hip flexion.
    pub hip_flexion: Vec<f64>,
    /// Knee flexion.
    pub knee_flexion: Vec<f64>,
    /// Ankle dorsiflexion.
    pub ankle_dorsiflexion: Vec<f64>,
    /// Internal hip flexion moment.
    pub hip_moment: Vec<f64>,
    /// Internal knee flexion moment.
    pub knee_moment: Vec<f64>,
    /// Internal ankle dorsiflexion moment.
    pub ankle_moment: Vec<f64>,
    /// Hip power.
    pub hip_power: Vec<f64>,
    /// Knee power.
    pub knee_power: Vec<f64>,
    /// Ankle power.
    pub ankle_power: Vec<f64>,
    /// Joint reaction force on the thigh at the hip (forward, up).
    pub hip_force: Vec<[f64; 2]>,
    /// Joint reaction force on the shank at the knee.
    pub knee_force: Vec<[f64; 2]>,
    /// Joint reaction force on the foot at the ankle.
    pub ankle_force: Vec<[f64; 2]>,
}

/// The sagittal plane: unit direction of progression `d` and vertical axis index.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    /// Unit horizontal direction of progression (lab).
    pub direction: [f64; 3],
    /// Index of the vertical lab axis.
    pub vertical: usize,
}

impl Plane {
    /// (forward, up) coordinates of a lab point.
    pub fn project(&self, p: &[f64; 3]) -> [f64; 2] {
        let d = self.direction;
        [p[0] * d[0] + p[1] * d[1] + p[2] * d[2], p[self.vertical]]
    }
}

fn angle(v: [f64; 2]) -> f64 {
    v[1].atan2(v[0])
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

/// Unwraps a series of angles in place (no jumps larger than π between frames).
fn unwrap(x: &mut [f64]) {
    let mut offset = 0.0;
    let mut prev = f64::NAN;
    for v in x.iter_mut() {
        if v.is_nan() {
            continue;
        }
        if prev.is_finite() {
            let d = *v + offset - prev;
            offset -= (d / std::f64::consts::TAU).round() * std::f64::consts::TAU;
        }
        *v += offset;
        prev = *v;
    }
}

/// Kinematics and (where `grf` is known) kinetics of one leg. `segments` = foot, shank, thigh;
/// `grf[f]` the ground reaction on this foot at frame `f` (lab; `None`: unknown, e.g. stance
/// off the plates; a zero wrench in swing), `rate_hz` the frame rate, `gravity` [m/s², lab].
/// The trajectories must be gap-free (filled) where results are wanted; frames with NaN give
/// NaN.
pub fn sagittal_leg(
    points: &LegPoints<'_>,
    plane: &Plane,
    segments: [PlanarSegment; 3],
    grf: &[Option<Wrench>],
    rate_hz: f64,
    gravity: [f64; 3],
) -> Result<SagittalLeg, KineticsError> {
    let n = points.hip.len();
    for (name, len) in [
        ("knee", points.knee.len()),
        ("ankle", points.ankle.len()),
        ("heel", points.heel.len()),
        ("toe", points.toe.len()),
        ("asis", points.asis.len()),
        ("sacrum", points.sacrum.len()),
        ("ground reaction", grf.len()),
    ] {
        if len != n {
            return Err(KineticsError::Mismatch {
                what: format!("{n} hip frames but {len} {name} frames"),
            });
        }
    }
    if n < 4 {
        return Err(KineticsError::TooFewFrames { found: n, needed: 4 });
    }
    let pr = |s: &[[f64; 3]], f: usize| plane.project(&s[f]);
    let deg90 = std::f64::consts::FRAC_PI_2;
    let mut th_thigh: Vec<f64> =
        (0..n).map(|f| angle(sub(pr(points.knee, f), pr(points.hip, f))) + deg90).collect();
    let mut th_shank: Vec<f64> =
        (0..n).map(|f| angle(sub(pr(points.ankle, f), pr(points.knee, f))) + deg90).collect();
    let mut th_foot: Vec<f64> =
        (0..n).map(|f| angle(sub(pr(points.toe, f), pr(points.heel, f)))).collect();
    let mut tilt: Vec<f64> =
        (0..n).map(|f| -angle(sub(pr(points.asis, f), pr(points.sacrum, f)))).collect();
    for x in [&mut th_thigh, &mut th_shank, &mut th_foot, &mut tilt] {
        unwrap(x);
    }
    let mut out = SagittalLeg {
        pelvic_tilt: tilt.clone(),
        hip_flexion: (0..n).map(|f| th_thigh[f] + tilt[f]).collect(),
        knee_flexion: (0..n).map(|f| th_thigh[f] - th_shank[f]).collect(),
        ankle_dorsiflexion: (0..n).map(|f| th_foot[f] - th_shank[f]).collect(),
        ..Default::default()
    };
    // Planar kinematics: (forward, up, 0); rotation about z = d × up of the segment's line.
    let to3 = |p: [f64; 2]| Vector3::new(p[0], p[1], 0.0);
    let z = Vector3::z_axis();
    // (proximal, distal) points of foot, shank, thigh; the foot's line is ankle → toe.
    type Line<'p> = (&'p [[f64; 3]], &'p [[f64; 3]]);
    let lines: [Line<'_>; 3] =
        [(points.ankle, points.toe), (points.knee, points.ankle), (points.hip, points.knee)];
    let mut kin = Vec::with_capacity(3);
    let mut coms = Vec::with_capacity(3);
    for ((p, d), seg) in lines.iter().zip(&segments) {
        let com: Vec<Vector3<f64>> = (0..n)
            .map(|f| to3(pr(p, f)) + seg.com_fraction * (to3(pr(d, f)) - to3(pr(p, f))))
            .collect();
        let rot: Vec<Matrix3<f64>> = (0..n)
            .map(|f| {
                let v = sub(pr(d, f), pr(p, f));
                *Rotation3::from_axis_angle(&z, angle(v)).matrix()
            })
            .collect();
        kin.push(differentiate(&com, &rot, 1.0 / rate_hz)?);
        coms.push(com);
    }
    let pelvis_rot: Vec<Matrix3<f64>> =
        (0..n).map(|f| *Rotation3::from_axis_angle(&z, -tilt[f]).matrix()).collect();
    let pelvis_kin = differentiate(&vec![Vector3::zeros(); n], &pelvis_rot, 1.0 / rate_hz)?;
    let g = {
        let d = plane.direction;
        Vector3::new(
            gravity[0] * d[0] + gravity[1] * d[1] + gravity[2] * d[2],
            gravity[plane.vertical],
            0.0,
        )
    };
    let joints = [points.ankle, points.knee, points.hip];
    let mut loads = [JointLoad::default(); 3];
    let nan2 = [f64::NAN; 2];
    for f in 0..n {
        let known = grf[f].filter(|w| {
            w.force.iter().chain(w.moment.iter()).chain(w.point.iter()).all(|v| v.is_finite())
        });
        let states: [SegmentState; 3] = std::array::from_fn(|s| SegmentState {
            mass: segments[s].mass,
            inertia: Matrix3::identity() * segments[s].inertia,
            com: coms[s][f],
            com_acceleration: kin[s].com_acceleration[f],
            angular_velocity: kin[s].angular_velocity[f],
            angular_acceleration: kin[s].angular_acceleration[f],
            joint: to3(pr(joints[s], f)),
        });
        let finite = states.iter().all(|s| {
            s.com
                .iter()
                .chain(s.com_acceleration.iter())
                .chain(s.angular_acceleration.iter())
                .all(|v| v.is_finite())
        });
        let Some(w) = known.filter(|_| finite) else {
            for v in [
                &mut out.hip_moment,
                &mut out.knee_moment,
                &mut out.ankle_moment,
                &mut out.hip_power,
                &mut out.knee_power,
                &mut out.ankle_power,
            ] {
                v.push(f64::NAN);
            }
            for v in [&mut out.hip_force, &mut out.knee_force, &mut out.ankle_force] {
                v.push(nan2);
            }
            continue;
        };
        // The ground reaction in plane coordinates.
        let d = plane.direction;
        let dot = |v: &Vector3<f64>| v[0] * d[0] + v[1] * d[1] + v[2] * d[2];
        let lateral = {
            // z = d × up: its lab components pick the moment about the plane normal.
            let mut up = [0.0; 3];
            up[plane.vertical] = 1.0;
            Vector3::new(
                d[1] * up[2] - d[2] * up[1],
                d[2] * up[0] - d[0] * up[2],
                d[0] * up[1] - d[1] * up[0],
            )
        };
        let fp = Vector3::new(dot(&w.force), w.force[plane.vertical], 0.0);
        let pp = Vector3::new(dot(&w.point), w.point[plane.vertical], 0.0);
        let mp = Vector3::new(0.0, 0.0, w.moment.dot(&lateral));
        solve_chain(&states, &Wrench { force: fp, moment: mp, point: pp }, &g, &mut loads)?;
        let (ma, mk, mh) = (loads[0].moment.z, loads[1].moment.z, loads[2].moment.z);
        let (wf, ws, wt, wp) = (
            kin[0].angular_velocity[f].z,
            kin[1].angular_velocity[f].z,
            kin[2].angular_velocity[f].z,
            pelvis_kin.angular_velocity[f].z,
        );
        out.ankle_moment.push(ma);
        out.knee_moment.push(-mk);
        out.hip_moment.push(mh);
        out.ankle_power.push(ma * (wf - ws));
        out.knee_power.push(mk * (ws - wt));
        out.hip_power.push(mh * (wt - wp));
        out.ankle_force.push([loads[0].force.x, loads[0].force.y]);
        out.knee_force.push([loads[1].force.x, loads[1].force.y]);
        out.hip_force.push([loads[2].force.x, loads[2].force.y]);
    }
    Ok(out)
}
