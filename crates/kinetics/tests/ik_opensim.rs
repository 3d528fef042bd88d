//! OpenSim IK on the Gait2354 example (shared data `opensim-gait2354`): the setup file is read
//! as OpenSim reads it.

use exodyn_kinetics::ik_tasks::{CoordinateValue, IkSetup};

const DATA: &str = "opensim-gait2354";

#[test]
fn gait2354_ik_setup_is_read() {
    let Some(dir) = exodyn_testdata::require(DATA) else { return };
    let s = IkSetup::read(&dir.join("subject01_Setup_IK.xml")).unwrap();
    assert_eq!(s.time_range, Some([0.4, 1.6]));
    assert_eq!(s.accuracy, Some(1e-5));
    assert_eq!(s.marker_file, Some(dir.join("subject01_walk1.trc")));
    assert_eq!(s.applied_markers().count(), 31);
    let heavy: Vec<&str> = s.applied_markers().filter(|m| m.1 == 10.0).map(|m| m.0).collect();
    assert_eq!(
        heavy,
        ["R.ASIS", "L.ASIS", "V.Sacral", "R.Heel", "R.Toe.Tip", "L.Heel", "L.Toe.Tip"]
    );
    let coords: Vec<(&str, f64)> =
        s.applied_coordinates().map(|c| (c.name.as_str(), c.weight)).collect();
    assert_eq!(
        coords,
        [
            ("subtalar_angle_r", 1000.0),
            ("mtp_angle_r", 1000.0),
            ("subtalar_angle_l", 1000.0),
            ("mtp_angle_l", 1000.0)
        ]
    );
    assert!(s.applied_coordinates().all(|c| c.value == CoordinateValue::DefaultValue));
}

use exodyn_kinetics::coordinate_id::coordinate_columns;
use exodyn_kinetics::ik::MarkerIk;
use exodyn_kinetics::osim_ik::{OsimIk, marker_column, opensim_options};
use exodyn_mocap::{Table, read_sto};
use exodyn_model::Model;
use exodyn_model::osim::OsimModel;
use nalgebra::Vector3;

fn load(dir: &std::path::Path) -> (OsimModel, Model, Table) {
    let osim =
        exodyn_model::osim::read(dir.join("OutputReference/subject01_simbody.osim")).unwrap();
    let model = osim.spec.compile().unwrap();
    let mot = read_sto(&dir.join("OutputReference/subject01_walk1_ik.mot")).unwrap();
    (osim, model, mot)
}

/// Row `r` of OpenSim's IK solution as the model's q (degrees → rad as `exodyn id` reads it).
fn q_of_row(osim: &OsimModel, model: &Model, mot: &Table, r: usize) -> Vec<f64> {
    let mut q = model.neutral_q();
    let w = mot.n_columns();
    for c in coordinate_columns(osim, model, mot).unwrap() {
        let j = c.column.expect("every coordinate is in OpenSim's IK file");
        q[c.dof] = mot.data[r * w + j] * c.to_model;
    }
    q
}

#[test]
fn model_markers_at_opensim_ik_frames_equal_opensim_fk() {
    let Some(dir) = exodyn_testdata::require(DATA) else { return };
    let (osim, model, mot) = load(&dir);
    let fixture: serde_json::Value =
        serde_json::from_str(include_str!("data/osim_marker_fk.json")).unwrap();
    let names: Vec<String> = model
        .frames()
        .iter()
        .filter(|f| f.kind == exodyn_model::FrameKind::Marker)
        .map(|f| f.name.clone())
        .collect();
    assert_eq!(names.len(), 39);
    let mut ik = MarkerIk::new(&model, &names, &vec![1.0; names.len()]).unwrap();
    let mut p = vec![Vector3::zeros(); names.len()];
    let mut worst = 0.0f64;
    for frame in fixture["frames"].as_array().unwrap() {
        let row = frame["row"].as_u64().unwrap() as usize;
        let q = q_of_row(&osim, &model, &mot, row);
        // the .mot → q mapping equals OpenSim's own (degrees to radians, coordinate order)
        for (name, v) in frame["q"].as_object().unwrap() {
            let i = model.q_index(name).unwrap();
            assert!((q[i] - v.as_f64().unwrap()).abs() < 1e-15, "{name}");
        }
        ik.marker_positions(&model, &q, &mut p).unwrap();
        let want = frame["markers"].as_object().unwrap();
        assert_eq!(want.len(), names.len());
        for (n, x) in names.iter().zip(&p) {
            let w = &want[n.as_str()];
            for a in 0..3 {
                worst = worst.max((x[a] - w[a].as_f64().unwrap()).abs());
            }
        }
    }
    println!("max |exodyn − OpenSim| marker coordinate: {worst:.2e} m");
    assert!(worst < 1e-9, "{worst:e}");
}

