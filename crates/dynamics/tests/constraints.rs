//! Holonomic constraints: closed forms, identities, drift, a Pinocchio fixture.
//!
//! - a free planar body pinned at a point is a pendulum (closed-form θ̈ and pin force);
//! - KKT forward dynamics and constrained inverse dynamics are inverses (determinate,
//!   indeterminate with the measured forces, least-norm satisfies the equations);
//! - φ stays bounded over 10 s of RK4 with Baumgarte stabilisation (and `φ̈ = J a + J̇v = 0`
//!   by finite differences of φ along the trajectory);
//! - couplings and loop closures act as their equations say;
//! - `tests/data/pinocchio_constrained.json` (Pinocchio 4.1.0 `constraintDynamics`, see
//!   `make_pinocchio_constrained.py`): accelerations and contact forces ≤ 1e-9 relative.

#![allow(clippy::needless_range_loop)] // index notation of the equations

mod common;
use exodyn_dynamics::*;
use exodyn_model::{
    ConstraintSetSpec, ConstraintSpec, FootContact, FrameKind, JointKind, JointSpec, Mat3,
    ModelSpec, PointSpec, Pose, Vec3, samples,
};

const G: f64 = 9.81;
const M: f64 = 2.0;
const LC: f64 = 0.7;
const IZ: f64 = 0.05;

/// One body on a planar joint; centre of mass at (0, −LC) of its frame, the pin at its origin.
fn free_body() -> exodyn_model::Model {
    let mut s = ModelSpec::new("free_body", Vec3::new(0.0, -G, 0.0));
    s.segment(
        "body",
        None,
        JointSpec::new("base", JointKind::Planar),
        M,
        Vec3::new(0.0, -LC, 0.0),
        Mat3::from_diagonal(&Vec3::new(IZ, 0.01, IZ)),
    );
    s.frame("pin", "body", Vec3::zeros(), FrameKind::Contact);
    s.compile().unwrap()
}

fn pin_set(model: &exodyn_model::Model) -> ConstraintSet {
    let spec = ConstraintSetSpec::new("pin").with(ConstraintSpec::Point {
        point: PointSpec::Frame("pin".into()),
        axes: [true, true, false],
        anchor: Some(Vec3::zeros()),
    });
    ConstraintSet::from_spec(model, &spec).unwrap()
}

#[test]
fn pinned_free_body_is_a_pendulum() {
    let model = free_body();
    let set = pin_set(&model);
    let mut ws = Workspace::new(&model);
    let mut cws = ConstraintWorkspace::new(&model, &set);
    for &(th, w) in &[(0.3, 0.0), (-1.1, 2.0), (2.5, -1.3)] {
        // on the pin: x = y = 0; body-frame base velocity 0 at the pin
        let q = [0.0, 0.0, th];
        let v = [0.0, 0.0, w];
        constrained_forward_dynamics(
            &model,
            &mut ws,
            &mut cws,
            &set,
            &q,
            &v,
            &[0.0; 3],
            Baumgarte::NONE,
        )
        .unwrap();
        let expected = -M * G * LC * th.sin() / (IZ + M * LC * LC);
        let a = cws.acceleration()[2];
        assert!((a - expected).abs() < 1e-12 * (1.0 + expected.abs()), "θ̈ {a} vs {expected}");
        // pin force F = m a_c − m g, a_c = lc θ̈ (cos, sin) + lc θ̇² (−sin, cos)
        let ac = [LC * (a * th.cos() - w * w * th.sin()), LC * (a * th.sin() + w * w * th.cos())];
        let f = [M * ac[0], M * ac[1] + M * G];
        for k in 0..2 {
            assert!((cws.lambda()[k] - f[k]).abs() < 1e-11 * (1.0 + f[k].abs()), "λ{k}");
        }
        // the hinge torque of the same motion is 0 and the pin force the same (determinate)
        let acc = cws.acceleration().to_vec();
        constrained_inverse_dynamics(
            &model,
            &mut ws,
            &mut cws,
            &set,
            (&q, &v, &acc),
            &[false, false, true],
            Resolution::Exact,
        )
        .unwrap();
        assert!(cws.tau()[2].abs() < 1e-10);
        for k in 0..2 {
            assert!((cws.lambda()[k] - f[k]).abs() < 1e-10 * (1.0 + f[k].abs()));
        }
    }
}

