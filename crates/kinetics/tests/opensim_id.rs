//! exodyn's generalized-coordinate inverse dynamics against OpenSim 4.6 (fixtures made by
//! `tests/data/make_opensim_id_reference.py`) and against the ID results shipped with the
//! OpenSim example pipelines in the shared data.

use exodyn_dynamics::{Workspace, rnea};
use exodyn_kinetics::coordinate_id::{
    CoordinateIdResult, CoordinateIdSettings, DerivativeMode, LoadData, coordinate_inverse_dynamics,
};
use exodyn_kinetics::external_loads::ExternalLoadsSpec;
use exodyn_mocap::read_sto;
use exodyn_model::osim;
use std::path::Path;

fn fixture() -> serde_json::Value {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/opensim_id_reference.json"
    ))
    .unwrap();
    serde_json::from_str(&text).unwrap()
}

#[test]
fn dynamics_match_opensim_inverse_dynamics_solver() {
    let fx = fixture();
    for key in ["gait2354", "gait10dof18musc"] {
        let s = &fx["solver"][key];
        let Some(path) = exodyn_testdata::require(s["model"].as_str().unwrap()) else { return };
        let m = osim::read(&path).unwrap();
        let model = m.spec.compile().unwrap();
        let mut ws = Workspace::new(&model);
        let mut worst = 0.0f64;
        for case in s["cases"].as_array().unwrap() {
            let mut q = model.neutral_q();
            let mut v = vec![0.0; model.nv()];
            let mut a = vec![0.0; model.nv()];
            for c in &m.coordinates {
                let d = model.dof_id(&c.name).unwrap().index();
                q[model.q_index(&c.name).unwrap()] = case["q"][&c.name].as_f64().unwrap();
                v[d] = case["u"][&c.name].as_f64().unwrap();
                a[d] = case["udot"][&c.name].as_f64().unwrap();
            }
            let tau = rnea(&model, &mut ws, &q, &v, &a, None).unwrap().to_vec();
            for c in &m.coordinates {
                let d = model.dof_id(&c.name).unwrap().index();
                let r = case["tau"][&c.name].as_f64().unwrap();
                let err = (tau[d] - r).abs();
                worst = worst.max(err / r.abs().max(1.0));
                assert!(
                    err <= 1e-8 * r.abs().max(1.0),
                    "{key} {}: exodyn {} OpenSim {r}",
                    c.name,
                    tau[d]
                );
            }
        }
        eprintln!(
            "{key}: worst relative difference to OpenSim's InverseDynamicsSolver {worst:.2e}"
        );
    }
}

/// Runs `exodyn id` logic on an OpenSim example.
fn run(
    model: &Path,
    ik: &Path,
    grf_xml: &Path,
    grf_mot: Option<&Path>,
    settings: &CoordinateIdSettings,
) -> (osim::OsimModel, CoordinateIdResult) {
    let m = osim::read(model).unwrap();
    let compiled = m.spec.compile().unwrap();
    let coords = read_sto(ik).unwrap();
    let loads = ExternalLoadsSpec::read(grf_xml).unwrap();
    let data_path = grf_mot.map(Path::to_path_buf).or(loads.datafile.clone()).unwrap();
    let table = read_sto(&data_path).unwrap();
    let bound = loads.bind(&table).unwrap();
    let r = coordinate_inverse_dynamics(
        &m,
        &compiled,
        &coords,
        Some(LoadData { forces: &bound, table: &table }),
        settings,
    )
    .unwrap();
    (m, r)
}

/// Per-column max |exodyn − reference| over the reference's rows (matched by time).
fn max_errors(r: &CoordinateIdResult, reference: &exodyn_mocap::Table) -> Vec<(String, f64)> {
    assert_eq!(r.time.len(), reference.n_rows(), "row count");
    for (a, b) in r.time.iter().zip(&reference.time) {
        assert!((a - b).abs() < 1e-6, "times {a} vs {b}");
    }
    r.labels
        .iter()
        .map(|l| {
            let ours = r.column(l).unwrap();
            let theirs =
                reference.column_by_name(l).unwrap_or_else(|| panic!("reference lacks {l}"));
            let e = ours.iter().zip(&theirs).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            (l.clone(), e)
        })
        .collect()
}