/// Per-coordinate RMS difference bounds against OpenSim's solution, measured 2026-12-12 (see
/// docs/validation.md "OpenSim inverse kinematics"): rotations ≤ 6.3e-4 rad (lumbar_rotation,
/// 0.036°; the others ≤ 2.8e-4), translations ≤ 1.0e-5 m. OpenSim stops at `accuracy` 1e-5, short of
/// the optimum: its cost is above exodyn's by 2.7e-7 to 4.5e-5 relative, and along the weakly
/// observed directions (the trunk, seen by four markers of weight 0.1–1) such a cost excess is
/// a rotation of order √(2 Δc / c'') ≈ 1e-3 rad. Bounds: 1e-3 rad, 5e-5 m.
const RMS_ROT_BOUND: f64 = 1e-3;
const RMS_TRANS_BOUND: f64 = 5e-5;

#[test]
fn ik_with_the_setup_is_at_least_as_good_as_opensims_and_close_to_it() {
    let Some(dir) = exodyn_testdata::require(DATA) else { return };
    let (osim, model, mot) = load(&dir);
    let setup = IkSetup::read(&dir.join("subject01_Setup_IK.xml")).unwrap();
    let (trial, _) = exodyn_mocap::trc::read_trc(&dir.join("subject01_walk1.trc")).unwrap();
    let labels = trial.markers.labels.clone();
    let in_trial = |n: &str| marker_column(&labels, n).is_some();
    let mut p = OsimIk::new(&osim, &model, Some(&setup), &in_trial).unwrap();
    assert_eq!((p.markers.len(), p.untracked.len(), p.coordinate_tasks.len()), (31, 0, 4));
    let [t0, t1] = setup.time_range.unwrap();
    let r = p
        .solve_trial(&osim, &model, &trial, (Some(t0), Some(t1)), None, &opensim_options())
        .unwrap();
    assert_eq!(r.time.len(), mot.n_rows());
    assert!(r.failed.is_empty(), "{:?}", r.failed);
    let nq = model.nq();
    let cols: Vec<usize> = p.markers.iter().map(|m| marker_column(&labels, m).unwrap()).collect();
    let mut targets = vec![Vector3::zeros(); p.markers.len()];
    let (mut sq, mut max_abs) = (vec![0.0; nq], vec![0.0f64; nq]);
    let (mut worst_ratio, mut best_ratio) = (0.0f64, f64::INFINITY);
    for (k, &t) in r.time.iter().enumerate() {
        assert!((mot.time[k] - t).abs() < 1e-7, "frame times: {} vs {t}", mot.time[k]);
        let f = ((t - exodyn_mocap::io::frame_time(&trial, 0)) * trial.rate_hz).round() as usize;
        for (x, &c) in targets.iter_mut().zip(&cols) {
            let v = trial.markers.get(f, c);
            *x = Vector3::new(v[0], v[1], v[2]) * trial.to_metres();
        }
        let q_os = q_of_row(&osim, &model, &mot, k);
        let q_ex = &r.q[k * nq..(k + 1) * nq];
        let c_os = p.ik.cost(&model, &q_os, &targets).unwrap();
        let c_ex = p.ik.cost(&model, q_ex, &targets).unwrap();
        assert!((c_ex - r.cost[k]).abs() <= 1e-12 * c_ex, "reported cost");
        // Slack 1e-9 relative: exodyn stops when its step is below 1e-10, where the cost is
        // within ~1e-15 relative of its minimum; OpenSim's .mot rounding (1e-8°) moves its cost
        // by ~1e-12. Anything above 1e-9 is a worse local solution, not rounding.
        assert!(c_ex <= c_os * (1.0 + 1e-9), "t = {t}: exodyn cost {c_ex} > OpenSim's {c_os}");
        worst_ratio = worst_ratio.max(c_ex / c_os);
        best_ratio = best_ratio.min(c_ex / c_os);
        for i in 0..nq {
            let d = q_ex[i] - q_os[i];
            sq[i] += d * d;
            max_abs[i] = max_abs[i].max(d.abs());
        }
    }
    println!("cost ratio exodyn / OpenSim per frame: {best_ratio:.9} … {worst_ratio:.9}");
    // The stopping rule (`opensim_options`: relative decrease below 1e-10) and the warm start
    // take 440 iterations on the 73 frames (6.03 per frame), 11 at most (docs/performance.md "IK solver
    // speed-ups (session 3)"); more would mean a slower solver or a changed stopping rule.
    let iterations: usize = r.iterations.iter().sum();
    let most = r.iterations.iter().copied().max().unwrap_or(0);
    println!(
        "iterations per frame: mean {:.2}, max {most}",
        iterations as f64 / r.time.len() as f64
    );
    assert!(iterations <= 450 && most <= 11, "{iterations} iterations, at most {most} per frame");
    let n = r.time.len() as f64;
    let mean_rms = r.rms.iter().sum::<f64>() / n;
    let worst_max = r.max.iter().fold(0.0f64, |a, b| a.max(*b));
    println!("marker RMS mean {mean_rms:.5} m, largest marker error {worst_max:.5} m");
    for c in &osim.coordinates {
        let i = model.q_index(&c.name).unwrap();
        let rms = (sq[i] / n).sqrt();
        let rot = c.motion == exodyn_model::osim::MotionType::Rotational;
        let (unit, scale) = if rot { ("deg", 180.0 / std::f64::consts::PI) } else { ("mm", 1e3) };
        println!(
            "{:18} RMS {:.5} {unit}, max {:.5} {unit}",
            c.name,
            rms * scale,
            max_abs[i] * scale
        );
        let bound = if rot { RMS_ROT_BOUND } else { RMS_TRANS_BOUND };
        assert!(rms <= bound, "{}: RMS difference {rms:e} above {bound:e}", c.name);
    }
}

