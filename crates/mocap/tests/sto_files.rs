//! Every MOT/STO file in the shared data is read, checked against what SOURCES.md states about
//! it, and written back and re-read without loss.

use exodyn_mocap::sto::{parse_sto, read_sto, write_sto};
use std::path::Path;

/// (path under shared/data, rows, columns with time, first time, last time, inDegrees).
const FILES: &[(&str, usize, usize, f64, f64, bool)] = &[
    ("opensim-gait2354/subject01_walk1_ik.mot", 73, 24, 0.4, 1.6, true),
    ("opensim-gait2354/subject01_walk1_grf.mot", 1501, 19, 0.0, 2.5, true),
    ("opensim-gait2354/OutputReference/subject01_walk1_ik.mot", 73, 24, 0.4, 1.6, true),
    (
        "opensim-gait2354/OutputReference/ResultsInverseDynamics/inverse_dynamics.sto",
        73,
        24,
        0.4,
        1.6,
        false,
    ),
    (
        "opensim-gait2354/OutputReference/subject01_static_output.mot",
        1,
        0,
        f64::NAN,
        f64::NAN,
        false,
    ),
    ("bmclab-opensim-running/Mod&Sim2018/ExpData/grf_run.mot", 246, 19, 0.0, 0.8166667, false),
    (
        "bmclab-opensim-running/Mod&Sim2018/ID/results/inverse_dynamics.sto",
        109,
        40,
        0.0,
        0.72,
        false,
    ),
    ("bmclab-opensim-running/Mod&Sim2018/IK/results/ik_output_run.mot", 122, 40, 0.0, 0.807, true),
    (
        "opensim-gait10dof18musc/OutputReference/ID/Results/subject01_walk_ID.sto",
        151,
        11,
        0.0,
        2.5,
        false,
    ),
    ("opensim-gait10dof18musc/OutputReference/IK/subject01_walk_IK.mot", 151, 11, 0.0, 2.5, true),
];

#[test]
fn every_shared_mot_sto_reads_and_round_trips() {
    for &(rel, rows, cols, t0, t1, deg) in FILES {
        let Some(path) = exodyn_testdata::require(rel) else { return };
        let t = read_sto(&path).unwrap_or_else(|e| panic!("{rel}: {e}"));
        assert_eq!(t.n_rows(), rows, "{rel}");
        if cols > 0 {
            assert_eq!(t.n_columns() + 1, cols, "{rel}");
        }
        if t0.is_finite() {
            assert!((t.time[0] - t0).abs() < 2e-3, "{rel}: t0 {}", t.time[0]);
            assert!((t.time[rows - 1] - t1).abs() < 2e-3, "{rel}: t1 {}", t.time[rows - 1]);
        }
        assert_eq!(t.in_degrees, deg, "{rel}");
        assert!(t.data.iter().all(|v| v.is_finite()), "{rel}: non-finite value");
        let text = write_sto(&t, &[]).unwrap();
        let back = parse_sto(&text, Path::new(rel)).unwrap();
        assert_eq!(back, t, "{rel}: round trip");
    }
}

#[test]
fn known_values_of_the_gait2354_grf_file() {
    let Some(path) = exodyn_testdata::require("opensim-gait2354/subject01_walk1_grf.mot") else {
        return;
    };
    let t = read_sto(&path).unwrap();
    // First data row of the file: 0  101.5119767  745.4661142  -47.44870554 ...
    assert_eq!(t.columns[0], "ground_force_vx");
    assert_eq!(t.get(0, 0), Some(101.5119767));
    assert_eq!(t.get(0, 1), Some(745.4661142));
    assert_eq!(t.column_by_name("ground_force_py").unwrap()[0], -0.0075);
}

#[test]
fn legacy_mot_values_and_name() {
    let Some(path) =
        exodyn_testdata::require("bmclab-opensim-running/Mod&Sim2018/ExpData/grf_run.mot")
    else {
        return;
    };
    let t = read_sto(&path).unwrap();
    assert!(t.name.ends_with("grf_run.mot"), "{}", t.name);
    assert_eq!(t.columns[0], "R_ground_force_vx");
    assert!((t.time[1] - 0.00333333).abs() < 1e-12);
}
