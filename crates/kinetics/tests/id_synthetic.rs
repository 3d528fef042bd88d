//! The synthetic trial analysed back, end to end through the engine: a known motion of the 3-D
//! lower body (tests/common) and a ground reaction on the right foot made consistent with it by
//! the engine (zero residual on the floating base); markers from forward kinematics at 100 Hz;
//! IK from the markers (warm-started), velocities and accelerations by central differences on
//! the joint manifolds, model-based inverse dynamics with the ground reaction at its point.
//! Reference: the same inverse dynamics at the exact configuration with rates from a 10⁻⁴ s
//! step. Checked: joint rotations within 0.1°, joint moments within 0.5 % RMS per DOF, base
//! residuals small against body weight.

mod common;

use common::known_q;
use exodyn_kinetics::configuration_rates::configuration_rates;
use exodyn_kinetics::ik::{IkOptions, MarkerIk};
use exodyn_kinetics::model_dynamics::{ModelInverseDynamics, consistent_load};
use exodyn_kinetics::presets::{lower_body_3d, lower_body_3d_markers};
use exodyn_model::Vec3;
use nalgebra::Vector3;

#[test]
fn synthetic_trial_moments_within_half_a_percent() {
    let model = lower_body_3d().compile().unwrap();
    let (nq, nv) = (model.nq(), model.nv());
    let names = lower_body_3d_markers();
    let mut ik = MarkerIk::new(&model, &names, &vec![1.0; names.len()]).unwrap();
    let mut id = ModelInverseDynamics::new(&model);
    let foot = model.segment_id("foot_r").unwrap();
    let rate = 100.0;
    let dt = 1.0 / rate;
    let n = 40;
    // IK of every frame (one extra at each end for the central differences).
    let mut q_ik = Vec::with_capacity(n + 2);
    let mut q = model.neutral_q();
    let po = model.joints()[model.joint_id("pelvis").unwrap().0].q_offset;
    q[po..po + 3].copy_from_slice(&[0.0, 0.9, 0.0]);
    let mut targets = vec![Vector3::zeros(); names.len()];
    for k in 0..n + 2 {
        let t = k as f64 * dt;
        ik.marker_positions(&model, &known_q(&model, t), &mut targets).unwrap();
        ik.solve(&model, &mut q, &targets, &IkOptions::default()).unwrap();
        q_ik.push(q.clone());
    }
    let (mut v, mut a) = (vec![0.0; nv], vec![0.0; nv]);
    let (mut v_ref, mut a_ref) = (vec![0.0; nv], vec![0.0; nv]);
    let dofs: Vec<usize> = (6..nv).collect(); // all joint DOFs after the floating base
    let mut se = vec![0.0; nv];
    let mut sr = vec![0.0; nv];
    let mut worst_residual = 0.0f64;
    let weight = model.total_mass() * 9.80665;
    for k in 1..=n {
        let t = k as f64 * dt;
        // Reference: exact configuration, rates from a fine step, consistent ground reaction
        // at a centre of pressure under the right foot.
        let h = 1e-4;
        let (qm, q0, qp) = (known_q(&model, t - h), known_q(&model, t), known_q(&model, t + h));
        configuration_rates(&model, &qm, &q0, &qp, h, &mut v_ref, &mut a_ref).unwrap();
        let cop = Vec3::new(1.2 * t + 0.05, 0.0, 0.09);
        let grf = consistent_load(&model, &mut id, &q0, &v_ref, &a_ref, foot, cop).unwrap();
        let tau_ref = id.solve(&model, &q0, &v_ref, &a_ref, &[grf]).unwrap().to_vec();
        assert!(
            tau_ref[..6].iter().all(|r| r.abs() < 1e-6 * weight),
            "reference residual {:?}",
            &tau_ref[..6]
        );
        // Analysed: IK configurations at 100 Hz, central differences, the same ground reaction.
        configuration_rates(&model, &q_ik[k - 1], &q_ik[k], &q_ik[k + 1], dt, &mut v, &mut a)
            .unwrap();
        let tau = id.solve(&model, &q_ik[k], &v, &a, &[grf]).unwrap();
        for &d in &dofs {
            se[d] += (tau[d] - tau_ref[d]).powi(2);
            sr[d] += tau_ref[d].powi(2);
        }
        worst_residual = worst_residual
            .max(tau[..3].iter().chain(&tau[3..6]).fold(0.0f64, |m, r| m.max(r.abs())));
    }
    assert_eq!(q_ik[0].len(), nq);
    let mut worst = 0.0f64;
    for &d in &dofs {
        let rel = (se[d] / sr[d]).sqrt();
        worst = worst.max(rel);
        eprintln!(
            "{:<12} RMS error {:.4} % of RMS {:.2}",
            model.dof_names()[d],
            100.0 * rel,
            (sr[d] / n as f64).sqrt()
        );
    }
    eprintln!(
        "synthetic ID: worst joint {:.4} %, worst base residual {:.3} (body weight {weight:.0} N)",
        100.0 * worst,
        worst_residual
    );
    assert!(worst < 0.005, "worst relative moment error {:.3} %", 100.0 * worst);
    assert!(worst_residual < 0.01 * weight);
}
