//! Layer 4: closed forms. Pendulum: `τ = (I + m lc²) q̈ + m g lc sin q`. Double pendulum with
//! centres of mass at lc1, lc2 and inertias I1, I2 about them (hand-derived Lagrange equations,
//! relative angle q2; Spong, Hutchinson & Vidyasagar, *Robot Modeling and Control*, §7.3):
//!
//! M11 = I1 + I2 + m1 lc1² + m2 (l1² + lc2² + 2 l1 lc2 cos q2), M12 = I2 + m2 (lc2² + l1 lc2 cos q2),
//! M22 = I2 + m2 lc2²; c1 = −m2 l1 lc2 sin q2 (2 q̇1 q̇2 + q̇2²), c2 = m2 l1 lc2 sin q2 q̇1²;
//! g1 = (m1 lc1 + m2 l1) g sin q1 + m2 lc2 g sin(q1 + q2), g2 = m2 lc2 g sin(q1 + q2)
//! (links hanging along −y at q = 0, angles about +z).

mod common;
use exodyn_dynamics::*;
use exodyn_model::{FrameId, samples};

#[test]
fn pendulum() {
    use samples::{G, PENDULUM_IZZ as I, PENDULUM_LC as LC, PENDULUM_MASS as M};
    let m = samples::pendulum();
    let mut ws = Workspace::new(&m);
    for &(q, qd, qdd) in &[(0.3, -1.2, 0.7), (2.0, 0.5, -3.0), (-1.0, 0.0, 0.0)] {
        let tau = rnea(&m, &mut ws, &[q], &[qd], &[qdd], None).unwrap()[0];
        let expect = (I + M * LC * LC) * qdd + M * G * LC * q.sin();
        assert!((tau - expect).abs() < 1e-12, "{tau} vs {expect}");
        let acc = aba(&m, &mut ws, &[q], &[qd], &[tau], None).unwrap()[0];
        assert!((acc - qdd).abs() < 1e-12);
        let mm = crba(&m, &mut ws, &[q]).unwrap()[(0, 0)];
        assert!((mm - (I + M * LC * LC)).abs() < 1e-14);
        fk(&m, &mut ws, &[q], &[qd], &[qdd]).unwrap();
        assert!((kinetic_energy(&m, &ws) - 0.5 * (I + M * LC * LC) * qd * qd).abs() < 1e-13);
        assert!((potential_energy(&m, &ws) + M * G * LC * q.cos()).abs() < 1e-13);
        let tip = frame_pose(&m, &ws, m.frame_id("tip").unwrap()).unwrap().trans;
        assert!(
            (tip.x - 2.0 * LC * q.sin()).abs() < 1e-14
                && (tip.y + 2.0 * LC * q.cos()).abs() < 1e-14
        );
        // tip velocity and classical acceleration of a point on a circle of radius r = 2 lc
        let r = 2.0 * LC;
        let vel = frame_velocity(&m, &ws, m.frame_id("tip").unwrap()).unwrap().lin;
        assert!(
            (vel.x - r * qd * q.cos()).abs() < 1e-13 && (vel.y - r * qd * q.sin()).abs() < 1e-13
        );
        let acc = frame_acceleration(&m, &ws, FrameId(0)).unwrap().lin;
        let ax = r * (qdd * q.cos() - qd * qd * q.sin());
        let ay = r * (qdd * q.sin() + qd * qd * q.cos());
        assert!((acc.x - ax).abs() < 1e-12 && (acc.y - ay).abs() < 1e-12, "{acc:?}");
    }
}

