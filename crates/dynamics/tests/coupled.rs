//! Coupled dynamics (seed 001's ARGO cable; OpenSim's CoordinateCouplerConstraint) against
//! finite differences, virtual power, energy conservation and round trips.

use exodyn_dynamics::{CoupledModel, Workspace, kinetic_energy, potential_energy, rnea};
use exodyn_model::{
    AxisFunction, CouplingLaw, CouplingSpec, Model, NaturalCubicSpline, argo, samples,
};

fn argo_model() -> (Model, CoupledModel) {
    let model = samples::by_name("argo").expect("argo sample");
    let coupled = CoupledModel::new(&model, &samples::couplings_by_name("argo")).expect("couples");
    (model, coupled)
}

/// planar7 with q3 = 0.3·spline(q1) + q1²-like curvature: a non-linear function coupling, so Ġ ≠ 0.
fn planar_nonlinear() -> (Model, CoupledModel) {
    let model = samples::planar7();
    let names = model.q_names().to_vec();
    let spline =
        NaturalCubicSpline::new(vec![-2.0, -1.0, 0.0, 1.0, 2.0], vec![1.5, 0.2, 0.0, 0.4, -1.0])
            .unwrap();
    let c = CouplingSpec {
        name: "cam".into(),
        dependent: names[3].clone(),
        law: CouplingLaw::Function {
            independent: names[1].clone(),
            function: AxisFunction::NaturalCubicSpline(spline),
            scale: 0.7,
        },
    };
    let lin = CouplingSpec {
        name: "gear".into(),
        dependent: names[5].clone(),
        law: CouplingLaw::Linear {
            terms: vec![(names[5].clone(), 2.0), (names[0].clone(), -1.0), (names[2].clone(), 0.5)],
            constant: 0.1,
        },
    };
    let coupled = CoupledModel::new(&model, &[c, lin]).unwrap();
    (model, coupled)
}

/// A smooth trajectory of the independent coordinates: y_j(t) = a_j sin(ω_j t + φ_j).
fn trajectory(coupled: &CoupledModel, nq: usize, t: f64) -> [Vec<f64>; 3] {
    let mut q = vec![0.0; nq];
    let mut v = vec![0.0; nq];
    let mut a = vec![0.0; nq];
    for (j, &d) in coupled.independent_dofs().iter().enumerate() {
        let (amp, w, ph) = (0.3 + 0.05 * j as f64, 1.1 + 0.37 * j as f64, 0.2 * j as f64);
        q[d] = amp * (w * t + ph).sin();
        v[d] = amp * w * (w * t + ph).cos();
        a[d] = -amp * w * w * (w * t + ph).sin();
    }
    coupled.complete_positions(&mut q);
    coupled.complete_velocities(&q, &mut v);
    coupled.complete_accelerations(&q, &v, &mut a);
    [q, v, a]
}

#[test]
fn completed_rates_are_the_derivatives_of_the_completed_positions() {
    for (model, coupled) in [planar_nonlinear(), argo_model()] {
        let h = 1e-5;
        for &t in &[0.1, 0.9, 2.3] {
            let [_, v, a] = trajectory(&coupled, model.nq(), t);
            let [qp, vp, _] = trajectory(&coupled, model.nq(), t + h);
            let [qm, vm, _] = trajectory(&coupled, model.nq(), t - h);
            for i in 0..model.nv() {
                let v_fd = (qp[i] - qm[i]) / (2.0 * h);
                let a_fd = (vp[i] - vm[i]) / (2.0 * h);
                assert!((v_fd - v[i]).abs() < 1e-8, "v[{i}] {} vs fd {v_fd}", v[i]);
                assert!((a_fd - a[i]).abs() < 1e-7, "a[{i}] {} vs fd {a_fd}", a[i]);
            }
        }
    }
}

