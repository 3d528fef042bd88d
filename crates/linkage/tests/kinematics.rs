//! Position, velocity and acceleration analysis against closed forms, finite differences and
//! the Newton–Raphson solver.

use exodyn_linkage::closed_forms::{GrashofClass, freudenstein_theta4, grashof, slider_crank};
use exodyn_linkage::mechanism::SolverChoice;
use exodyn_linkage::presets::{
    LegGeometry, LegMasses, four_bar, seed003_leg, slider_crank as slider_spec,
};
use exodyn_linkage::{Analysis, Branch, LinkageError, MechanismSpec};
use std::f64::consts::TAU;

fn leg() -> MechanismSpec {
    seed003_leg(&LegGeometry::seed003(), LegMasses::default()).unwrap()
}

#[test]
fn four_bar_follows_freudenstein_over_a_full_turn() {
    let (a, b, c, d) = (0.04, 0.12, 0.09, 0.10);
    assert_eq!(grashof(a, b, c, d), GrashofClass::CrankRocker);
    for (branch, open) in [(Branch::Left, true), (Branch::Right, false)] {
        let spec = four_bar(a, b, c, d, 0.3, branch, 0.0).unwrap();
        let mech = spec.build().unwrap();
        let mut an = Analysis::new(&mech).unwrap();
        let cp = mech.point_id("C").unwrap();
        let mut worst: f64 = 0.0;
        for k in 0..360 {
            let th2 = 0.3 + TAU * k as f64 / 360.0;
            an.solve_position(th2).unwrap();
            let pc = an.point_position(cp);
            let th4 = (pc.y).atan2(pc.x - d);
            let f = freudenstein_theta4(a, b, c, d, th2, open).unwrap();
            let diff = exodyn_linkage::vec2::wrap_angle(th4 - f);
            worst = worst.max(diff.abs());
        }
        assert!(worst < 1e-12, "branch {branch:?}: worst θ4 difference {worst:e} rad");
    }
}

#[test]
fn grashof_classes() {
    assert_eq!(grashof(0.04, 0.12, 0.09, 0.10), GrashofClass::CrankRocker);
    assert_eq!(grashof(0.10, 0.12, 0.09, 0.04), GrashofClass::DoubleCrank);
    assert_eq!(grashof(0.10, 0.04, 0.09, 0.12), GrashofClass::GrashofDoubleRocker);
    assert_eq!(grashof(0.10, 0.11, 0.12, 0.16), GrashofClass::NonGrashof);
    assert_eq!(grashof(0.05, 0.10, 0.05, 0.10), GrashofClass::ChangePoint);
}

#[test]
fn non_grashof_four_bar_reports_the_dyad_and_angle() {
    // triple rocker: the crank cannot turn fully
    let spec = four_bar(0.10, 0.11, 0.12, 0.16, 0.9, Branch::Left, 0.0).unwrap();
    let mech = spec.build().unwrap();
    let Err(err) = exodyn_linkage::sweep::sweep(&mech, 360, false) else {
        panic!("a triple rocker cannot be swept over a full turn")
    };
    let msg = err.to_string();
    assert!(
        matches!(err, LinkageError::CannotAssemble { .. } | LinkageError::DeadCentre { .. }),
        "{msg}"
    );
    assert!(msg.contains("B-C-D") && msg.contains("crank angle"), "{msg}");
}

#[test]
fn loop_closure_residuals_below_1e_9_over_a_turn() {
    for spec in [
        leg(),
        four_bar(0.04, 0.12, 0.09, 0.10, 0.0, Branch::Left, 1.0).unwrap(),
        slider_spec(0.05, 0.2, 0.01, 0.0, 1.0).unwrap(),
    ] {
        let mech = spec.build().unwrap();
        let s = exodyn_linkage::sweep::sweep(&mech, 3600, false).unwrap();
        let worst = s.closure_residual.iter().fold(0.0_f64, |m, v| m.max(*v));
        assert!(worst < 1e-9, "{}: worst closure residual {worst:e}", mech.name);
    }
}

/// q(φ) at a crank angle.
fn coords(an: &mut Analysis, phi: f64) -> Vec<f64> {
    an.solve_position(phi).unwrap();
    an.q.clone()
}