#[test]
fn double_pendulum_against_lagrange() {
    use samples::{DP_I as I, DP_L as L, DP_LC as LC, DP_M as M, G};
    let m = samples::double_pendulum();
    let mut ws = Workspace::new(&m);
    let mut g = common::Gen::new(5);
    for _ in 0..50 {
        let q = [g.uniform(-3.0, 3.0), g.uniform(-3.0, 3.0)];
        let v = [g.uniform(-3.0, 3.0), g.uniform(-3.0, 3.0)];
        let a = [g.uniform(-3.0, 3.0), g.uniform(-3.0, 3.0)];
        let (c2, s2) = (q[1].cos(), q[1].sin());
        let m11 = I[0]
            + I[1]
            + M[0] * LC[0] * LC[0]
            + M[1] * (L[0] * L[0] + LC[1] * LC[1] + 2.0 * L[0] * LC[1] * c2);
        let m12 = I[1] + M[1] * (LC[1] * LC[1] + L[0] * LC[1] * c2);
        let m22 = I[1] + M[1] * LC[1] * LC[1];
        let h = M[1] * L[0] * LC[1] * s2;
        let c = [-h * (2.0 * v[0] * v[1] + v[1] * v[1]), h * v[0] * v[0]];
        let gr = [
            (M[0] * LC[0] + M[1] * L[0]) * G * q[0].sin() + M[1] * LC[1] * G * (q[0] + q[1]).sin(),
            M[1] * LC[1] * G * (q[0] + q[1]).sin(),
        ];
        let expect =
            [m11 * a[0] + m12 * a[1] + c[0] + gr[0], m12 * a[0] + m22 * a[1] + c[1] + gr[1]];
        let tau = rnea(&m, &mut ws, &q, &v, &a, None).unwrap().to_vec();
        assert!(
            (tau[0] - expect[0]).abs() < 1e-11 && (tau[1] - expect[1]).abs() < 1e-11,
            "{tau:?} vs {expect:?}"
        );
        let tg = rnea_general(&m, &mut ws, &q, &v, &a, None).unwrap().to_vec();
        assert!((tg[0] - expect[0]).abs() < 1e-11 && (tg[1] - expect[1]).abs() < 1e-11);
        let mm = crba(&m, &mut ws, &q).unwrap();
        assert!(
            (mm[(0, 0)] - m11).abs() < 1e-12
                && (mm[(0, 1)] - m12).abs() < 1e-12
                && (mm[(1, 1)] - m22).abs() < 1e-12
        );
        let cor = coriolis_forces(&m, &mut ws, &q, &v).unwrap().to_vec();
        assert!((cor[0] - c[0]).abs() < 1e-11 && (cor[1] - c[1]).abs() < 1e-11);
        let grav = gravity_forces(&m, &mut ws, &q).unwrap().to_vec();
        assert!((grav[0] - gr[0]).abs() < 1e-11 && (grav[1] - gr[1]).abs() < 1e-11);
        let acc = aba(&m, &mut ws, &q, &v, &expect, None).unwrap().to_vec();
        assert!((acc[0] - a[0]).abs() < 1e-10 && (acc[1] - a[1]).abs() < 1e-10);
        fk_positions(&m, &mut ws, &q).unwrap();
        let tip = frame_pose(&m, &ws, m.frame_id("tip").unwrap()).unwrap().trans;
        let tx = L[0] * q[0].sin() + L[1] * (q[0] + q[1]).sin();
        let ty = -L[0] * q[0].cos() - L[1] * (q[0] + q[1]).cos();
        assert!((tip.x - tx).abs() < 1e-14 && (tip.y - ty).abs() < 1e-14);
    }
}

#[test]
fn external_force_at_tip_is_balanced_by_jacobian_transpose() {
    // a static pendulum held by a horizontal tip force F: τ = g(q) − Jᵀ F
    let m = samples::double_pendulum();
    let mut ws = Workspace::new(&m);
    let q = [0.4, -0.9];
    let fid = m.frame_id("tip").unwrap();
    fk_positions(&m, &mut ws, &q).unwrap();
    let p = frame_pose(&m, &ws, fid).unwrap().trans;
    let jac = frame_jacobian(&m, &mut ws, fid).unwrap().clone();
    let f = Vec3::new(3.0, -2.0, 0.0);
    let mut fext = vec![Force::zero(); m.n_segments()];
    fext[1] = Force::at_point(&f, &p);
    let g = gravity_forces(&m, &mut ws, &q).unwrap().to_vec();
    let tau = rnea(&m, &mut ws, &q, &[0.0; 2], &[0.0; 2], Some(&fext)).unwrap().to_vec();
    for k in 0..2 {
        let jtf = jac[(3, k)] * f.x + jac[(4, k)] * f.y + jac[(5, k)] * f.z;
        assert!((tau[k] - (g[k] - jtf)).abs() < 1e-12);
    }
}