/// exodyn's IK, then exodyn's ID, against OpenSim's IK then ID (`inverse_dynamics.sto`):
/// RMSE of the hip, knee and ankle moments [N m/kg] for both derivative modes (loads unfiltered,
/// as the example's setup). Measured 2026-12-12 (docs/validation.md "OpenSim inverse
/// kinematics"): `--opensim-compat` largest RMSE 0.00035 N m/kg (max |diff| 0.057 N m), all
/// from the IK difference (with OpenSim's own IK the same pipeline is within 0.01 N m), bound
/// 0.001 N m/kg; default derivatives 0.0274 N m/kg (hip adduction, the derivative method: the
/// same as with OpenSim's IK), bound 0.03 N m/kg (issue 5's target for the default mode).
#[test]
fn ik_then_id_reproduces_opensims_inverse_dynamics() {
    use exodyn_kinetics::coordinate_id::{
        CoordinateIdSettings, DerivativeMode, LoadData, coordinate_inverse_dynamics,
    };
    use exodyn_kinetics::external_loads::ExternalLoadsSpec;
    let Some(dir) = exodyn_testdata::require(DATA) else { return };
    let (osim, model, _) = load(&dir);
    let setup = IkSetup::read(&dir.join("subject01_Setup_IK.xml")).unwrap();
    let (trial, _) = exodyn_mocap::trc::read_trc(&dir.join("subject01_walk1.trc")).unwrap();
    let labels = trial.markers.labels.clone();
    let mut p =
        OsimIk::new(&osim, &model, Some(&setup), &|n| marker_column(&labels, n).is_some()).unwrap();
    let r = p
        .solve_trial(&osim, &model, &trial, (Some(0.4), Some(1.6)), None, &opensim_options())
        .unwrap();
    // the coordinates table as `exodyn ik` writes it (degrees for rotational coordinates)
    let names: Vec<String> = osim.coordinates.iter().map(|c| c.name.clone()).collect();
    let mut coords = Table::new("Coordinates", names, true);
    let nq = model.nq();
    for (k, &t) in r.time.iter().enumerate() {
        let row: Vec<f64> = osim
            .coordinates
            .iter()
            .map(|c| {
                let v = r.q[k * nq + model.q_index(&c.name).unwrap()];
                if c.motion == exodyn_model::osim::MotionType::Rotational {
                    v.to_degrees()
                } else {
                    v
                }
            })
            .collect();
        coords.push_row(t, &row).unwrap();
    }
    let loads = ExternalLoadsSpec::read(&dir.join("subject01_walk1_grf.xml")).unwrap();
    let grf = read_sto(loads.datafile.as_ref().unwrap()).unwrap();
    let bound = loads.bind(&grf).unwrap();
    let reference =
        read_sto(&dir.join("OutputReference/ResultsInverseDynamics/inverse_dynamics.sto")).unwrap();
    let mass = model.total_mass();
    let compat = CoordinateIdSettings {
        lowpass_hz: Some(6.0),
        start: Some(0.4),
        end: Some(1.6),
        mode: DerivativeMode::OpenSimCompat,
        loads_lowpass_hz: None,
    };
    let default = CoordinateIdSettings {
        mode: DerivativeMode::Exodyn,
        loads_lowpass_hz: Some(f64::INFINITY),
        ..compat.clone()
    };
    for (mode, settings, bound_nmkg) in
        [("opensim-compat", &compat, COMPAT_BOUND_NMKG), ("default", &default, DEFAULT_BOUND_NMKG)]
    {
        let d = coordinate_inverse_dynamics(
            &osim,
            &model,
            &coords,
            Some(LoadData { forces: &bound, table: &grf }),
            settings,
        )
        .unwrap();
        assert_eq!(d.time.len(), reference.n_rows());
        let mut worst = 0.0f64;
        for side in ["r", "l"] {
            for joint in
                ["hip_flexion", "hip_adduction", "hip_rotation", "knee_angle", "ankle_angle"]
            {
                let l = format!("{joint}_{side}_moment");
                let ours = d.column(&l).unwrap();
                let theirs = reference.column_by_name(&l).unwrap();
                let rmse = (ours.iter().zip(&theirs).map(|(a, b)| (a - b).powi(2)).sum::<f64>()
                    / ours.len() as f64)
                    .sqrt()
                    / mass;
                let max = ours.iter().zip(&theirs).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
                println!("{mode} {l}: RMSE {rmse:.5} N m/kg, max {max:.4} N m");
                worst = worst.max(rmse);
            }
        }
        println!("{mode}: largest RMSE {worst:.5} N m/kg");
        assert!(worst <= bound_nmkg, "{mode}: RMSE {worst} N m/kg above {bound_nmkg}");
    }
}
const COMPAT_BOUND_NMKG: f64 = 0.001;
const DEFAULT_BOUND_NMKG: f64 = 0.03;

