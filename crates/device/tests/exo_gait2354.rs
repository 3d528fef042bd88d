//! Seed 000's study on OpenSim's gait2354 trial (subject01_walk1, 72.6 kg, 1.803 m): all phases,
//! single-support stance-leg torques vs the measured-GRF inverse dynamics of the same model.

use exodyn_device::exo::study::{EventSource, StudyOptions, stance_leg_rmse};
use exodyn_device::exo::*;

#[test]
fn gait2354_runs_all_phases_and_matches_measured_id_in_single_support() {
    let Some(dir) = exodyn_testdata::require("opensim-gait2354") else { return };
    let ik = exodyn_mocap::read_sto(&dir.join("OutputReference/subject01_walk1_ik.mot")).unwrap();
    let grf_t = exodyn_mocap::read_sto(&dir.join("subject01_walk1_grf.mot")).unwrap();
    let grf = GroundReactions::from_table(&grf_t, "grf.mot").unwrap();
    let mut opts = StudyOptions {
        mass_kg: 72.6,
        height_m: 1.8034,
        monte_carlo: Some((2000, 7)),
        ..Default::default()
    };
    opts.states.opensim_kinematics = true; // as OpenSim's ID tool
    let ev = EventSource::Plates { grf, threshold: 20.0, source: "grf.mot".into() };
    let r = run_study(&ik, "ik.mot", &ev, None, &opts).unwrap();
    let mut counts = std::collections::BTreeMap::new();
    for p in &r.phases {
        *counts.entry(p.name()).or_insert(0) += 1;
    }
    eprintln!("phases: {counts:?}");
    for x in &r.rmse_measured {
        eprintln!("{:>18} {:>14} n={:>3} RMSE {:.3} N m/kg", x.phase, x.joint, x.frames, x.rmse);
    }
    let s = stance_leg_rmse(&r.phases, &r.human_torques, r.measured_id.as_ref().unwrap(), 72.6);
    eprintln!(
        "single support, stance leg: hip {:.3} knee {:.3} ankle {:.3} N m/kg",
        s[0], s[1], s[2]
    );
    // every phase family present
    for fam in 0..3 {
        assert!(r.phases.iter().any(|p| p.family() == fam), "phase family {fam} empty");
    }
    // the paper's model (Table 2 scaled, rigid HAT) is within 0.5 N m/kg of the measured-GRF
    // inverse dynamics in single support (docs/validation.md explains the gap to 0.15)
    assert!(s.iter().all(|x| *x < 0.5), "{s:?}");
    // the swing leg's torques agree in single support (both sides are top-down there)
    let swing: Vec<_> = r
        .rmse_measured
        .iter()
        .filter(|x| {
            (x.phase == "single_support_r" && x.joint.ends_with("_l"))
                || (x.phase == "single_support_l" && x.joint.ends_with("_r"))
        })
        .collect();
    assert!(swing.iter().all(|x| x.rmse < 0.02), "{swing:?}");
    // first-order bands vs the (fast) Monte Carlo at 30 %
    let mc = &r.monte_carlo.as_ref().unwrap()[0];
    for k in 0..6 {
        let fo: f64 =
            r.bands.unit_uncertainty.iter().map(|u| (0.3 * u[k]).powi(2)).sum::<f64>().sqrt();
        let m: f64 = mc.iter().map(|u| u[k].powi(2)).sum::<f64>().sqrt();
        assert!((m / fo - 1.0).abs() < 0.05, "joint {k}: MC {m} vs first order {fo}");
    }
}

