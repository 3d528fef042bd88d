//! Tests of `exodyn_kinetics::newton_euler` (moved from the unit-test module of `src/newton_euler.rs`).

use exodyn_kinetics::newton_euler::*;
use nalgebra::{Matrix3, Vector3};

#[test]
fn static_pendulum_hangs_with_its_weight() {
    // A 2 kg rod hanging still from a pivot 0.5 m above its centre of mass.
    let s = SegmentState {
        mass: 2.0,
        inertia: Matrix3::from_diagonal(&Vector3::new(0.1, 0.1, 0.02)),
        com: Vector3::zeros(),
        com_acceleration: Vector3::zeros(),
        angular_velocity: Vector3::zeros(),
        angular_acceleration: Vector3::zeros(),
        joint: Vector3::new(0.0, 0.5, 0.0),
    };
    let g = Vector3::new(0.0, -9.81, 0.0);
    let mut out = [JointLoad::default()];
    solve_chain(&[s], &Wrench::default(), &g, &mut out).unwrap();
    assert!((out[0].force - Vector3::new(0.0, 19.62, 0.0)).norm() < 1e-12);
    assert!(out[0].moment.norm() < 1e-12);
    // Centre of mass 0.1 m to the right of the pivot: gravity turns it clockwise (−z), so
    // the pivot must hold +m g · 0.1 about z.
    let s2 = SegmentState { joint: Vector3::new(-0.1, 0.5, 0.0), ..s };
    solve_chain(&[s2], &Wrench::default(), &g, &mut out).unwrap();
    assert!((out[0].moment.z - 0.1 * 19.62).abs() < 1e-12, "{}", out[0].moment);
    let mut short = [];
    assert!(solve_chain(&[s2], &Wrench::default(), &g, &mut short).is_err());
}

/// Bottom-up from a ground reaction made consistent with the chain's motion and top-down
/// from the free head end must give the same joint loads (opposite signs: each is the load
/// on the other segment), and bottom-up must leave nothing at the free end.
#[test]
fn bottom_up_and_top_down_agree() {
    let v = |x: f64, y: f64, z: f64| Vector3::new(x, y, z);
    let inertia = |a: f64, b: f64, c: f64, d: f64| {
        let m = Matrix3::new(a, d, 0.0, d, b, 0.0, 0.0, 0.0, c);
        m * m.transpose() * 0.5 // symmetric positive definite, not diagonal
    };
    let (ankle, knee, hip, head) =
        (v(0.05, 0.08, 0.1), v(0.1, 0.5, 0.11), v(0.08, 0.92, 0.1), v(0.1, 1.7, 0.0));
    let cop = v(0.12, 0.0, 0.1);
    let seg = |mass: f64,
               i: Matrix3<f64>,
               com: Vector3<f64>,
               a: Vector3<f64>,
               w: Vector3<f64>,
               al: Vector3<f64>| SegmentState {
        mass,
        inertia: i,
        com,
        com_acceleration: a,
        angular_velocity: w,
        angular_acceleration: al,
        joint: Vector3::zeros(),
    };
    let foot = seg(
        1.0,
        inertia(0.05, 0.1, 0.08, 0.01),
        v(0.1, 0.05, 0.1),
        v(1.0, -2.0, 0.3),
        v(0.5, 1.0, -3.0),
        v(10.0, -5.0, 20.0),
    );
    let shank = seg(
        3.5,
        inertia(0.2, 0.05, 0.2, 0.02),
        v(0.08, 0.3, 0.1),
        v(0.5, 1.0, -0.2),
        v(0.2, -0.3, 2.0),
        v(-3.0, 2.0, 15.0),
    );
    let thigh = seg(
        8.0,
        inertia(0.3, 0.1, 0.3, 0.05),
        v(0.09, 0.7, 0.1),
        v(-0.4, 0.6, 0.1),
        v(-0.1, 0.4, -1.0),
        v(1.0, 4.0, -8.0),
    );
    let hat = seg(
        45.0,
        inertia(1.5, 0.4, 1.4, 0.1),
        v(0.1, 1.3, 0.05),
        v(0.3, -0.5, 0.05),
        v(0.05, 0.1, 0.3),
        v(0.5, -1.0, 2.0),
    );
    let g = v(0.0, -9.80665, 0.0);
    let up = [
        SegmentState { joint: ankle, ..foot },
        SegmentState { joint: knee, ..shank },
        SegmentState { joint: hip, ..thigh },
        SegmentState { joint: head, ..hat },
    ];
    let grf = required_external_load(&up, &g, &cop);
    let mut bu = [JointLoad::default(); 4];
    solve_chain(&up, &grf, &g, &mut bu).unwrap();
    assert!(bu[3].force.norm() < 1e-10 && bu[3].moment.norm() < 1e-10, "{:?}", bu[3]);
    let down = [
        SegmentState { joint: hip, ..hat },
        SegmentState { joint: knee, ..thigh },
        SegmentState { joint: ankle, ..shank },
        SegmentState { joint: cop, ..foot },
    ];
    let mut td = [JointLoad::default(); 4];
    solve_chain(&down, &Wrench { point: head, ..Default::default() }, &g, &mut td).unwrap();
    // Pairs (bottom-up index, top-down index) of the same joint: ankle, knee, hip.
    for (b, t) in [(0usize, 2usize), (1, 1), (2, 0)] {
        assert!((bu[b].force + td[t].force).norm() < 1e-9, "joint {b}");
        assert!((bu[b].moment + td[t].moment).norm() < 1e-9, "joint {b}");
    }
    // Top-down ends with the ground reaction on the foot at the centre of pressure.
    assert!((td[3].force - grf.force).norm() < 1e-9 && (td[3].moment - grf.moment).norm() < 1e-9);
}
