//! The dynamics demo's simulated swing: inverse dynamics (RNEA) of every written state gives
//! back the torques the simulation applied (forward and inverse dynamics are each other's
//! inverse), and the states CSV is a valid `dyn_table` input that says the same.

use exodyn_dynamics::{Workspace, rnea};
use exodyn_pipeline::demo_swing::swing_demo;

#[test]
fn the_swing_states_invert_to_the_applied_torques() {
    let d = swing_demo().unwrap();
    let model = exodyn_model::samples::seven_segment_swing();
    let nv = model.nv();
    let mut ws = Workspace::new(&model);
    let mut rows = 0;
    for line in d.csv.lines().skip(1) {
        let x: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        let (q, v, a, tau) =
            (&x[1..1 + nv], &x[1 + nv..1 + 2 * nv], &x[1 + 2 * nv..1 + 3 * nv], &x[1 + 3 * nv..]);
        let t = rnea(&model, &mut ws, q, v, a, None).unwrap();
        for k in 0..nv {
            assert!((t[k] - tau[k]).abs() < 1e-6 * (1.0 + tau[k].abs()), "{} vs {}", t[k], tau[k]);
        }
        rows += 1;
    }
    assert_eq!(rows, 51);
    assert!(d.summary.contains("reproduces the applied torques"));
}