/// Planar floating base + two links; the tip can be put on the ground (2 rows), the base's
/// orientation held (1 row).
fn floating_chain() -> exodyn_model::Model {
    let mut s = ModelSpec::new("floating_chain", Vec3::new(0.0, -G, 0.0));
    let i = |m: f64| Mat3::from_diagonal(&Vec3::new(0.1 * m, 0.01 * m, 0.1 * m));
    s.segment(
        "base",
        None,
        JointSpec::new("root", JointKind::Planar),
        5.0,
        Vec3::new(0.05, 0.1, 0.0),
        i(5.0),
    );
    s.segment(
        "l1",
        Some("base"),
        JointSpec::new("j1", JointKind::revolute_z()),
        2.0,
        Vec3::new(0.0, -0.2, 0.0),
        i(2.0),
    );
    s.segment(
        "l2",
        Some("l1"),
        JointSpec::new("j2", JointKind::revolute_z())
            .at(Pose::from_translation(Vec3::new(0.0, -0.45, 0.0))),
        1.5,
        Vec3::new(0.0, -0.2, 0.0),
        i(1.5),
    );
    s.frame("tip", "l2", Vec3::new(0.0, -0.4, 0.0), FrameKind::Contact);
    s.compile().unwrap()
}

fn chain_set(model: &exodyn_model::Model, orientation: bool) -> ConstraintSet {
    let mut spec = ConstraintSetSpec::new("tip_on_ground").with(ConstraintSpec::Point {
        point: PointSpec::Frame("tip".into()),
        axes: [true, true, false],
        anchor: None,
    });
    if orientation {
        spec = spec.with(ConstraintSpec::Orientation {
            segment: "base".into(),
            axes: [false, false, true],
            angle_z: None,
        });
    }
    ConstraintSet::from_spec(model, &spec).unwrap()
}

#[test]
fn kkt_forward_and_constrained_inverse_dynamics_round_trip() {
    let model = floating_chain();
    let actuated = [false, false, false, true, true];
    let mut rng = common::Gen::new(11);
    for orientation in [true, false] {
        let set = chain_set(&model, orientation);
        let mut ws = Workspace::new(&model);
        let mut cws = ConstraintWorkspace::new(&model, &set);
        for _ in 0..10 {
            let q: Vec<f64> = (0..5).map(|_| rng.uniform(-1.0, 1.0)).collect();
            let v: Vec<f64> = (0..5).map(|_| rng.uniform(-2.0, 2.0)).collect();
            let mut tau = [0.0; 5];
            tau[3] = rng.uniform(-20.0, 20.0);
            tau[4] = rng.uniform(-20.0, 20.0);
            constrained_forward_dynamics(
                &model,
                &mut ws,
                &mut cws,
                &set,
                &q,
                &v,
                &tau,
                Baumgarte::NONE,
            )
            .unwrap();
            let (a, lam) = (cws.acceleration().to_vec(), cws.lambda().to_vec());
            // constraint acceleration J a + J̇ v = 0
            for r in 0..set.rows() {
                let ja: f64 = (0..5).map(|k| cws.jacobian()[(r, k)] * a[k]).sum();
                assert!((ja + cws.jdot_v()[r]).abs() < 1e-10);
            }
            if orientation {
                // 2 actuated + 3 rows = 5 DOFs: determinate
                constrained_inverse_dynamics(
                    &model,
                    &mut ws,
                    &mut cws,
                    &set,
                    (&q, &v, &a),
                    &actuated,
                    Resolution::Exact,
                )
                .unwrap();
                for k in 0..5 {
                    assert!((cws.tau()[k] - tau[k]).abs() < 1e-9 * (1.0 + tau[k].abs()), "τ{k}");
                }
                for r in 0..3 {
                    assert!((cws.lambda()[r] - lam[r]).abs() < 1e-9 * (1.0 + lam[r].abs()), "λ{r}");
                }
            } else {
                // all DOFs actuated + 2 rows: indeterminate
                let all = [true; 5];
                let e = constrained_inverse_dynamics(
                    &model,
                    &mut ws,
                    &mut cws,
                    &set,
                    (&q, &v, &a),
                    &all,
                    Resolution::Exact,
                )
                .unwrap_err();
                assert!(
                    matches!(e, DynamicsError::Indeterminate { unknowns: 7, equations: 5, .. }),
                    "{e}"
                );
                // measured forces: exact torques, zero residual
                constrained_inverse_dynamics(
                    &model,
                    &mut ws,
                    &mut cws,
                    &set,
                    (&q, &v, &a),
                    &actuated,
                    Resolution::Measured(&lam),
                )
                .unwrap();
                for k in 0..5 {
                    assert!((cws.tau()[k] - tau[k]).abs() < 1e-9 * (1.0 + tau[k].abs()));
                    assert!(cws.residual()[k].abs() < 1e-9 * (1.0 + tau[k].abs()));
                }
                // a consistent target for λ (the true forces) with free torques: recovered exactly
                let (wt, tg) = (
                    [1e-12, 1e-12, 1e-12, 1e-12, 1e-12, 1.0, 1.0],
                    [0.0, 0.0, 0.0, 0.0, 0.0, lam[0], lam[1]],
                );
                constrained_inverse_dynamics(
                    &model,
                    &mut ws,
                    &mut cws,
                    &set,
                    (&q, &v, &a),
                    &all,
                    Resolution::WeightedTarget { weights: &wt, target: &tg },
                )
                .unwrap();
                for k in 0..5 {
                    assert!(
                        (cws.tau()[k] - tau[k]).abs() < 1e-8 * (1.0 + tau[k].abs()),
                        "target τ{k}"
                    );
                }
                // least-norm and weighted: the equations hold
                let w = [1.0, 2.0, 3.0, 4.0, 5.0, 0.1, 0.1];
                let target = [0.0, 0.0, 0.0, 0.0, 0.0, lam[0] + 3.0, lam[1] - 2.0];
                for res in [
                    Resolution::LeastNorm,
                    Resolution::Weighted(&w),
                    Resolution::WeightedTarget { weights: &w, target: &target },
                ] {
                    constrained_inverse_dynamics(
                        &model,
                        &mut ws,
                        &mut cws,
                        &set,
                        (&q, &v, &a),
                        &all,
                        res,
                    )
                    .unwrap();
                    let (t, l) = (cws.tau().to_vec(), cws.lambda().to_vec());
                    let b = rnea(&model, &mut ws, &q, &v, &a, None).unwrap().to_vec();
                    set.evaluate(&model, &mut ws, &mut cws, &q, &v).unwrap();
                    for k in 0..5 {
                        let jl: f64 = (0..2).map(|r| cws.jacobian()[(r, k)] * l[r]).sum();
                        assert!(
                            (t[k] + jl - b[k]).abs() < 1e-9 * (1.0 + b[k].abs()),
                            "{res:?} row {k}"
                        );
                    }
                }
            }
        }
    }
}

