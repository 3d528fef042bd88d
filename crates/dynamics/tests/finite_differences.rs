//! Layer 2: finite differences (central, step 1e-6, tolerance ~1e-6 relative) of kinematics
//! and dynamics, independent of the recursive algorithms' internals:
//! - segment/frame velocities = d/dt of FK poses (checks the motion subspaces S(q) and q ⊕ v);
//! - frame Jacobians column by column, J̇ v = d/dt (J v) (checks c_J and v × v_J);
//! - RNEA = Lagrange's equations built from CRBA and energies:
//!   `τ = M a + Ṁ v − ½ ∂(vᵀ M v)/∂q + ∂V/∂q` (coordinates with q̇ = v, i.e. no quaternions);
//! - gravity forces = ∂V/∂q (all joint kinds, along tangent directions), T = ½ vᵀ M v,
//!   centre-of-mass Jacobian.

mod common;
use common::*;
use exodyn_dynamics::*;
use exodyn_model::{FrameId, Model, samples};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;

const H: f64 = 1e-6;

fn step(model: &Model, q: &[f64], dir: &[f64], h: f64) -> Vec<f64> {
    let mut out = vec![0.0; q.len()];
    integrate_configuration(model, q, dir, h, &mut out).unwrap();
    out
}

fn frame_poses(model: &Model, ws: &mut Workspace, q: &[f64]) -> Vec<Pose> {
    fk_positions(model, ws, q).unwrap();
    (0..model.frames().len()).map(|f| frame_pose(model, ws, FrameId(f)).unwrap()).collect()
}

/// World-aligned velocity of each frame from central differences of poses along v.
fn fd_frame_velocities(model: &Model, ws: &mut Workspace, q: &[f64], v: &[f64]) -> Vec<Motion> {
    let plus = frame_poses(model, ws, &step(model, q, v, H));
    let minus = frame_poses(model, ws, &step(model, q, v, -H));
    plus.iter()
        .zip(&minus)
        .map(|(p, m)| {
            let w = exodyn_spatial::Rot3::from_matrix_unchecked(p.rot.m * m.rot.m.transpose())
                .log()
                / (2.0 * H);
            Motion::new(w, (p.trans - m.trans) / (2.0 * H))
        })
        .collect()
}

fn close(a: &Motion, b: &Motion, tol: f64) -> bool {
    (a.ang - b.ang).norm() < tol && (a.lin - b.lin).norm() < tol
}

fn check_kinematics(model: &Model, seed: u64) {
    let mut ws = Workspace::new(model);
    let (q, v, _) = random_state(model, seed);
    let zeros = vec![0.0; model.nv()];
    let fdv = fd_frame_velocities(model, &mut ws, &q, &v);
    fk(model, &mut ws, &q, &v, &zeros).unwrap();
    for (f, fd) in fdv.iter().enumerate() {
        let an = frame_velocity(model, &ws, FrameId(f)).unwrap();
        assert!(
            close(&an, fd, 1e-6 * (1.0 + fd.lin.norm() + fd.ang.norm())),
            "frame {f}: {an:?} vs {fd:?}"
        );
    }
    // Jacobian columns and J̇ v
    for f in 0..model.frames().len() {
        let fid = FrameId(f);
        fk_positions(model, &mut ws, &q).unwrap();
        let jac = frame_jacobian(model, &mut ws, fid).unwrap().clone();
        for k in 0..model.nv() {
            let mut e = zeros.clone();
            e[k] = 1.0;
            let fd = fd_frame_velocities(model, &mut ws, &q, &e)[f];
            let col = Motion::new(
                exodyn_spatial::Vec3::new(jac[(0, k)], jac[(1, k)], jac[(2, k)]),
                exodyn_spatial::Vec3::new(jac[(3, k)], jac[(4, k)], jac[(5, k)]),
            );
            assert!(close(&col, &fd, 1e-6 * (1.0 + fd.lin.norm())), "frame {f} column {k}");
        }
        // J̇ v = (J(q ⊕ v h) v − J(q ⊖ v h) v) / 2h
        let jv = |ws: &mut Workspace, qq: &[f64]| {
            fk_positions(model, ws, qq).unwrap();
            frame_jacobian(model, ws, fid).unwrap() * DVector::from_column_slice(&v)
        };
        let fd = (jv(&mut ws, &step(model, &q, &v, H)) - jv(&mut ws, &step(model, &q, &v, -H)))
            / (2.0 * H);
        let an = frame_jdot_v(model, &mut ws, &q, &v, fid).unwrap();
        let an6 = DVector::from_column_slice(&[
            an.ang.x, an.ang.y, an.ang.z, an.lin.x, an.lin.y, an.lin.z,
        ]);
        assert!((&an6 - &fd).amax() < 1e-5 * (1.0 + fd.amax()), "frame {f} Jdot v {an6} vs {fd}");
    }
}

fn mass_matrix(model: &Model, ws: &mut Workspace, q: &[f64]) -> DMatrix<f64> {
    crba(model, ws, q).unwrap().clone()
}

