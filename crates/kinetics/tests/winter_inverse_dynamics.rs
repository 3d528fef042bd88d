//! Winter (2009) Appendix A normal-gait stride: the ankle, knee and hip sagittal moments of
//! Table A.5 reproduced from Winter's own segment kinematics (Table A.3: centre-of-mass
//! accelerations, angular velocities and accelerations), joint positions (Table A.2 filtered
//! markers), ground reaction and centre of pressure (Table A.5), with Winter's segment
//! parameters (Dempster via Winter Table 4.1, exodyn's anthropometry module) and segment
//! lengths measured on the raw markers (Table A.1). Subject mass 56.7 kg.
//!
//! Target: RMSE ≤ 0.05 N·m/kg for each joint over the whole table (106 frames) and over the
//! right stride (HCR frame 28 to HCR frame 97).

use exodyn_kinetics::newton_euler::{JointLoad, SegmentState, Wrench, solve_chain};
use exodyn_model::anthropometry::{BspTable, Subject};
use nalgebra::{Matrix3, Vector3};

/// Numeric rows of a Winter CSV (header rows skipped: the frame column must be a number).
fn rows(path: &std::path::Path, frame_col: usize) -> Vec<Vec<f64>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter_map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            c.get(frame_col)?.trim().parse::<f64>().ok()?;
            Some(c.iter().map(|v| v.trim().parse::<f64>().unwrap_or(f64::NAN)).collect())
        })
        .collect()
}

const MASS: f64 = 56.7;

#[test]
fn winter_sagittal_moments_reproduced() {
    let Some(dir) = exodyn_testdata::require("winter/csv") else { return };
    let a1 = rows(&dir.join("A1.Raw_Coordinate.csv"), 0);
    let a2 = rows(&dir.join("A2.Filtered_Marker_Kinematics.csv"), 1);
    let a3 = rows(&dir.join("A3.Linear_AngularKinematics.csv"), 1);
    let a5 = rows(&dir.join("A5.ReactionForces_Moments.csv"), 1);
    assert!(a1.len() == 106 && a2.len() == 106 && a3.len() == 106 && a5.len() == 106);

    // Segment lengths [m], mean over frames of the raw coordinates [cm].
    let len = |p: usize, d: usize| {
        a1.iter()
            .map(|r| ((r[p] - r[d]).powi(2) + (r[p + 1] - r[d + 1]).powi(2)).sqrt())
            .sum::<f64>()
            / a1.len() as f64
            / 100.0
    };
    // A1 columns: frame, time, rib 2, hip 4, knee 6, fibula 8, ankle 10, heel 12, metatarsal 14, toe 16.
    let subject = Subject::new(MASS, 1.0)
        .unwrap()
        .with_length("Foot", len(10, 14))
        .unwrap()
        .with_length("Leg", len(6, 10))
        .unwrap()
        .with_length("Thigh", len(4, 6))
        .unwrap();
    let bsp = |name: &str| subject.scale(BspTable::DempsterWinter, name).unwrap();
    let (foot, leg, thigh) = (bsp("Foot"), bsp("Leg"), bsp("Thigh"));

    // A2 marker x, y [m]: marker i at columns 3 + 7 i (x) and 6 + 7 i (y); 1 hip, 2 knee, 4 ankle.
    let marker = |r: &Vec<f64>, i: usize| Vector3::new(r[3 + 7 * i], r[6 + 7 * i], 0.0);
    let g = Vector3::new(0.0, -9.8, 0.0); // Winter uses 9.8 m/s²
    let mut out = [JointLoad::default(); 3];
    let mut err = [Vec::new(), Vec::new(), Vec::new()];
    let mut frames = Vec::new();
    for f in 0..106 {
        let (r2, r3, r5) = (&a2[f], &a3[f], &a5[f]);
        // A3 segment s at columns 3 + 10 s: θ, ω, α, x, vx, ax, y, vy, ay.
        let state = |s: usize, mass: f64, i_zz: f64, joint: Vector3<f64>| {
            let b = 3 + 10 * s;
            SegmentState {
                mass,
                inertia: Matrix3::from_diagonal(&Vector3::new(i_zz, i_zz, i_zz)),
                com: Vector3::new(r3[b + 3], r3[b + 6], 0.0),
                com_acceleration: Vector3::new(r3[b + 5], r3[b + 8], 0.0),
                angular_velocity: Vector3::new(0.0, 0.0, r3[b + 1]),
                angular_acceleration: Vector3::new(0.0, 0.0, r3[b + 2]),
                joint,
            }
        };
        let iz = |s: &exodyn_model::anthropometry::SegmentInertia| s.inertia_com[0].unwrap();
        let chain = [
            state(0, foot.mass, iz(&foot), marker(r2, 4)),
            state(1, leg.mass, iz(&leg), marker(r2, 2)),
            state(2, thigh.mass, iz(&thigh), marker(r2, 1)),
        ];
        // A5: ground RX 3, RY 4, COP x 7 (on the floor, y = 0).
        let grf = Wrench {
            force: Vector3::new(r5[3], r5[4], 0.0),
            moment: Vector3::zeros(),
            point: Vector3::new(r5[7], 0.0, 0.0),
        };
        solve_chain(&chain, &grf, &g, &mut out).unwrap();
        // Published: ankle moment on the foot 8, knee moment on the leg 15, hip moment on the thigh 23.
        for (j, col) in [8usize, 15, 23].iter().enumerate() {
            err[j].push(out[j].moment.z - r5[*col]);
        }
        frames.push(r5[1] as usize);
    }
    let rmse = |e: &[f64]| (e.iter().map(|v| v * v).sum::<f64>() / e.len() as f64).sqrt() / MASS;
    for (j, name) in ["ankle", "knee", "hip"].iter().enumerate() {
        let all = rmse(&err[j]);
        let stride: Vec<f64> = frames
            .iter()
            .zip(&err[j])
            .filter(|(f, _)| (28..=97).contains(*f))
            .map(|(_, e)| *e)
            .collect();
        let s = rmse(&stride);
        let max = err[j].iter().fold(0.0f64, |m, e| m.max(e.abs()));
        eprintln!(
            "Winter {name}: RMSE {all:.4} N m/kg (stride 28-97: {s:.4}), max |error| {max:.2} N m"
        );
        assert!(all <= 0.05 && s <= 0.05, "{name}: {all} {s}");
    }
}

