//! Static effort (seed 001 Eq. 2) and the 2⁴ study's regression against closed forms.

use exodyn_device::effort::{Factor, StaticEffort, fit_linear, full_factorial};
use exodyn_dynamics::{CoupledModel, Workspace, fk_positions, potential_energy};
use exodyn_model::samples;

#[test]
fn tme_of_the_pendulum_is_its_squared_gravity_torque() {
    let model = samples::pendulum();
    let coupled = CoupledModel::new(&model, &[]).unwrap();
    let mut e = StaticEffort::new(&model, coupled);
    for q in [-1.2, 0.0, 0.4, 2.5] {
        let tau = samples::PENDULUM_MASS * samples::G * samples::PENDULUM_LC * f64::sin(q);
        let tme = e.tme(&model, &[q]).unwrap();
        assert!((tme - tau * tau).abs() < 1e-12 * (1.0 + tau * tau), "{tme} vs {}", tau * tau);
    }
}

#[test]
fn argo_static_torques_are_the_gradient_of_the_potential_energy() {
    // τ_y = ∂V/∂y at rest (the torque that holds the posture), V evaluated on the completed
    // coordinates: an independent check of Gᵀ g(q) through the coupling.
    let model = samples::by_name("argo").unwrap();
    let coupled = CoupledModel::new(&model, &samples::couplings_by_name("argo")).unwrap();
    let indep = coupled.independent_dofs().to_vec();
    let mut e = StaticEffort::new(&model, coupled.clone());
    let mut q = vec![0.05, -0.08, 0.21, -0.12, 0.0, 0.1, -0.04];
    coupled.complete_positions(&mut q);
    let tme = e.tme(&model, &q).unwrap();
    let tau = e.torques().to_vec();
    let mut ws = Workspace::new(&model);
    let mut v = |q: &[f64]| {
        fk_positions(&model, &mut ws, q).unwrap();
        potential_energy(&model, &ws)
    };
    let h = 1e-6;
    for (j, &d) in indep.iter().enumerate() {
        let (mut qa, mut qb) = (q.clone(), q.clone());
        qa[d] += h;
        qb[d] -= h;
        coupled.complete_positions(&mut qa);
        coupled.complete_positions(&mut qb);
        let dv = (v(&qa) - v(&qb)) / (2.0 * h);
        assert!((dv - tau[j]).abs() < 1e-5 * (1.0 + dv.abs()), "dof {d}: {} vs dV {dv}", tau[j]);
    }
    assert!((tme - tau.iter().map(|t| t * t).sum::<f64>()).abs() < 1e-9 * tme);
}

#[test]
fn study_fit_equals_the_orthogonal_closed_form_and_units_agree() {
    // On a 2ᵏ design the least-squares coefficients are β₀ = mean(y), βᵢ = Σ y xᵢ / 2ᵏ (the
    // columns are orthogonal): an independent computation of the same fit.
    let model = samples::by_name("argo").unwrap();
    let coupled = CoupledModel::new(&model, &samples::couplings_by_name("argo")).unwrap();
    let mut e = StaticEffort::new(&model, coupled);
    let names = ["theta2", "theta3", "theta4", "theta5"];
    let deg = std::f64::consts::PI / 180.0;
    let factors: Vec<Factor> = names
        .iter()
        .enumerate()
        .map(|(i, n)| Factor {
            name: n.to_string(),
            low: (-5.0 + i as f64) * deg,
            high: (7.0 + 2.0 * i as f64) * deg,
        })
        .collect();
    let coded = full_factorial(4).unwrap();
    let mut y = Vec::new();
    for row in &coded {
        let mut q = vec![0.0; model.nq()];
        q[model.q_index("theta_p").unwrap()] = 0.1;
        for (f, x) in factors.iter().zip(row) {
            q[model.q_index(&f.name).unwrap()] = f.centre() + x * f.half_range();
        }
        y.push(e.tme(&model, &q).unwrap());
    }
    let fit = fit_linear(&factors, &coded, &y).unwrap();
    let n = y.len() as f64;
    let b0 = y.iter().sum::<f64>() / n;
    assert!((fit.coded[0] - b0).abs() <= 1e-12 * b0.abs());
    for i in 0..4 {
        let bi = coded.iter().zip(&y).map(|(r, v)| r[i] * v).sum::<f64>() / n;
        assert!(
            (fit.coded[i + 1] - bi).abs() <= 1e-12 * b0.abs(),
            "β{i}: {} vs {bi}",
            fit.coded[i + 1]
        );
        // slopes' t-statistics do not depend on the units
        let (tc, tn) = (fit.t_coded[i + 1], fit.t_natural[i + 1]);
        assert!((tc - tn).abs() <= 1e-9 * tc.abs());
    }
    for row in &coded {
        let nat: Vec<f64> =
            factors.iter().zip(row).map(|(f, x)| f.centre() + x * f.half_range()).collect();
        let (pn, pc) = (fit.predict_natural(&nat), fit.predict_coded(row));
        assert!((pn - pc).abs() <= 1e-12 * pc.abs().max(1.0), "{pn} vs {pc}");
    }
    assert!(fit.r2 > 0.0 && fit.r2 <= 1.0);
    assert_eq!(fit.dof, 11);
}

#[test]
fn designs_and_fits_refuse_bad_input() {
    assert!(full_factorial(0).is_err());
    let f = [Factor { name: "a".into(), low: 1.0, high: 1.0 }];
    let coded = full_factorial(1).unwrap();
    assert!(fit_linear(&f, &coded, &[1.0, 2.0]).is_err());
    let f = [Factor { name: "a".into(), low: 0.0, high: 1.0 }];
    assert!(fit_linear(&f, &coded, &[1.0]).is_err());
}
