//! Joint reactions (`joint_reactions`) against two peers and against each link's momentum
//! balance.
//!
//! - Pinocchio 4.1.0's `data.f` after `rnea` on three random URDF trees
//!   (`tests/data/pinocchio_reactions.json`, made by `tests/data/make_pinocchio_reactions.py`).
//! - OpenSim 4.6's JointReaction analysis on gait2354 (`tests/data/opensim_joint_reaction.json`,
//!   made by `tests/data/make_opensim_joint_reaction.py`): on the child expressed in ground and in
//!   the child body, and on the parent expressed in the parent body.
//! - Newton–Euler balance of every link: the joint's reaction, minus its children's, plus gravity
//!   and the external load equals m a_G (a_G from `link_kinematics`, i.e. from `fk`, which knows
//!   nothing of forces), and the moments about G equal I_G α + ω × I_G ω.

use exodyn_dynamics::{
    Force, LinkState, ReactionFrame, Vec3, Workspace, joint_reactions, link_kinematics, rnea,
};
use exodyn_model::Model;
use std::path::Path;

fn fixture(name: &str) -> serde_json::Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name);
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

#[test]
fn reactions_match_pinocchio_data_f_on_random_urdf_trees() {
    let fx = fixture("pinocchio_reactions.json");
    let mut worst = 0.0f64;
    let mut compared = 0;
    for (t, tree) in fx["trees"].as_array().unwrap().iter().enumerate() {
        let urdf = tree["urdf"].as_str().unwrap();
        let file =
            exodyn_model::format::urdf::parse(urdf, Path::new(&format!("tree{t}.urdf"))).unwrap();
        let model = file.spec.compile().unwrap();
        let g = floats(&tree["gravity"]);
        assert!((model.gravity() - Vec3::new(g[0], g[1], g[2])).norm() < 1e-12);
        let mut ws = Workspace::new(&model);
        let (mut q, mut v, mut a) =
            (model.neutral_q(), vec![0.0; model.nv()], vec![0.0; model.nv()]);
        for state in tree["states"].as_array().unwrap() {
            let joints = state.as_object().unwrap();
            let moving: Vec<_> = model.joints().iter().filter(|j| j.nv > 0).collect();
            assert_eq!(moving.len(), joints.len(), "tree {t}: moving joints");
            for j in &moving {
                let r = &joints[&j.name];
                q[j.q_offset..j.q_offset + j.nq].copy_from_slice(&floats(&r["q"]));
                v[j.v_offset..j.v_offset + j.nv].copy_from_slice(&floats(&r["v"]));
                a[j.v_offset..j.v_offset + j.nv].copy_from_slice(&floats(&r["a"]));
            }
            let f = joint_reactions(&model, &mut ws, &q, &v, &a, None, ReactionFrame::Child)
                .unwrap()
                .to_vec();
            for (i, j) in model.joints().iter().enumerate() {
                if j.nv == 0 {
                    continue;
                }
                let e = floats(&joints[&j.name]["f"]);
                let got = [f[i].lin.x, f[i].lin.y, f[i].lin.z, f[i].ang.x, f[i].ang.y, f[i].ang.z];
                for k in 0..6 {
                    let err = (got[k] - e[k]).abs() / (1.0 + e[k].abs());
                    worst = worst.max(err);
                    assert!(
                        err < 1e-9,
                        "tree {t} joint {} component {k}: exodyn {} Pinocchio {}",
                        j.name,
                        got[k],
                        e[k]
                    );
                }
                compared += 1;
            }
        }
    }
    assert!(compared >= 80, "compared only {compared} joint reactions");
    eprintln!("{compared} reactions; worst relative difference to Pinocchio: {worst:.2e}");
}

/// `[fx fy fz mx my mz]` of an OpenSim row (`case[key][joint]`).
fn opensim_wrench(case: &serde_json::Value, key: &str, joint: &str) -> ([f64; 6], Vec3) {
    let r = &case[key][joint];
    let g = |c: &str| r[c].as_f64().unwrap_or_else(|| panic!("{key} {joint} lacks {c}"));
    ([g("fx"), g("fy"), g("fz"), g("mx"), g("my"), g("mz")], Vec3::new(g("px"), g("py"), g("pz")))
}

fn components(f: &Force) -> [f64; 6] {
    [f.lin.x, f.lin.y, f.lin.z, f.ang.x, f.ang.y, f.ang.z]
}

/// Relative difference of two wrenches, on the scale of the larger force or moment norm (a
/// component near zero is compared on its wrench's scale, not on its own).
fn wrench_error(got: &[f64; 6], want: &[f64; 6]) -> f64 {
    let n = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>().sqrt();
    let fs = n(&want[..3]).max(1.0);
    let ms = n(&want[3..]).max(1.0);
    (0..6).map(|k| (got[k] - want[k]).abs() / if k < 3 { fs } else { ms }).fold(0.0, f64::max)
}