fn check_lagrange(model: &Model, seed: u64) {
    let mut ws = Workspace::new(model);
    let (q, v, a) = random_state(model, seed);
    let nv = model.nv();
    let vv = DVector::from_column_slice(&v);
    let m = mass_matrix(model, &mut ws, &q);
    let mdot = (mass_matrix(model, &mut ws, &step(model, &q, &v, H))
        - mass_matrix(model, &mut ws, &step(model, &q, &v, -H)))
        / (2.0 * H);
    let pot = |ws: &mut Workspace, qq: &[f64]| {
        fk_positions(model, ws, qq).unwrap();
        potential_energy(model, ws)
    };
    let mut dtdq = DVector::zeros(nv);
    let mut dvdq = DVector::zeros(nv);
    for k in 0..nv {
        let mut e = vec![0.0; nv];
        e[k] = 1.0;
        let (qp, qm) = (step(model, &q, &e, H), step(model, &q, &e, -H));
        let tp = (vv.transpose() * mass_matrix(model, &mut ws, &qp) * &vv)[0];
        let tm = (vv.transpose() * mass_matrix(model, &mut ws, &qm) * &vv)[0];
        dtdq[k] = 0.5 * (tp - tm) / (2.0 * H);
        dvdq[k] = (pot(&mut ws, &qp) - pot(&mut ws, &qm)) / (2.0 * H);
    }
    let lagrange = &m * DVector::from_column_slice(&a) + &mdot * &vv - dtdq + &dvdq;
    let tau = rnea(model, &mut ws, &q, &v, &a, None).unwrap().to_vec();
    let err = max_abs_diff(lagrange.as_slice(), &tau);
    assert!(err < 1e-5 * scale(&tau), "Lagrange {lagrange} vs RNEA {tau:?}");
    // kinetic energy = ½ vᵀ M v
    let zeros = vec![0.0; nv];
    fk(model, &mut ws, &q, &v, &zeros).unwrap();
    let t = kinetic_energy(model, &ws);
    assert!((t - 0.5 * (vv.transpose() * &m * &vv)[0]).abs() < 1e-10 * (1.0 + t));
    // centre-of-mass velocity = J_c v and J_c against differences
    let vc = com_velocity(model, &ws);
    fk_positions(model, &mut ws, &q).unwrap();
    let jc = com_jacobian(model, &mut ws).unwrap().clone();
    let jcv = &jc * &vv;
    assert!(
        (vc - exodyn_spatial::Vec3::new(jcv[0], jcv[1], jcv[2])).norm() < 1e-10 * (1.0 + vc.norm())
    );
    let com_at = |ws: &mut Workspace, qq: &[f64]| {
        fk_positions(model, ws, qq).unwrap();
        center_of_mass(model, ws)
    };
    let fd = (com_at(&mut ws, &step(model, &q, &v, H)) - com_at(&mut ws, &step(model, &q, &v, -H)))
        / (2.0 * H);
    assert!((fd - vc).norm() < 1e-6 * (1.0 + vc.norm()));
}

/// Gravity forces = ∂V/∂q along each DOF's tangent direction (valid for quaternion joints too).
fn check_gravity(model: &Model, seed: u64) {
    let mut ws = Workspace::new(model);
    let (q, _, _) = random_state(model, seed);
    let g = gravity_forces(model, &mut ws, &q).unwrap().to_vec();
    for k in 0..model.nv() {
        let mut e = vec![0.0; model.nv()];
        e[k] = 1.0;
        fk_positions(model, &mut ws, &step(model, &q, &e, H)).unwrap();
        let vp = potential_energy(model, &ws);
        fk_positions(model, &mut ws, &step(model, &q, &e, -H)).unwrap();
        let vm = potential_energy(model, &ws);
        assert!(((vp - vm) / (2.0 * H) - g[k]).abs() < 1e-6 * scale(&g), "dV/dq {k}");
    }
}

/// Joint kinds with q̇ = v (revolute, prismatic, planar, universal, custom, fixed).
const VECTOR_KINDS: &[usize] = &[0, 1, 3, 5, 6, 7];

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn kinematics_against_differences(seed in any::<u64>(), n in 1usize..7, chain in any::<bool>()) {
        check_kinematics(&random_model(seed, n, chain), seed);
    }

    #[test]
    fn rnea_against_lagrange(seed in any::<u64>(), n in 1usize..7, chain in any::<bool>()) {
        check_lagrange(&random_model_of(seed, n, chain, VECTOR_KINDS), seed);
    }

    #[test]
    fn gravity_against_potential(seed in any::<u64>(), n in 1usize..7) {
        check_gravity(&random_model(seed, n, false), seed);
    }
}

#[test]
fn samples_against_differences() {
    for name in samples::NAMES {
        let m = samples::by_name(name).unwrap();
        check_kinematics(&m, 3);
        check_gravity(&m, 3);
        if m.joints().iter().all(|j| {
            !matches!(j.model, exodyn_model::JointModel::Spherical | exodyn_model::JointModel::Free)
        }) {
            check_lagrange(&m, 3);
        }
    }
}