#[test]
fn gait2354_reproduces_opensim_inverse_dynamics() {
    let Some(dir) = exodyn_testdata::require("opensim-gait2354") else { return };
    let model = dir.join("OutputReference/subject01_simbody.osim");
    let ik = dir.join("OutputReference/subject01_walk1_ik.mot");
    let xml = dir.join("subject01_walk1_grf.xml");
    let reference =
        read_sto(&dir.join("OutputReference/ResultsInverseDynamics/inverse_dynamics.sto")).unwrap();
    let compat = CoordinateIdSettings {
        lowpass_hz: Some(6.0),
        start: Some(0.4),
        end: Some(1.6),
        mode: DerivativeMode::OpenSimCompat,
        loads_lowpass_hz: None,
    };
    let (m, r) = run(&model, &ik, &xml, None, &compat);
    // same columns, same order as OpenSim's file
    assert_eq!(r.labels, reference.columns);
    let errs = max_errors(&r, &reference);
    for (l, e) in &errs {
        eprintln!("opensim-compat {l}: max |diff| {e:.2e}");
    }
    for (l, e) in &errs {
        assert!(*e <= 0.01, "{l}: max |exodyn − OpenSim| = {e}");
    }

    // exodyn's default derivatives: joint moments within 0.03 N m/kg RMSE
    let mass = m.spec.compile().unwrap().total_mass();
    // (a) loads unfiltered, as in this OpenSim setup: the derivative method alone differs
    // (b) loads also filtered at 6 Hz (CONVENTIONS.md default): reported, not asserted
    for (loads_lowpass_hz, assert_it) in [(Some(f64::INFINITY), true), (None, false)] {
        let default =
            CoordinateIdSettings { mode: DerivativeMode::Exodyn, loads_lowpass_hz, ..compat };
        let (_, d) = run(&model, &ik, &xml, None, &default);
        assert_eq!(d.time.len(), reference.n_rows());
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
                eprintln!("default (loads filtered: {}) {l}: RMSE {rmse:.4} N m/kg", !assert_it);
                if assert_it {
                    assert!(rmse <= 0.03, "{l}: RMSE {rmse} N m/kg");
                }
            }
        }
    }
}

#[test]
fn gait10dof18musc_reproduces_opensim_inverse_dynamics() {
    let (Some(dir), Some(grf)) = (
        exodyn_testdata::require("opensim-gait10dof18musc"),
        // the example's grf.mot is byte-identical to gait2354's (SOURCES.md), stored once
        exodyn_testdata::require("opensim-gait2354/subject01_walk1_grf.mot"),
    ) else {
        return;
    };
    let reference =
        read_sto(&dir.join("OutputReference/ID/Results/subject01_walk_ID.sto")).unwrap();
    let settings = CoordinateIdSettings {
        lowpass_hz: Some(6.0),
        start: Some(0.0),
        end: Some(2.5),
        mode: DerivativeMode::OpenSimCompat,
        loads_lowpass_hz: None,
    };
    let (_, r) = run(
        &dir.join("OutputReference/subject01.osim"),
        &dir.join("OutputReference/IK/subject01_walk_IK.mot"),
        &dir.join("ExperimentalData/subject01_walk_grf.xml"),
        Some(&grf),
        &settings,
    );
    assert_eq!(r.labels, reference.columns);
    let errs = max_errors(&r, &reference);
    for (l, e) in &errs {
        eprintln!("gait10dof18musc {l}: max |diff| {e:.2e}");
    }
    for (l, e) in &errs {
        assert!(*e <= 0.01, "{l}: max |exodyn − OpenSim| = {e}");
    }
}

/// Rajagopal 2015 (OpenSim 3 layout, 39 DOFs) on BMClab's running trial against their OpenSim
/// result (OpenSim version not recorded; their CoordinateCouplerConstraints for the patellae are
/// skipped by exodyn). A loose check: same columns, and no column off by more than 10 N m or N
/// (found: ≤ 9 N on the pelvis residuals, ≤ 6 N m lumbar, median column 0.29).
#[test]
fn rajagopal_running_is_close_to_bmclab_opensim_result() {
    let Some(dir) = exodyn_testdata::require("bmclab-opensim-running/Mod&Sim2018") else { return };
    let reference = read_sto(&dir.join("ID/results/inverse_dynamics.sto")).unwrap();
    let settings = CoordinateIdSettings {
        lowpass_hz: Some(6.0),
        start: Some(0.0),
        end: Some(0.72),
        mode: DerivativeMode::OpenSimCompat,
        loads_lowpass_hz: None,
    };
    // the setup's <datafile> is the authors' Windows path: give the data file explicitly
    let (_, r) = run(
        &dir.join("Scale/Rajagopal2015_scaled.osim"),
        &dir.join("IK/results/ik_output_run.mot"),
        &dir.join("ID/grf_setup.xml"),
        Some(&dir.join("ExpData/grf_run.mot")),
        &settings,
    );
    assert_eq!(r.labels, reference.columns);
    let errs = max_errors(&r, &reference);
    for (l, e) in &errs {
        eprintln!("rajagopal {l}: max |diff| {e:.3}");
        assert!(*e <= 10.0, "{l}: {e}");
    }
}