/// A `from_file` coordinate task reads its reference from a coordinates file at each frame
/// (degrees converted): with OpenSim's IK result as the file and a heavy weight on the right
/// knee, exodyn's knee follows OpenSim's to within what the weight leaves to the markers.
#[test]
fn from_file_coordinate_task_follows_the_file() {
    let Some(dir) = exodyn_testdata::require(DATA) else { return };
    let (osim, model, mot) = load(&dir);
    let mut setup = IkSetup::read(&dir.join("subject01_Setup_IK.xml")).unwrap();
    setup.coordinates.push(exodyn_kinetics::ik_tasks::IkCoordinateTask {
        name: "knee_angle_r".into(),
        apply: true,
        weight: 1e4,
        value: CoordinateValue::FromFile,
        line: 0,
    });
    let (trial, _) = exodyn_mocap::trc::read_trc(&dir.join("subject01_walk1.trc")).unwrap();
    let labels = trial.markers.labels.clone();
    let mut p =
        OsimIk::new(&osim, &model, Some(&setup), &|n| marker_column(&labels, n).is_some()).unwrap();
    assert_eq!(p.from_file.len(), 1);
    let range = (Some(0.4), Some(1.6));
    // without the file: an error naming what is missing
    let e = p.solve_trial(&osim, &model, &trial, range, None, &opensim_options()).unwrap_err();
    assert!(e.to_string().contains("from_file"), "{e}");
    // the file shifted by +5° in the knee column: the solution follows the shifted reference
    let mut shifted = mot.clone();
    let j = shifted.columns.iter().position(|c| c == "knee_angle_r").unwrap();
    let w = shifted.n_columns();
    for r in 0..shifted.n_rows() {
        shifted.data[r * w + j] += 5.0;
    }
    let r =
        p.solve_trial(&osim, &model, &trial, range, Some(&shifted), &opensim_options()).unwrap();
    let i = model.q_index("knee_angle_r").unwrap();
    let nq = model.nq();
    let mut worst = 0.0f64;
    for k in 0..r.time.len() {
        let want = q_of_row(&osim, &model, &mot, k)[i] + 5f64.to_radians();
        worst = worst.max((r.q[k * nq + i] - want).abs());
    }
    // weight 1e4 rad⁻² against the markers' pull (5° away from their optimum): measured
    // 0.0003°; bound 0.01° (a unit or interpolation error would be degrees or radians off)
    println!("knee vs from-file reference: max {:.4}°", worst.to_degrees());
    assert!(worst < 0.01f64.to_radians(), "{worst}");
}