/// RK4 on the constrained dynamics (q̇ from the configuration derivative).
fn simulate(
    model: &exodyn_model::Model,
    set: &ConstraintSet,
    q: &mut [f64],
    v: &mut [f64],
    gains: Baumgarte,
    t_end: f64,
    dt: f64,
) -> f64 {
    let (nq, nv) = (model.nq(), model.nv());
    let mut ws = Workspace::new(model);
    let mut cws = ConstraintWorkspace::new(model, set);
    let tau = vec![0.0; nv];
    let mut worst = 0.0f64;
    let steps = (t_end / dt).round() as usize;
    let mut f = |q: &[f64], v: &[f64], qd: &mut [f64], vd: &mut [f64]| {
        configuration_derivative(model, q, v, qd).unwrap();
        constrained_forward_dynamics(model, &mut ws, &mut cws, set, q, v, &tau, gains).unwrap();
        vd.copy_from_slice(cws.acceleration());
    };
    let (mut kq, mut kv) = (vec![vec![0.0; nq]; 4], vec![vec![0.0; nv]; 4]);
    let (mut qs, mut vs) = (vec![0.0; nq], vec![0.0; nv]);
    let mut ws2 = Workspace::new(model);
    let mut cws2 = ConstraintWorkspace::new(model, set);
    for _ in 0..steps {
        for s in 0..4 {
            let c = [0.0, 0.5, 0.5, 1.0][s] * dt;
            for k in 0..nq {
                qs[k] = q[k] + if s > 0 { c * kq[s - 1][k] } else { 0.0 };
            }
            for k in 0..nv {
                vs[k] = v[k] + if s > 0 { c * kv[s - 1][k] } else { 0.0 };
            }
            let (a, b) = (&mut kq[s], &mut kv[s]);
            f(&qs, &vs, a, b);
        }
        for k in 0..nq {
            q[k] += dt / 6.0 * (kq[0][k] + 2.0 * kq[1][k] + 2.0 * kq[2][k] + kq[3][k]);
        }
        for k in 0..nv {
            v[k] += dt / 6.0 * (kv[0][k] + 2.0 * kv[1][k] + 2.0 * kv[2][k] + kv[3][k]);
        }
        set.evaluate(model, &mut ws2, &mut cws2, q, v).unwrap();
        worst = cws2.phi().iter().fold(worst, |w, p| w.max(p.abs()));
    }
    worst
}