/// The same moments from Winter's RAW coordinates (Table A.1) processed by exodyn alone:
/// 4th-order zero-lag Butterworth at 6 Hz (exodyn-signal), joint and centre-of-mass positions
/// from the filtered markers, compact central differences (segment_kinematics), the same
/// recursion. Winter's own processing differs in detail (his filter implementation and end
/// padding, finite differences over ±1 frame, rounding of the printed tables), so agreement is
/// looser than above; the target is the same 0.05 N·m/kg, over the right stride.
#[test]
fn winter_moments_from_raw_markers() {
    use exodyn_kinetics::segment_kinematics::differentiate;
    use exodyn_signal::ZeroLag;
    let Some(dir) = exodyn_testdata::require("winter/csv") else { return };
    let a1 = rows(&dir.join("A1.Raw_Coordinate.csv"), 0);
    let a5 = rows(&dir.join("A5.ReactionForces_Moments.csv"), 1);
    let n = a1.len();
    let rate = (n - 1) as f64 / (a1[n - 1][1] - a1[0][1]);
    let dt = 1.0 / rate;
    let mut filter = ZeroLag::lowpass(4, 6.0, rate).unwrap();
    // Filtered marker trajectories [m], columns 2..18 of A1.
    let mut cols: Vec<Vec<f64>> =
        (2..18).map(|c| a1.iter().map(|r| r[c] / 100.0).collect()).collect();
    for c in cols.iter_mut() {
        filter.filter_in_place(c).unwrap();
    }
    let marker = |f: usize, col: usize| Vector3::new(cols[col - 2][f], cols[col - 1][f], 0.0);
    // hip 4, knee 6, ankle 10, metatarsal 14
    let len = |p: usize, d: usize| {
        (0..n).map(|f| (marker(f, p) - marker(f, d)).norm()).sum::<f64>() / n as f64
    };
    let subject = Subject::new(MASS, 1.0)
        .unwrap()
        .with_length("Foot", len(10, 14))
        .unwrap()
        .with_length("Leg", len(6, 10))
        .unwrap()
        .with_length("Thigh", len(4, 6))
        .unwrap();
    let chain = [("Foot", 10usize, 14usize), ("Leg", 6, 10), ("Thigh", 4, 6)];
    let mut per_segment = Vec::new();
    for (name, p, d) in chain {
        let b = subject.scale(BspTable::DempsterWinter, name).unwrap();
        let frac = b.com_from_proximal / b.length;
        let com: Vec<_> =
            (0..n).map(|f| marker(f, p) + frac * (marker(f, d) - marker(f, p))).collect();
        let rot: Vec<_> = (0..n)
            .map(|f| {
                let v = marker(f, d) - marker(f, p);
                *nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), v.y.atan2(v.x)).matrix()
            })
            .collect();
        let k = differentiate(&com, &rot, dt).unwrap();
        per_segment.push((b, com, k, p));
    }
    let g = Vector3::new(0.0, -9.8, 0.0);
    let mut out = [JointLoad::default(); 3];
    let mut err = [Vec::new(), Vec::new(), Vec::new()];
    for f in 0..n {
        let frame = a5[f][1] as usize;
        if !(28..=97).contains(&frame) {
            continue;
        }
        let states: Vec<SegmentState> = per_segment
            .iter()
            .map(|(b, com, k, p)| SegmentState {
                mass: b.mass,
                inertia: Matrix3::identity() * b.inertia_com[0].unwrap(),
                com: com[f],
                com_acceleration: k.com_acceleration[f],
                angular_velocity: k.angular_velocity[f],
                angular_acceleration: k.angular_acceleration[f],
                joint: marker(f, *p),
            })
            .collect();
        let grf = Wrench {
            force: Vector3::new(a5[f][3], a5[f][4], 0.0),
            moment: Vector3::zeros(),
            point: Vector3::new(a5[f][7], 0.0, 0.0),
        };
        solve_chain(&states, &grf, &g, &mut out).unwrap();
        for (j, col) in [8usize, 15, 23].iter().enumerate() {
            err[j].push(out[j].moment.z - a5[f][*col]);
        }
    }
    for (j, name) in ["ankle", "knee", "hip"].iter().enumerate() {
        let e = &err[j];
        let rmse = (e.iter().map(|v| v * v).sum::<f64>() / e.len() as f64).sqrt() / MASS;
        eprintln!("Winter raw {name}: RMSE {rmse:.4} N m/kg over the stride (frames 28-97)");
        assert!(rmse <= 0.05, "{name}: {rmse}");
    }
}