#[test]
fn gait2354_single_support_vs_opensim_id() {
    let Some(dir) = exodyn_testdata::require("opensim-gait2354") else { return };
    let ik = exodyn_mocap::read_sto(&dir.join("OutputReference/subject01_walk1_ik.mot")).unwrap();
    let grf_t = exodyn_mocap::read_sto(&dir.join("subject01_walk1_grf.mot")).unwrap();
    let id = exodyn_mocap::read_sto(
        &dir.join("OutputReference/ResultsInverseDynamics/inverse_dynamics.sto"),
    )
    .unwrap();
    let grf = GroundReactions::from_table(&grf_t, "grf.mot").unwrap();
    let mut opts = StudyOptions { mass_kg: 72.6, height_m: 1.8034, ..Default::default() };
    opts.states.opensim_kinematics = true;
    let ev = EventSource::Plates { grf, threshold: 20.0, source: "grf.mot".into() };
    let r = run_study(&ik, "ik.mot", &ev, None, &opts).unwrap();
    let refs: Vec<Vec<f64>> =
        JOINTS.iter().map(|j| id.column_by_name(&format!("{j}_moment")).unwrap()).collect();
    let reference: Vec<[f64; 6]> = r
        .states
        .times
        .iter()
        .map(|&t| {
            let i = id.time.iter().position(|&x| (x - t).abs() < 1e-3).unwrap();
            std::array::from_fn(|k| refs[k][i])
        })
        .collect();
    let s = stance_leg_rmse(&r.phases, &r.human_torques, &reference, 72.6);
    eprintln!(
        "vs OpenSim ID, single support, stance leg: hip {:.3} knee {:.3} ankle {:.3} N m/kg",
        s[0], s[1], s[2]
    );
    let s = stance_leg_rmse(&r.phases, r.measured_id.as_ref().unwrap(), &reference, 72.6);
    eprintln!(
        "our measured-GRF ID vs OpenSim ID, single support, stance leg: hip {:.3} knee {:.3} ankle {:.3} N m/kg",
        s[0], s[1], s[2]
    );
    // the bottom-up inverse dynamics of the sagittal model agrees with OpenSim's 3-D ID
    assert!(s.iter().all(|x| *x < 0.12), "{s:?}");
}