#[test]
fn velocities_and_accelerations_match_finite_differences() {
    for spec in [leg(), slider_spec(0.05, 0.2, 0.01, 0.0, 1.0).unwrap()] {
        let mech = spec.build().unwrap();
        let omega = mech.driver.omega;
        let mut an = Analysis::new(&mech).unwrap();
        let mut fd = Analysis::new(&mech).unwrap();
        let h = 1e-4; // crank step [rad]
        for k in 0..24 {
            let phi = TAU * k as f64 / 24.0 + 0.01;
            an.solve_position(phi).unwrap();
            an.solve_velocity().unwrap();
            an.solve_acceleration().unwrap();
            let qm = coords(&mut fd, phi - h);
            let q0 = coords(&mut fd, phi);
            let qp = coords(&mut fd, phi + h);
            for i in 0..q0.len() {
                // dq/dt = ω dq/dφ; d²q/dt² = ω² d²q/dφ² (ω constant)
                let v_fd = omega * (qp[i] - qm[i]) / (2.0 * h);
                let a_fd = omega * omega * (qp[i] - 2.0 * q0[i] + qm[i]) / (h * h);
                let tol_v = 1e-6 * (1.0 + an.qd[i].abs());
                let tol_a = 1e-3 * (1.0 + an.qdd[i].abs());
                assert!(
                    (an.qd[i] - v_fd).abs() < tol_v,
                    "{} φ={phi} q̇[{i}] {} vs {v_fd}",
                    mech.name,
                    an.qd[i]
                );
                assert!(
                    (an.qdd[i] - a_fd).abs() < tol_a,
                    "{} φ={phi} q̈[{i}] {} vs {a_fd}",
                    mech.name,
                    an.qdd[i]
                );
            }
        }
    }
}

#[test]
fn slider_crank_matches_its_closed_form() {
    let (r, l, e) = (0.05, 0.2, 0.012);
    let mech = slider_spec(r, l, e, 0.4, 0.0).unwrap().build().unwrap();
    let mut an = Analysis::new(&mech).unwrap();
    let cp = mech.point_id("C").unwrap();
    for k in 0..720 {
        let th = 0.4 + TAU * k as f64 / 720.0;
        an.solve_position(th).unwrap();
        an.solve_velocity().unwrap();
        an.solve_acceleration().unwrap();
        let (x, v, a) = slider_crank(r, l, e, th, mech.driver.omega).unwrap();
        let (p, pv, pa) = (an.point_position(cp), an.point_velocity(cp), an.point_acceleration(cp));
        assert!((p.x - x).abs() < 1e-13 && (p.y - e).abs() < 1e-13, "θ={th}: x {} vs {x}", p.x);
        assert!((pv.x - v).abs() < 1e-12 && pv.y.abs() < 1e-12, "θ={th}: v {} vs {v}", pv.x);
        assert!((pa.x - a).abs() < 1e-11 && pa.y.abs() < 1e-11, "θ={th}: a {} vs {a}", pa.x);
    }
}

#[test]
fn newton_loop_closure_agrees_with_the_closed_form_dyads() {
    let spec = leg();
    let mut newton = spec.clone();
    newton.solver = SolverChoice::Newton;
    let (md, mn) = (spec.build().unwrap(), newton.build().unwrap());
    let (mut ad, mut an) = (Analysis::new(&md).unwrap(), Analysis::new(&mn).unwrap());
    assert!(an.plan.groups.len() == 1 && ad.plan.groups.len() == 4);
    for k in 0..=360 {
        let phi = TAU * k as f64 / 360.0;
        ad.solve_all(phi).unwrap();
        an.solve_all(phi).unwrap();
        for i in 0..ad.q.len() {
            assert!((ad.q[i] - an.q[i]).abs() < 1e-10, "φ={phi} q[{i}]");
            assert!((ad.qd[i] - an.qd[i]).abs() < 1e-9, "φ={phi} q̇[{i}]");
            assert!((ad.qdd[i] - an.qdd[i]).abs() < 1e-8, "φ={phi} q̈[{i}]");
        }
        for j in 0..md.joints.len() {
            let (fd, fnw) = (ad.reaction(j).0, an.reaction(j).0);
            assert!((fd - fnw).norm() < 1e-8 * (1.0 + fd.norm()), "φ={phi} joint {j}");
        }
        assert!((ad.drive_torque() - an.drive_torque()).abs() < 1e-9);
    }
}

#[test]
fn jacobian_is_block_triangular_and_matches_finite_differences() {
    let mech = leg().build().unwrap();
    let mut an = Analysis::new(&mech).unwrap();
    an.solve_position(1.1).unwrap();
    let eqs = &an.plan.equations;
    let jac = exodyn_linkage::constraints::jacobian(&mech, eqs, &an.q);
    assert_eq!(jac.nrows(), jac.ncols());
    let h = 1e-7;
    for c in 0..an.q.len() {
        let mut qp = an.q.clone();
        let mut qm = an.q.clone();
        qp[c] += h;
        qm[c] -= h;
        let rp = exodyn_linkage::constraints::residual(&mech, eqs, &qp, 1.1);
        let rm = exodyn_linkage::constraints::residual(&mech, eqs, &qm, 1.1);
        for r in 0..rp.len() {
            let fdv = (rp[r] - rm[r]) / (2.0 * h);
            assert!((jac[(r, c)] - fdv).abs() < 1e-7, "Φ_q[{r},{c}] {} vs {fdv}", jac[(r, c)]);
        }
    }
    assert!(jac.clone().lu().determinant().abs() > 1e-12);
}