#[test]
fn reactions_match_opensim_joint_reaction_on_gait2354() {
    let fx = fixture("opensim_joint_reaction.json");
    let Some(path) = exodyn_testdata::require(fx["model"].as_str().unwrap()) else { return };
    let m = exodyn_model::osim::read(&path).unwrap();
    let model = m.spec.compile().unwrap();
    let mut ws = Workspace::new(&model);
    let mut worst = [0.0f64; 3];
    let mut n_joints = 0;
    for (k, case) in fx["cases"].as_array().unwrap().iter().enumerate() {
        let mut q = model.neutral_q();
        let mut v = vec![0.0; model.nv()];
        let mut a = vec![0.0; model.nv()];
        for c in &m.coordinates {
            let d = model.dof_id(&c.name).unwrap().index();
            q[model.q_index(&c.name).unwrap()] = case["q"][&c.name].as_f64().unwrap();
            v[d] = case["u"][&c.name].as_f64().unwrap();
            a[d] = case["udot"][&c.name].as_f64().unwrap();
        }
        // the accelerations OpenSim's forward dynamics saw are the ones given
        for c in &m.coordinates {
            let (u1, u2) = (case["udot"][&c.name].as_f64(), case["udot_check"][&c.name].as_f64());
            assert!((u1.unwrap() - u2.unwrap()).abs() < 1e-9, "case {k} {}", c.name);
        }
        let world = joint_reactions(&model, &mut ws, &q, &v, &a, None, ReactionFrame::World)
            .unwrap()
            .to_vec();
        let poses = ws.pose_world().to_vec();
        let child = joint_reactions(&model, &mut ws, &q, &v, &a, None, ReactionFrame::Child)
            .unwrap()
            .to_vec();
        let parent = joint_reactions(&model, &mut ws, &q, &v, &a, None, ReactionFrame::Parent)
            .unwrap()
            .to_vec();
        let joints = case["child_in_ground"].as_object().unwrap();
        assert_eq!(joints.len(), model.joints().len(), "every joint is reported by OpenSim");
        for (i, j) in model.joints().iter().enumerate() {
            let seg = &model.segments()[i];
            // (a) on the child, in ground, at the child frame origin: exodyn's world frame
            let (want, p) = opensim_wrench(case, "child_in_ground", &j.name);
            assert!((p - poses[i].trans).norm() < 1e-12, "{}: OpenSim's point", j.name);
            let e = wrench_error(&components(&world[i]), &want);
            worst[0] = worst[0].max(e);
            assert!(e < 1e-6, "case {k} {} in ground: {:?} vs {want:?}", j.name, world[i]);
            // (b) on the child, in the child body frame (OpenSim's body frame is the spec
            // segment frame, at body_to_segment in exodyn's body frame = joint child frame)
            let (want, _) = opensim_wrench(case, "child_in_child", &j.name);
            let r = seg.body_to_segment.rot;
            let f = Force { ang: r.apply_inv(&child[i].ang), lin: r.apply_inv(&child[i].lin) };
            let e = wrench_error(&components(&f), &want);
            worst[1] = worst[1].max(e);
            assert!(e < 1e-6, "case {k} {} in child: {f:?} vs {want:?}", j.name);
            // (c) on the parent at the joint's parent frame origin P, in the parent body frame:
            // −f shifted from the child origin O to P, from exodyn's parent-frame reaction
            let (want, _) = opensim_wrench(case, "parent_in_parent", &j.name);
            let xp = j.placement.trans; // P in the parent body frame
            let o = ws.pose_parent()[i].trans; // O in the parent body frame
            let lin = -parent[i].lin;
            let ang = -parent[i].ang + (o - xp).cross(&lin);
            let rp = match seg.parent {
                Some(pid) => model.segments()[pid.0].body_to_segment.rot,
                None => exodyn_model::Rot3::identity(),
            };
            let f = Force { ang: rp.apply_inv(&ang), lin: rp.apply_inv(&lin) };
            let e = wrench_error(&components(&f), &want);
            worst[2] = worst[2].max(e);
            assert!(e < 1e-6, "case {k} {} on parent: {f:?} vs {want:?}", j.name);
            n_joints += 1;
        }
    }
    eprintln!(
        "{n_joints} joint reactions vs OpenSim JointReaction: worst relative difference {:.2e} (child in ground), {:.2e} (child in child), {:.2e} (parent in parent)",
        worst[0], worst[1], worst[2]
    );
}