/// Independent Monte Carlo: rebuild the model with sampled segment masses and inertias and rerun
/// the constrained inverse dynamics of every frame; its SD agrees with Eq. 8 within 5 %.
#[test]
fn first_order_bands_match_a_rebuilt_model_monte_carlo_at_30_percent() {
    let Some(dir) = exodyn_testdata::require("opensim-gait2354") else { return };
    let ik = exodyn_mocap::read_sto(&dir.join("OutputReference/subject01_walk1_ik.mot")).unwrap();
    let grf_t = exodyn_mocap::read_sto(&dir.join("subject01_walk1_grf.mot")).unwrap();
    let grf = GroundReactions::from_table(&grf_t, "grf.mot").unwrap();
    // a device of the human legs' mass and inertia (so that sampled masses stay positive)
    let dev = [1.0, 1.0, 1.0, 0.0];
    let mut opts = StudyOptions {
        mass_kg: 72.6,
        height_m: 1.8034,
        device_fractions: dev,
        ..Default::default()
    };
    opts.states.opensim_kinematics = true; // as OpenSim's ID tool
    let ev = EventSource::Plates { grf: grf.clone(), threshold: 20.0, source: "grf.mot".into() };
    let r = run_study(&ik, "ik.mot", &ev, None, &opts).unwrap();
    let human = ExoParameters::scaled(72.6, 1.8034).with_device_fractions(dev);
    let n = 1500;
    let mut rng = 0x1234_5678u64;
    let mut normal = move || {
        let mut u = || {
            rng = rng.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = rng;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            (((z ^ (z >> 31)) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let (a, b) = (u(), u());
        (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
    };
    let frames = r.states.n_frames();
    let mut s2 = vec![[0.0f64; 6]; frames];
    for _ in 0..n {
        let mut p = human.clone();
        for k in 0..3 {
            // foot, shank, thigh (legs only, sides tied): mass and inertia, 30 %
            p.device[k].mass = human.device[k].mass + 0.3 * human.human[k].mass * normal();
            p.device[k].inertia = human.device[k].inertia + 0.3 * human.human[k].inertia * normal();
        }
        let mut solver = PhaseSolver::new(&p).unwrap();
        let tau = exodyn_device::exo::torques::trial_torques(
            &mut solver,
            &r.states,
            &r.phases,
            Indeterminacy::Measured(&grf),
        )
        .unwrap();
        for f in 0..frames {
            for k in 0..6 {
                s2[f][k] += (tau[f][k] - r.torques[f][k]).powi(2);
            }
        }
    }
    for k in 0..6 {
        let mc: f64 = s2.iter().map(|x| x[k] / n as f64).sum::<f64>().sqrt();
        let fo: f64 =
            r.bands.unit_uncertainty.iter().map(|u| (0.3 * u[k]).powi(2)).sum::<f64>().sqrt();
        eprintln!(
            "{}: rebuilt-model MC {mc:.3} vs Eq. 8 {fo:.3} N m (root sum of squares over the frames)",
            JOINTS[k]
        );
        assert!((mc / fo - 1.0).abs() < 0.05, "{}: {mc} vs {fo}", JOINTS[k]);
    }
}

#[test]
fn synthetic_walk_runs_all_phases_with_least_norm_and_refuses_without() {
    let (table, events) = exodyn_device::exo::synthetic::synthetic_walk(3, 1.1, 100.0);
    let ev = EventSource::Given { events, source: "events.csv".into() };
    let opts = StudyOptions { least_norm: true, ..Default::default() };
    let r = run_study(&table, "walk.mot", &ev, None, &opts).unwrap();
    let mut counts = std::collections::BTreeMap::new();
    for p in &r.phases {
        *counts.entry(p.name()).or_insert(0) += 1;
    }
    eprintln!("synthetic: {counts:?}");
    let e =
        run_study(&table, "walk.mot", &ev, None, &StudyOptions::default()).unwrap_err().to_string();
    assert!(
        e.contains("walk.mot") && e.contains("events.csv") && e.contains("indeterminate"),
        "{e}"
    );
}

#[test]
fn winter_stride_runs_all_phases() {
    let Some(dir) = exodyn_testdata::require("winter/csv") else { return };
    let w = exodyn_device::exo::winter::winter_stride(&dir).unwrap();
    let ev = EventSource::Plates { grf: w.grf.clone(), threshold: 20.0, source: "winter".into() };
    eprintln!(
        "winter segment lengths from A.2: thigh {:.3} m, shank {:.3} m",
        w.lengths[0], w.lengths[1]
    );
    let mut opts = StudyOptions {
        mass_kg: 56.7,
        height_m: 1.73,
        segment_lengths: Some(w.lengths),
        ..Default::default()
    };
    opts.states.hip_offset = [0.0, 0.0]; // Winter's hip is the greater trochanter marker itself
    let r = run_study(&w.table, "winter", &ev, None, &opts).unwrap();
    let mut counts = std::collections::BTreeMap::new();
    for p in &r.phases {
        *counts.entry(p.name()).or_insert(0) += 1;
    }
    eprintln!("winter phases: {counts:?}");
    for fam in 0..3 {
        assert!(r.phases.iter().any(|p| p.family() == fam), "phase family {fam} empty");
    }
    let tt = &w.table.time;
    let reference: Vec<[f64; 6]> = r
        .states
        .times
        .iter()
        .map(|&t| {
            let i = tt.partition_point(|&x| x <= t).clamp(1, tt.len() - 1);
            let a = ((t - tt[i - 1]) / (tt[i] - tt[i - 1])).clamp(0.0, 1.0);
            std::array::from_fn(|k| {
                w.moments[i - 1][k] + a * (w.moments[i][k] - w.moments[i - 1][k])
            })
        })
        .collect();
    let s = stance_leg_rmse(&r.phases, &r.human_torques, &reference, 56.7);
    eprintln!(
        "winter: model vs Winter's A.5, single support, stance leg: hip {:.3} knee {:.3} ankle {:.3} N m/kg",
        s[0], s[1], s[2]
    );
    let s2 = stance_leg_rmse(&r.phases, r.measured_id.as_ref().unwrap(), &reference, 56.7);
    eprintln!(
        "winter: measured-GRF ID (same model) vs Winter's A.5: hip {:.3} knee {:.3} ankle {:.3} N m/kg",
        s2[0], s2[1], s2[2]
    );
    let s3 = stance_leg_rmse(&r.phases, &r.human_torques, r.measured_id.as_ref().unwrap(), 56.7);
    eprintln!(
        "winter: model vs measured-GRF ID (same model): hip {:.3} knee {:.3} ankle {:.3} N m/kg",
        s3[0], s3[1], s3[2]
    );
    // figures recorded in docs/validation.md: the bottom-up ID of the same model reproduces
    // Winter's own (bottom-up) moments of both legs (the left one half a stride later) to
    // < 0.2 N m/kg with Table 2's segments instead of his (was 0.31 / 0.68 / 1.38 while the left
    // thigh took the HAT angle of the wrong time)
    assert!(s2.iter().all(|x| *x < 0.2), "{s2:?}");
    assert!(s.iter().chain(&s3).all(|x| x.is_finite()));
}
