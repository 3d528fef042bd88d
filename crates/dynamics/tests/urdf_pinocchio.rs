//! A URDF read by exodyn has the same inverse dynamics as the same file read by Pinocchio.
//!
//! `tests/data/leg.urdf` (floating base, revolute, continuous, prismatic and fixed joints,
//! inertial frames turned by rpy) and `tests/data/leg_pinocchio.json`, made once by
//! `tests/data/make_urdf_pinocchio.py` with Pinocchio 4.1.0: eight random states with their
//! joint torques, stored per joint in exodyn's coordinates.

use exodyn_dynamics::{Workspace, rnea};
use std::path::Path;

#[test]
fn urdf_leg_rnea_matches_pinocchio() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let model = exodyn_model::load(&dir.join("leg.urdf")).unwrap().spec.compile().unwrap();
    let text = std::fs::read_to_string(dir.join("leg_pinocchio.json")).unwrap();
    let reference: serde_json::Value = serde_json::from_str(&text).unwrap();
    let states = reference["states"].as_array().unwrap();
    assert_eq!(states.len(), 8);
    let mut ws = Workspace::new(&model);
    let (mut q, mut v, mut a) =
        (vec![0.0; model.nq()], vec![0.0; model.nv()], vec![0.0; model.nv()]);
    let mut worst = 0.0f64;
    for state in states {
        let joints = state.as_object().unwrap();
        // Every moving joint of the model is in the reference, and nothing else is.
        let moving: Vec<_> = model.joints().iter().filter(|j| j.nv > 0).collect();
        assert_eq!(moving.len(), joints.len());
        let get = |name: &str, key: &str| -> Vec<f64> {
            joints[name][key].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
        };
        for j in &moving {
            q[j.q_offset..j.q_offset + j.nq].copy_from_slice(&get(&j.name, "q"));
            v[j.v_offset..j.v_offset + j.nv].copy_from_slice(&get(&j.name, "v"));
            a[j.v_offset..j.v_offset + j.nv].copy_from_slice(&get(&j.name, "a"));
        }
        let tau = rnea(&model, &mut ws, &q, &v, &a, None).unwrap();
        for j in &moving {
            let expected = get(&j.name, "tau");
            for (k, e) in expected.iter().enumerate() {
                let got = tau[j.v_offset + k];
                let err = (got - e).abs() / (1.0 + e.abs());
                worst = worst.max(err);
                assert!(err < 1e-9, "joint {} dof {k}: exodyn {got}, Pinocchio {e}", j.name);
            }
        }
    }
    eprintln!("worst relative difference to Pinocchio: {worst:.2e}");
}
