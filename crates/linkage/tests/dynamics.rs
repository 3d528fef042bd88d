//! Forward dynamics of the torque-driven crank: energy conservation and agreement with the
//! kinetostatics (inverse dynamics) of the same motion.

use exodyn_linkage::Analysis;
use exodyn_linkage::dynamics::simulate;
use exodyn_linkage::presets::{LegGeometry, LegMasses, seed003_leg, slider_crank};

#[test]
fn free_motion_conserves_energy() {
    // no drive torque: T + V is constant (RK4, 2000 steps of 1 ms)
    for spec in [
        seed003_leg(&LegGeometry::seed003(), LegMasses::default()).unwrap(),
        slider_crank(0.05, 0.2, 0.01, 0.0, 2.0).unwrap(),
    ] {
        let mech = spec.build().unwrap();
        let states = simulate(&mech, 0.0, 0.0, 3.0, 1e-3, 2000).unwrap();
        let mut an = Analysis::new(&mech).unwrap();
        let energy = |an: &mut Analysis, phi: f64, w: f64| {
            an.solve_position(phi).unwrap();
            an.set_crank_motion(w, 0.0);
            an.solve_velocity().unwrap();
            an.kinetic_energy() + an.potential_energy()
        };
        let e0 = energy(&mut an, states[0].phi, states[0].rate);
        let ke0 = an.kinetic_energy();
        let worst =
            states.iter().map(|s| (energy(&mut an, s.phi, s.rate) - e0).abs()).fold(0.0, f64::max);
        assert!(worst < 1e-6 * ke0, "{}: energy drift {worst:e} J (T0 {ke0})", mech.name);
        assert!(
            states.iter().any(|s| (s.rate - 3.0).abs() > 0.01),
            "the motion should not be uniform"
        );
    }
}

#[test]
fn forward_and_inverse_dynamics_agree() {
    // at a state of the torque-driven motion, kinetostatics returns the applied torque
    let mech = seed003_leg(&LegGeometry::seed003(), LegMasses::default()).unwrap().build().unwrap();
    let mut an = Analysis::new(&mech).unwrap();
    for k in 0..12 {
        let phi = 0.5 * k as f64;
        let tau = 0.7 - 0.1 * k as f64;
        let acc = an.crank_acceleration(phi, 2.5, tau).unwrap();
        an.solve_loads().unwrap();
        assert!(
            (an.drive_torque() - tau).abs() < 1e-9 * (1.0 + tau.abs()),
            "φ={phi}: {} vs {tau}",
            an.drive_torque()
        );
        // and the power balance holds with φ̈ ≠ 0
        let pb = an.power_balance();
        assert!(pb.relative_residual() < 1e-9, "{pb:?}");
        assert!(acc.is_finite());
    }
}
