//! Kinetostatics: power balance, Newton's second law for the whole mechanism, and a static
//! equilibrium by virtual work.

use exodyn_linkage::format::LoadSpec;
use exodyn_linkage::mechanism::GROUND;
use exodyn_linkage::presets::{LegGeometry, LegMasses, seed003_leg, slider_crank};
use exodyn_linkage::{Analysis, Vec2};
use std::f64::consts::TAU;

fn loaded_leg() -> exodyn_linkage::MechanismSpec {
    let mut spec = seed003_leg(&LegGeometry::seed003(), LegMasses::default()).unwrap();
    spec.loads.push(LoadSpec {
        link: "tibia".into(),
        point: "M".into(),
        force: [15.0, -40.0],
        torque: 0.3,
    });
    spec.loads.push(LoadSpec {
        link: "femur".into(),
        point: "H".into(),
        force: [-5.0, 2.0],
        torque: 0.0,
    });
    spec
}

#[test]
fn power_balance_within_1e_9_relative_over_a_turn() {
    for spec in [loaded_leg(), slider_crank(0.05, 0.2, 0.01, 0.0, 2.0).unwrap()] {
        let mech = spec.build().unwrap();
        let s = exodyn_linkage::sweep::sweep(&mech, 720, true).unwrap();
        let worst = s.power_residual.iter().fold(0.0_f64, |m, v| m.max(*v));
        assert!(worst < 1e-9, "{}: worst relative power residual {worst:e}", mech.name);
    }
}

#[test]
fn ground_reactions_balance_the_momentum_rate_of_all_links() {
    // Σ F_ground→links + Σ m g + Σ F_ext = Σ m a_COM (Newton's second law for the whole chain)
    let mech = loaded_leg().build().unwrap();
    let mut an = Analysis::new(&mech).unwrap();
    for k in 0..36 {
        an.solve_all(TAU * k as f64 / 36.0).unwrap();
        let mut lhs = Vec2::ZERO;
        for (j, jt) in mech.joints.iter().enumerate() {
            if jt.a == GROUND {
                lhs += an.reaction(j).0;
            }
        }
        let mut rhs = Vec2::ZERO;
        for (b, l) in mech.links.iter().enumerate().skip(1) {
            let c = mech.coord(b).unwrap();
            rhs += Vec2::new(an.qdd[c], an.qdd[c + 1]) * l.mass - mech.gravity * l.mass;
        }
        for ld in &mech.loads {
            rhs -= ld.force;
        }
        assert!((lhs - rhs).norm() < 1e-9 * (1.0 + rhs.norm()), "k={k}: {lhs:?} vs {rhs:?}");
    }
}

#[test]
fn quasi_static_drive_torque_equals_virtual_work_of_gravity() {
    // at a very slow crank the drive torque balances gravity: τ = −Σ m g·∂r_COM/∂φ
    let mut spec = seed003_leg(&LegGeometry::seed003(), LegMasses::default()).unwrap();
    spec.driver.omega = 1e-6;
    let mech = spec.build().unwrap();
    let mut an = Analysis::new(&mech).unwrap();
    let mut probe = Analysis::new(&mech).unwrap();
    let h = 1e-6;
    for k in 0..12 {
        let phi = TAU * k as f64 / 12.0 + 0.05;
        an.solve_all(phi).unwrap();
        probe.solve_position(phi + h).unwrap();
        let vp = probe.potential_energy();
        probe.solve_position(phi - h).unwrap();
        let vm = probe.potential_energy();
        let dv = (vp - vm) / (2.0 * h);
        assert!(
            (an.drive_torque() - dv).abs() < 1e-6 * (1.0 + dv.abs()),
            "φ={phi}: τ {} vs dV/dφ {dv}",
            an.drive_torque()
        );
    }
}

#[test]
fn carried_segment_adds_mass_by_the_parallel_axis_theorem() {
    use exodyn_linkage::mannequin::{CarriedSegment, carry_segment};
    let mut spec = seed003_leg(&LegGeometry::seed003(), LegMasses { linear_density: 0.0 }).unwrap();
    // massless leg + a point-like 7 kg thigh at 43.3 % of F→H: the link's mass, COM and inertia
    // become the segment's
    let seg = CarriedSegment {
        name: "thigh".into(),
        mass: 7.0,
        com_from_proximal: 0.433 * 0.43,
        inertia_com: 0.1,
    };
    carry_segment(&mut spec, "femur", "F", "H", &seg).unwrap();
    let femur = spec.links.iter().find(|l| l.name == "femur").unwrap();
    assert_eq!(femur.mass, 7.0);
    assert!((femur.inertia - 0.1).abs() < 1e-15);
    // twice the same segment: double mass, same COM, double inertia
    carry_segment(&mut spec, "femur", "F", "H", &seg).unwrap();
    let femur = spec.links.iter().find(|l| l.name == "femur").unwrap().clone();
    assert!((femur.mass - 14.0).abs() < 1e-12 && (femur.inertia - 0.2).abs() < 1e-12);
    // the loaded leg still satisfies the power balance
    let mech = spec.build().unwrap();
    let s = exodyn_linkage::sweep::sweep(&mech, 360, true).unwrap();
    assert!(s.power_residual.iter().all(|r| *r < 1e-9));
    let err = carry_segment(&mut spec, "thigh", "F", "H", &seg).unwrap_err().to_string();
    assert!(err.contains("no link \"thigh\""), "{err}");
}