#[test]
fn reported_torques_are_conjugate_to_the_independent_rates() {
    // Virtual power: τ_yᵀ ẏ = τᵀ q̇ with q̇ the finite-difference rate of the completed positions
    // (not the G ẏ the algorithm uses), and τ_y = ∂P/∂ẏ_j by perturbing one rate at a time.
    for (model, mut coupled) in [planar_nonlinear(), argo_model()] {
        let mut ws = Workspace::new(&model);
        let h = 1e-6;
        for &t in &[0.3, 1.7] {
            let [q, v, a] = trajectory(&coupled, model.nq(), t);
            let [qp, ..] = trajectory(&coupled, model.nq(), t + h);
            let [qm, ..] = trajectory(&coupled, model.nq(), t - h);
            let tau = rnea(&model, &mut ws, &q, &v, &a, None).unwrap().to_vec();
            let (tau_y, share) =
                coupled.inverse_dynamics(&model, &mut ws, &q, &v, &a, None).unwrap();
            let (tau_y, share) = (tau_y.to_vec(), share.to_vec());
            let full_power: f64 =
                (0..model.nv()).map(|i| tau[i] * (qp[i] - qm[i]) / (2.0 * h)).sum();
            let reduced_power: f64 =
                coupled.independent_dofs().iter().zip(&tau_y).map(|(&d, t)| t * v[d]).sum();
            let scale = tau.iter().map(|x| x.abs()).fold(1.0, f64::max) * 1.0;
            assert!(
                (full_power - reduced_power).abs() < 1e-6 * scale,
                "power {full_power} vs {reduced_power}"
            );
            // the share is the full generalised force at each dependent DOF
            for (s, &d) in share.iter().zip(coupled.dependent_dofs()) {
                assert!((s - tau[d]).abs() < 1e-12);
            }
            // each τ_y[j]: the power of the full torques per unit ẏ_j, with q̇ from finite
            // differences of the completed positions along that rate alone
            for (j, &d) in coupled.independent_dofs().iter().enumerate() {
                let mut qa = q.clone();
                let mut qb = q.clone();
                qa[d] += h;
                qb[d] -= h;
                coupled.complete_positions(&mut qa);
                coupled.complete_positions(&mut qb);
                let p: f64 = (0..model.nv()).map(|i| tau[i] * (qa[i] - qb[i]) / (2.0 * h)).sum();
                assert!((p - tau_y[j]).abs() < 1e-6 * scale, "tau_y[{j}] {} vs {p}", tau_y[j]);
            }
        }
    }
}

#[test]
fn forward_and_inverse_coupled_dynamics_round_trip() {
    for (model, mut coupled) in [planar_nonlinear(), argo_model()] {
        let mut ws = Workspace::new(&model);
        let [q, v, _] = trajectory(&coupled, model.nq(), 0.77);
        let ny = coupled.independent_dofs().len();
        let tau_in: Vec<f64> = (0..ny).map(|j| 3.0 * (j as f64) - 4.0).collect();
        let ydd =
            coupled.forward_dynamics(&model, &mut ws, &q, &v, &tau_in, None).unwrap().to_vec();
        let mut a = vec![0.0; model.nv()];
        for (j, &d) in coupled.independent_dofs().iter().enumerate() {
            a[d] = ydd[j];
        }
        let (tau_y, _) = coupled.inverse_dynamics(&model, &mut ws, &q, &v, &a, None).unwrap();
        for (x, y) in tau_y.iter().zip(&tau_in) {
            assert!((x - y).abs() < 1e-9 * (1.0 + y.abs()), "{x} vs {y}");
        }
    }
}