/// The sagittal leg model (`sagittal::sagittal_leg`, used by `exodyn analyze`) on Winter's raw
/// markers: same moments as above, with exodyn's sign conventions (internal moments, flexion /
/// dorsiflexion positive: hip = Winter's moment on the thigh, knee = −Winter's moment on the leg,
/// ankle = Winter's moment on the foot).
#[test]
#[allow(clippy::needless_range_loop)] // f indexes the results and the table
fn sagittal_leg_model_on_winter_raw_markers() {
    use exodyn_kinetics::sagittal::{LegPoints, PlanarSegment, Plane, sagittal_leg};
    use exodyn_signal::ZeroLag;
    let Some(dir) = exodyn_testdata::require("winter/csv") else { return };
    let a1 = rows(&dir.join("A1.Raw_Coordinate.csv"), 0);
    let a5 = rows(&dir.join("A5.ReactionForces_Moments.csv"), 1);
    let n = a1.len();
    let rate = (n - 1) as f64 / (a1[n - 1][1] - a1[0][1]);
    let mut filter = ZeroLag::lowpass(4, 6.0, rate).unwrap();
    let mut traj = |col: usize| -> Vec<[f64; 3]> {
        let mut x: Vec<f64> = a1.iter().map(|r| r[col] / 100.0).collect();
        let mut y: Vec<f64> = a1.iter().map(|r| r[col + 1] / 100.0).collect();
        filter.filter_in_place(&mut x).unwrap();
        filter.filter_in_place(&mut y).unwrap();
        (0..n).map(|f| [x[f], y[f], 0.0]).collect()
    };
    // rib 2, hip 4, knee 6, ankle 10, heel 12, metatarsal 14 (the foot line of Winter's model).
    let (rib, hip, knee, ankle, heel, met) =
        (traj(2), traj(4), traj(6), traj(10), traj(12), traj(14));
    let mean_len = |a: &[[f64; 3]], b: &[[f64; 3]]| {
        a.iter()
            .zip(b)
            .map(|(p, q)| ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt())
            .sum::<f64>()
            / n as f64
    };
    let subject = Subject::new(MASS, 1.0)
        .unwrap()
        .with_length("Foot", mean_len(&ankle, &met))
        .unwrap()
        .with_length("Leg", mean_len(&knee, &ankle))
        .unwrap()
        .with_length("Thigh", mean_len(&hip, &knee))
        .unwrap();
    let seg = |name: &str| {
        let b = subject.scale(BspTable::DempsterWinter, name).unwrap();
        PlanarSegment {
            mass: b.mass,
            com_fraction: b.com_from_proximal / b.length,
            inertia: b.inertia_com[0].unwrap(),
        }
    };
    let grf: Vec<_> = a5
        .iter()
        .map(|r| {
            Some(Wrench {
                force: Vector3::new(r[3], r[4], 0.0),
                moment: Vector3::zeros(),
                point: Vector3::new(r[7], 0.0, 0.0),
            })
        })
        .collect();
    // Winter has no pelvic markers: the rib cage and hip stand in (they only enter the pelvic
    // tilt, hip flexion and hip power, not the moments).
    let pts = LegPoints {
        hip: &hip,
        knee: &knee,
        ankle: &ankle,
        heel: &heel,
        toe: &met,
        asis: &hip,
        sacrum: &rib,
    };
    let plane = Plane { direction: [1.0, 0.0, 0.0], vertical: 1 };
    let r = sagittal_leg(
        &pts,
        &plane,
        [seg("Foot"), seg("Leg"), seg("Thigh")],
        &grf,
        rate,
        [0.0, -9.8, 0.0],
    )
    .unwrap();
    let mut se = [0.0f64; 3];
    let mut count = 0;
    for f in 0..n {
        if !(28..=97).contains(&(a5[f][1] as usize)) {
            continue;
        }
        se[0] += (r.ankle_moment[f] - a5[f][8]).powi(2);
        se[1] += (r.knee_moment[f] + a5[f][15]).powi(2);
        se[2] += (r.hip_moment[f] - a5[f][23]).powi(2);
        count += 1;
    }
    for (j, name) in ["ankle", "knee", "hip"].iter().enumerate() {
        let rmse = (se[j] / count as f64).sqrt() / MASS;
        eprintln!("Winter sagittal model {name}: RMSE {rmse:.4} N m/kg");
        assert!(rmse <= 0.05, "{name}: {rmse}");
    }
}
