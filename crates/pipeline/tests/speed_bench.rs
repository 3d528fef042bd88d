//! `speed_bench::bench`: three timings per model in the order rnea, crba, aba, each with the
//! model's DOF count and a positive finite time; an unknown sample is a usage error.

use exodyn_pipeline::speed_bench::bench;

#[test]
fn three_positive_timings_per_model_and_unknown_names_refused() {
    let names = vec!["pendulum".to_string(), "planar7".to_string()];
    let rows = bench(&names, 3, 50).unwrap();
    assert_eq!(rows.len(), 6);
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r.model, names[k / 3]);
        assert_eq!(r.algorithm, ["rnea", "crba", "aba"][k % 3]);
        assert_eq!(r.dofs, exodyn_model::samples::by_name(&r.model).unwrap().nv());
        assert!(r.ns_per_call.is_finite() && r.ns_per_call > 0.0, "{r:?}");
    }
    let e = bench(&["nope".to_string()], 1, 1).err().unwrap();
    assert!(e.downcast_ref::<exodyn_pipeline::UsageError>().is_some(), "{e}");
}