#[test]
fn argo_coupling_holds_and_energy_is_conserved_over_ten_seconds() {
    // No torque: the coupled ARGO swings under gravity alone; the reduced dynamics conserves
    // the full model's energy, and θ6 − θ3 − 2θp = 0 (Eq. 1) at every step. Gravity is reversed
    // so the body hangs from the ankle and swings within bounds (upright, it falls over and
    // spins ever faster, which says nothing more about the coupling).
    let (model, mut coupled) = argo_model();
    let model = model.with_gravity(-model.gravity());
    let mut ws = Workspace::new(&model);
    let idx = |n: &str| model.q_index(n).unwrap();
    let (t3, tp, hs) = (idx("theta3"), idx("theta_p"), idx("hip_swing"));
    let mut q = vec![0.0; model.nq()];
    let mut v = vec![0.0; model.nv()];
    q[idx("theta2")] = 0.05;
    q[t3] = 0.2;
    q[tp] = -0.1;
    q[idx("theta4")] = 0.1;
    v[t3] = -0.3;
    v[tp] = 0.4;
    let energy = |q: &[f64], v: &[f64], ws: &mut Workspace| {
        exodyn_dynamics::fk(&model, ws, q, v, &vec![0.0; model.nv()]).unwrap();
        kinetic_energy(&model, ws) + potential_energy(&model, ws)
    };
    coupled.complete_positions(&mut q);
    coupled.complete_velocities(&q, &mut v);
    let e0 = energy(&q, &v, &mut ws);
    let dt = 1e-3;
    let mut worst_coupling: f64 = 0.0;
    let mut worst_energy: f64 = 0.0;
    for step in 0..10_000 {
        coupled
            .rk4_step(&model, &mut ws, step as f64 * dt, dt, &mut q, &mut v, |_, _, _, tau| {
                tau.fill(0.0)
            })
            .unwrap();
        let theta6 = argo::theta6(q[t3], q[tp], q[hs]);
        worst_coupling = worst_coupling.max((theta6 - q[t3] - 2.0 * q[tp]).abs());
        worst_energy = worst_energy.max((energy(&q, &v, &mut ws) - e0).abs());
    }
    assert!(q.iter().all(|x| x.is_finite()));
    assert!(worst_coupling < 1e-9, "Eq. 1 residual {worst_coupling}");
    // 10 s of a swinging multi-pendulum: RK4's energy error stays below 1e-6 of the energy
    let scale = e0.abs().max(1.0);
    assert!(worst_energy < 1e-6 * scale, "energy drift {worst_energy} J of {e0}");
}

#[test]
fn argo_has_the_subjects_mass_and_six_independent_coordinates() {
    let (model, coupled) = argo_model();
    assert!((model.total_mass() - argo::SUBJECT_MASS).abs() < 1e-9 * argo::SUBJECT_MASS);
    assert_eq!(model.nv(), 7);
    let names: Vec<&str> =
        coupled.independent_dofs().iter().map(|&d| model.dof_names()[d].as_str()).collect();
    assert_eq!(names, ["theta1", "theta2", "theta3", "theta_p", "theta4", "theta5"]);
}

#[test]
fn bad_couplings_are_errors_naming_the_coordinate() {
    let model = samples::planar7();
    let names = model.q_names().to_vec();
    let missing = CouplingSpec {
        name: "cable".into(),
        dependent: "theta9".into(),
        law: CouplingLaw::Linear {
            terms: vec![("theta9".into(), 1.0), (names[0].clone(), -1.0)],
            constant: 0.0,
        },
    };
    let e = CoupledModel::new(&model, &[missing]).unwrap_err().to_string();
    assert!(e.contains("cable") && e.contains("theta9"), "{e}");
    let lin = |dep: &str, other: &str| CouplingSpec {
        name: format!("{dep}_from_{other}"),
        dependent: dep.into(),
        law: CouplingLaw::Linear {
            terms: vec![(dep.into(), 1.0), (other.into(), -1.0)],
            constant: 0.0,
        },
    };
    let chain = [lin(&names[2], &names[1]), lin(&names[3], &names[2])];
    let e = CoupledModel::new(&model, &chain).unwrap_err().to_string();
    assert!(e.contains("another coupling makes dependent"), "{e}");
    let twice = [lin(&names[2], &names[1]), lin(&names[2], &names[0])];
    assert!(CoupledModel::new(&model, &twice).is_err());
}