#[test]
fn dead_centre_is_reported_with_the_dyad_and_angle() {
    // a = c, b = d: at θ₂ = 0 all four links lie on the x axis (folded coupler and rocker)
    let spec = four_bar(0.05, 0.10, 0.05, 0.10, 1.0, Branch::Left, 0.0).unwrap();
    let mech = spec.build().unwrap();
    let mut an = Analysis::new(&mech).unwrap();
    an.solve_position(1.0).unwrap();
    let err = an.solve_position(0.0).unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, LinkageError::DeadCentre { .. }), "{msg}");
    assert!(
        msg.contains("B-C-D") && msg.contains("dead-centre") && msg.contains("0.000000 rad"),
        "{msg}"
    );
}

#[test]
fn zero_length_dyad_link_is_an_error() {
    let mut spec = four_bar(0.04, 0.12, 0.09, 0.10, 0.0, Branch::Left, 0.0).unwrap();
    // put C on top of D: the rocker has zero length
    spec.points[2].at = spec.points[3].at;
    let mech = spec.build().unwrap();
    let msg = Analysis::new(&mech).unwrap_err().to_string();
    assert!(msg.contains("zero link length") && msg.contains("B-C-D"), "{msg}");
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(32))]
    /// Random Grashof crank-rockers: the solver follows Freudenstein over a full turn and the
    /// Newton solver agrees with the dyads.
    #[test]
    fn random_crank_rockers_follow_freudenstein(a in 0.01f64..0.03, b in 0.08f64..0.14, c in 0.06f64..0.12, d in 0.08f64..0.14, open in proptest::bool::ANY) {
        proptest::prop_assume!(grashof(a, b, c, d) == GrashofClass::CrankRocker);
        // keep away from the change point
        let mut v = [a, b, c, d];
        v.sort_by(f64::total_cmp);
        proptest::prop_assume!(v[1] + v[2] - v[0] - v[3] > 0.01);
        let branch = if open { Branch::Left } else { Branch::Right };
        let spec = four_bar(a, b, c, d, 0.0, branch, 1.0).unwrap();
        let mech = spec.build().unwrap();
        let mut newton = spec.clone();
        newton.solver = SolverChoice::Newton;
        let mn = newton.build().unwrap();
        let (mut ad, mut an) = (Analysis::new(&mech).unwrap(), Analysis::new(&mn).unwrap());
        let cp = mech.point_id("C").unwrap();
        for k in 0..72 {
            let th2 = TAU * k as f64 / 72.0;
            ad.solve_all(th2).unwrap();
            an.solve_all(th2).unwrap();
            let pc = ad.point_position(cp);
            let th4 = pc.y.atan2(pc.x - d);
            let f = freudenstein_theta4(a, b, c, d, th2, open).unwrap();
            proptest::prop_assert!(exodyn_linkage::vec2::wrap_angle(th4 - f).abs() < 1e-10);
            proptest::prop_assert!((ad.point_position(cp) - an.point_position(cp)).norm() < 1e-10);
            proptest::prop_assert!((ad.drive_torque() - an.drive_torque()).abs() < 1e-8 * (1.0 + ad.drive_torque().abs()));
        }
    }
}

#[test]
fn crank_angles_that_cannot_be_reached_are_errors() {
    let mut newton = leg();
    newton.solver = SolverChoice::Newton;
    let (md, mn) = (leg().build().unwrap(), newton.build().unwrap());
    let (mut ad, mut an) = (Analysis::new(&md).unwrap(), Analysis::new(&mn).unwrap());
    for phi in [f64::NAN, f64::INFINITY] {
        for a in [&mut ad, &mut an] {
            let e = a.solve_position(phi).unwrap_err();
            assert!(matches!(e, LinkageError::Invalid { .. }), "{e}");
        }
    }
    // continuation over a huge jump would take ~1e21 Newton steps: refused, then a near angle works
    let e = an.solve_position(1e20).unwrap_err();
    assert!(e.to_string().contains("smaller steps"), "{e}");
    an.solve_position(an.phi + 0.1).unwrap();
    // the closed-form dyads need no continuation: any finite angle is fine
    ad.solve_position(1e6).unwrap();
}