#[test]
fn drift_stays_bounded_over_ten_seconds() {
    let model = free_body();
    let set = pin_set(&model);
    let (mut q, mut v) = ([0.0, 0.0, 1.2], [0.0, 0.0, 0.5]);
    let stabilised =
        simulate(&model, &set, &mut q, &mut v, Baumgarte { alpha: 20.0, beta: 20.0 }, 10.0, 1e-3);
    eprintln!("pinned body, 10 s RK4 dt 1 ms, Baumgarte 20/s: max |φ| = {stabilised:.2e} m");
    assert!(stabilised < 1e-8, "drift {stabilised}");
    // the energy of the pendulum is conserved (holonomic, workless constraint)
    let e = |q: &[f64], v: &[f64]| 0.5 * (IZ + M * LC * LC) * v[2] * v[2] - M * G * LC * q[2].cos();
    let e0 = e(&[0.0, 0.0, 1.2], &[0.0, 0.0, 0.5]);
    assert!((e(&q, &v) - e0).abs() < 1e-6 * e0.abs(), "energy {} vs {e0}", e(&q, &v));
    // the tip-on-ground chain (a closed loop with the floating base) from a consistent state
    let model = floating_chain();
    let mut set = chain_set(&model, false);
    let mut q = vec![0.1, -0.2, 0.3, 0.4, -0.5];
    let mut v = vec![0.3, -0.2, 0.5, 1.0, -1.0];
    let mut ws = Workspace::new(&model);
    set.anchor_at(&model, &mut ws, &q).unwrap();
    let mut cws = ConstraintWorkspace::new(&model, &set);
    // make v consistent: project v only (q is on the manifold by anchoring)
    project_state(&model, &mut ws, &mut cws, &set, &mut q, &mut v, 1e-13, 5).unwrap();
    let drift =
        simulate(&model, &set, &mut q, &mut v, Baumgarte { alpha: 20.0, beta: 20.0 }, 10.0, 1e-3);
    eprintln!("floating chain, tip on the ground, 10 s: max |φ| = {drift:.2e} m");
    assert!(drift < 1e-7, "drift {drift}");
}

#[test]
fn coupling_and_loop_closure_hold_their_equations() {
    // a q1 − b q2 = c on the double pendulum: 2 a1 = a2·(b/a) …
    let model = samples::double_pendulum();
    let spec = ConstraintSetSpec::new("c").with(ConstraintSpec::Coupling {
        qi: "shoulder".into(),
        qj: "elbow".into(),
        a: 2.0,
        b: 0.5,
        c: 0.1,
    });
    let set = ConstraintSet::from_spec(&model, &spec).unwrap();
    let mut ws = Workspace::new(&model);
    let mut cws = ConstraintWorkspace::new(&model, &set);
    let (q, v) = ([0.3, 1.0], [0.2, 0.8]);
    constrained_forward_dynamics(
        &model,
        &mut ws,
        &mut cws,
        &set,
        &q,
        &v,
        &[1.0, -2.0],
        Baumgarte::NONE,
    )
    .unwrap();
    let a = cws.acceleration();
    assert!((2.0 * a[0] - 0.5 * a[1]).abs() < 1e-12);
    assert!((cws.phi()[0] - (2.0 * 0.3 - 0.5 * 1.0 - 0.1)).abs() < 1e-15);
    // the coupling force is (a λ, −b λ) and the unconstrained dynamics + it gives a
    let lam = cws.lambda()[0];
    let tau = [1.0 + 2.0 * lam, -2.0 - 0.5 * lam];
    let free = aba(&model, &mut ws, &q, &v, &tau, None).unwrap();
    assert!((free[0] - a[0]).abs() < 1e-10 && (free[1] - a[1]).abs() < 1e-10);

    // loop: the floating chain's tip joined to its own base point — φ̈ = J a + J̇ v by
    // finite differences of φ along a smooth path
    let model = floating_chain();
    let spec = ConstraintSetSpec::new("loop").with(ConstraintSpec::Loop {
        a: PointSpec::Frame("tip".into()),
        b: PointSpec::OnSegment { segment: "base".into(), point: Vec3::new(0.3, -0.5, 0.0) },
        axes: [true, true, false],
    });
    let set = ConstraintSet::from_spec(&model, &spec).unwrap();
    let mut cws = ConstraintWorkspace::new(&model, &set);
    let mut ws = Workspace::new(&model);
    let path = |t: f64| -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let q0 = [0.1, 0.2, 0.3, -0.4, 0.9];
        let w = [0.5, -0.3, 0.7, 1.1, -0.6];
        let q: Vec<f64> = (0..5).map(|k| q0[k] + (w[k] * t).sin()).collect();
        let qd: Vec<f64> = (0..5).map(|k| w[k] * (w[k] * t).cos()).collect();
        let qdd: Vec<f64> = (0..5).map(|k| -w[k] * w[k] * (w[k] * t).sin()).collect();
        (q, qd, qdd)
    };
    // the planar joint's DOF velocities are q̇ (world-frame translation rates)
    let h = 1e-4;
    let phi = |t: f64, ws: &mut Workspace, cws: &mut ConstraintWorkspace| -> Vec<f64> {
        let (q, _, _) = path(t);
        set.evaluate(&model, ws, cws, &q, &[0.0; 5]).unwrap();
        cws.phi().to_vec()
    };
    let t = 0.37;
    let (p0, pp, pm) =
        (phi(t, &mut ws, &mut cws), phi(t + h, &mut ws, &mut cws), phi(t - h, &mut ws, &mut cws));
    let (q, v, a) = path(t);
    set.evaluate(&model, &mut ws, &mut cws, &q, &v).unwrap();
    for r in 0..2 {
        let fd = (pp[r] - 2.0 * p0[r] + pm[r]) / (h * h);
        let an: f64 = (0..5).map(|k| cws.jacobian()[(r, k)] * a[k]).sum::<f64>() + cws.jdot_v()[r];
        assert!((fd - an).abs() < 1e-5 * (1.0 + an.abs()), "row {r}: φ̈ {fd} vs J a + J̇ v {an}");
    }
}