/// Every link's Newton–Euler balance closes: Σ F = m a_G and Σ M_G = I_G α + ω × I_G ω.
fn check_momentum_balance(model: &Model, seed: u64) -> f64 {
    let mut ws = Workspace::new(model);
    let mut links = vec![LinkState::zero(); model.n_segments()];
    let mut rng = seed;
    let mut next = || {
        // xorshift64*, uniform in (−1, 1)
        rng ^= rng >> 12;
        rng ^= rng << 25;
        rng ^= rng >> 27;
        (rng.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    };
    let mut worst = 0.0f64;
    for _ in 0..5 {
        let mut q: Vec<f64> = (0..model.nq()).map(|_| next()).collect();
        model.normalize_q(&mut q);
        let v: Vec<f64> = (0..model.nv()).map(|_| 2.0 * next()).collect();
        let a: Vec<f64> = (0..model.nv()).map(|_| 5.0 * next()).collect();
        // an external load on every link: a force at a point plus a couple (world)
        let fext: Vec<Force> = (0..model.n_segments())
            .map(|_| {
                let f = Vec3::new(50.0 * next(), 50.0 * next(), 50.0 * next());
                let p = Vec3::new(next(), next(), next());
                let mut w = Force::at_point(&f, &p);
                w.ang += Vec3::new(5.0 * next(), 5.0 * next(), 5.0 * next());
                w
            })
            .collect();
        let r = joint_reactions(model, &mut ws, &q, &v, &a, Some(&fext), ReactionFrame::World)
            .unwrap()
            .to_vec();
        let origins: Vec<Vec3> = ws.pose_world().iter().map(|p| p.trans).collect();
        link_kinematics(model, &mut ws, &q, &v, &a, &mut links).unwrap();
        let g = model.gravity();
        for (i, seg) in model.segments().iter().enumerate() {
            let l = &links[i];
            let m = seg.inertia.mass;
            // forces on link i: from its parent, minus what it passes to each child, gravity,
            // the external load; moments about G
            let mut f = r[i].lin + m * g + fext[i].lin;
            let mut mg =
                r[i].ang + (origins[i] - l.com).cross(&r[i].lin) + fext[i].moment_about(&l.com);
            for (c, s) in model.segments().iter().enumerate() {
                if s.parent.map(|p| p.0) == Some(i) {
                    f -= r[c].lin;
                    mg -= r[c].ang + (origins[c] - l.com).cross(&r[c].lin);
                }
            }
            let ef = (f - m * l.com_acc).norm();
            // I_G in world axes
            let rot = ws.pose_world()[i].rot.m;
            let ig = rot * seg.inertia.inertia_com() * rot.transpose();
            let dh = ig * l.alpha + l.omega.cross(&(ig * l.omega));
            let em = (mg - dh).norm();
            worst = worst.max(ef).max(em);
            assert!(ef < 1e-9, "{} link {}: Σ F − m a_G = {ef:.3e} N", model.name(), seg.name);
            assert!(
                em < 1e-9,
                "{} link {}: Σ M_G − dH_G/dt = {em:.3e} N m",
                model.name(),
                seg.name
            );
        }
    }
    worst
}

#[test]
fn momentum_balance_of_every_link_closes() {
    use exodyn_model::samples;
    for name in ["seven_segment", "lower_body_3d", "spatial21", "planar7", "balance_leg5"] {
        let Some(model) = samples::by_name(name) else { panic!("no sample {name}") };
        let worst = check_momentum_balance(&model, 0x9E37_79B9_7F4A_7C15);
        eprintln!("{name}: worst link momentum residual {worst:.2e} (N or N m)");
    }
}

#[test]
fn projection_on_the_motion_subspace_is_the_rnea_torque() {
    let model = exodyn_model::samples::by_name("lower_body_3d").unwrap();
    let mut ws = Workspace::new(&model);
    let mut q = model.neutral_q();
    for (k, x) in q.iter_mut().enumerate() {
        *x += 0.1 * (k as f64).sin();
    }
    model.normalize_q(&mut q);
    let v: Vec<f64> = (0..model.nv()).map(|k| (0.7 * k as f64).cos()).collect();
    let a: Vec<f64> = (0..model.nv()).map(|k| (1.3 * k as f64).sin()).collect();
    let tau = rnea(&model, &mut ws, &q, &v, &a, None).unwrap().to_vec();
    let reactions =
        joint_reactions(&model, &mut ws, &q, &v, &a, None, ReactionFrame::Child).unwrap().to_vec();
    // the joint's generalized forces are S_iᵀ f_i: the same as rnea's τ
    assert_eq!(ws.tau().len(), tau.len());
    for (x, y) in ws.tau().iter().zip(&tau) {
        assert!((x - y).abs() < 1e-10 * (1.0 + y.abs()));
    }
    // and the reaction is not just τ: a hinge carries forces too
    assert!(reactions.iter().any(|f| f.lin.norm() > 1.0));
}

#[test]
fn reactions_reject_wrong_sizes() {
    let model = exodyn_model::samples::by_name("planar7").unwrap();
    let mut ws = Workspace::new(&model);
    let q = vec![0.0; model.nq() + 1];
    let v = vec![0.0; model.nv()];
    let err = joint_reactions(&model, &mut ws, &q, &v, &v, None, ReactionFrame::World).unwrap_err();
    assert!(err.to_string().contains("`q`"), "{err}");
    let mut links = vec![LinkState::zero(); 1];
    let err = link_kinematics(&model, &mut ws, &v[..model.nq()], &v, &v, &mut links).unwrap_err();
    assert!(err.to_string().contains("link states"), "{err}");
}