#[test]
fn constraint_sets_read_from_toml_and_bad_names_are_errors() {
    let text = r#"
name = "two"
[[segment]]
name = "foot"
mass = 1.0
inertia = [0.01, 0.01, 0.01]
joint = { name = "base", type = "planar" }
[[frame]]
name = "heel"
segment = "foot"
position = [0.0, 0.0, 0.0]
[[frame]]
name = "toe"
segment = "foot"
position = [0.2, 0.0, 0.0]
[[constraint_set]]
name = "flat"
[[constraint_set.constraint]]
type = "foot"
segment = "foot"
heel = "heel"
toe = "toe"
contact = "flat"
[[constraint_set]]
name = "toe"
[[constraint_set.constraint]]
type = "point"
point = { segment = "foot", point = [0.2, 0.0, 0.0] }
axes = ["x", "y"]
"#;
    let file = exodyn_model::format::toml::parse(text, std::path::Path::new("two.toml")).unwrap();
    let model = file.spec.compile().unwrap();
    assert_eq!(file.spec.constraint_sets.len(), 2);
    let flat = ConstraintSet::from_spec(&model, &file.spec.constraint_sets[0]).unwrap();
    assert_eq!(flat.labels(), ["foot heel x", "foot heel y", "foot rot z"]);
    assert!(matches!(
        &file.spec.constraint_sets[0].constraints[0],
        ConstraintSpec::Foot { contact: FootContact::Flat, .. }
    ));
    let toe = ConstraintSet::from_spec(&model, &file.spec.constraint_sets[1]).unwrap();
    assert_eq!(toe.rows(), 2);
    // a flat foot on a free body is determinate: λ = the weight and no moment
    let mut ws = Workspace::new(&model);
    let mut cws = ConstraintWorkspace::new(&model, &flat);
    constrained_inverse_dynamics(
        &model,
        &mut ws,
        &mut cws,
        &flat,
        (&[0.0; 3], &[0.0; 3], &[0.0; 3]),
        &[false; 3],
        Resolution::Exact,
    )
    .unwrap();
    let w = exodyn_model::format::toml::DEFAULT_GRAVITY[1].abs();
    assert!((cws.lambda()[1] - w).abs() < 1e-12 && cws.lambda()[0].abs() < 1e-12);
    // the weight acts at the centre of mass (origin): no couple needed
    assert!(cws.lambda()[2].abs() < 1e-12);
    let bad = text.replace("heel = \"heel\"", "heel = \"heal\"");
    let file = exodyn_model::format::toml::parse(&bad, std::path::Path::new("two.toml")).unwrap();
    let e =
        ConstraintSet::from_spec(&model, &file.spec.constraint_sets[0]).unwrap_err().to_string();
    assert!(e.contains("flat") && e.contains("heal"), "{e}");
    let bad = text.replace("contact = \"flat\"", "contact = \"ball\"");
    let e = exodyn_model::format::toml::parse(&bad, std::path::Path::new("two.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("two.toml") && e.contains("ball"), "{e}");
}

#[test]
fn constrained_dynamics_matches_pinocchio() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/pinocchio_constrained.json");
    let reference: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let model = samples::spatial21();
    let last = exodyn_model::SegmentId(model.n_segments() - 1);
    let seg_name = model.segments()[last.0].name.clone();
    let point = Vec3::new(0.4, 0.0, 0.0);
    let vecf = |v: &serde_json::Value| -> Vec<f64> {
        v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
    };
    let mut worst = 0.0f64;
    for (case, orientation) in [("point", false), ("frame", true)] {
        let mut spec = ConstraintSetSpec::new(case).with(ConstraintSpec::Point {
            point: PointSpec::OnSegment { segment: seg_name.clone(), point },
            axes: [true; 3],
            anchor: None,
        });
        if orientation {
            spec = spec.with(ConstraintSpec::Orientation {
                segment: seg_name.clone(),
                axes: [true; 3],
                angle_z: None,
            });
        }
        let set = ConstraintSet::from_spec(&model, &spec).unwrap();
        let mut ws = Workspace::new(&model);
        let mut cws = ConstraintWorkspace::new(&model, &set);
        let states = reference["cases"][case].as_array().unwrap();
        assert_eq!(states.len(), 4);
        for s in states {
            let (q, v, tau) = (vecf(&s["q"]), vecf(&s["v"]), vecf(&s["tau"]));
            let (ddq, lam) = (vecf(&s["ddq"]), vecf(&s["lambda"]));
            constrained_forward_dynamics(
                &model,
                &mut ws,
                &mut cws,
                &set,
                &q,
                &v,
                &tau,
                Baumgarte::NONE,
            )
            .unwrap();
            let scale_a = ddq.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for k in 0..model.nv() {
                let e = (cws.acceleration()[k] - ddq[k]).abs() / scale_a;
                worst = worst.max(e);
                assert!(
                    e < 1e-9,
                    "{case}: ddq[{k}] {} vs Pinocchio {}",
                    cws.acceleration()[k],
                    ddq[k]
                );
            }
            let scale_l = lam.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for r in 0..set.rows() {
                let e = (cws.lambda()[r] - lam[r]).abs() / scale_l;
                worst = worst.max(e);
                assert!(e < 1e-9, "{case}: λ[{r}] {} vs Pinocchio {}", cws.lambda()[r], lam[r]);
            }
        }
    }
    eprintln!("constrained dynamics vs Pinocchio: worst relative difference {worst:.2e}");
}

/// `regressor_times` (used for the exact Eq. 8 sensitivities under constraints) is the
/// regressor times the directions.
#[test]
fn regressor_times_equals_the_regressor_times_directions() {
    let model = samples::seven_segment();
    let mut ws = Workspace::new(&model);
    let mut rng = common::Gen::new(5);
    let n = model.nv();
    let q: Vec<f64> = (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect();
    let v: Vec<f64> = (0..n).map(|_| rng.uniform(-2.0, 2.0)).collect();
    let a: Vec<f64> = (0..n).map(|_| rng.uniform(-5.0, 5.0)).collect();
    let dirs: Vec<Vec<(usize, [f64; 10])>> = (0..3)
        .map(|g| {
            (0..2).map(|s| (g + 2 * s, std::array::from_fn(|_| rng.uniform(-1.0, 1.0)))).collect()
        })
        .collect();
    let mut out = vec![0.0; 3 * n];
    regressor_times(&model, &mut ws, &q, &v, &a, &dirs, &mut out).unwrap();
    let y = regressor(&model, &mut ws, &q, &v, &a).unwrap().clone();
    for (g, dir) in dirs.iter().enumerate() {
        for k in 0..n {
            let e: f64 = dir
                .iter()
                .map(|(s, d)| (0..10).map(|p| y[(k, 10 * s + p)] * d[p]).sum::<f64>())
                .sum();
            assert!((out[g * n + k] - e).abs() < 1e-10 * (1.0 + e.abs()), "direction {g} DOF {k}");
        }
    }
}
