//! Spatial algebra checked against its 6×6 matrix forms and basic identities (Featherstone ch. 2).

use exodyn_spatial::*;
use proptest::prelude::*;

fn v3() -> impl Strategy<Value = Vec3> {
    (-2.0..2.0f64, -2.0..2.0f64, -2.0..2.0f64).prop_map(|(a, b, c)| Vec3::new(a, b, c))
}
fn pose() -> impl Strategy<Value = Pose> {
    (v3(), v3()).prop_map(|(w, t)| Pose::new(Rot3::exp(&w), t))
}
fn motion() -> impl Strategy<Value = Motion> {
    (v3(), v3()).prop_map(|(a, l)| Motion::new(a, l))
}
fn force() -> impl Strategy<Value = Force> {
    (v3(), v3()).prop_map(|(a, l)| Force::new(a, l))
}

proptest! {
    #[test]
    fn act_matches_matrices(x in pose(), m in motion(), f in force()) {
        let am = x.act_motion(&m).to_vec6();
        prop_assert!((am - x.motion_matrix() * m.to_vec6()).norm() < 1e-12);
        let af = x.act_force(&f).to_vec6();
        prop_assert!((af - x.force_matrix() * f.to_vec6()).norm() < 1e-12);
        // inverse actions undo the actions
        prop_assert!((x.inv_act_motion(&x.act_motion(&m)).to_vec6() - m.to_vec6()).norm() < 1e-12);
        prop_assert!((x.inv_act_force(&x.act_force(&f)).to_vec6() - f.to_vec6()).norm() < 1e-12);
        // power is frame invariant
        prop_assert!((x.act_motion(&m).dot(&x.act_force(&f)) - m.dot(&f)).abs() < 1e-11);
    }

    #[test]
    fn composition_and_inverse(a in pose(), b in pose(), p in v3()) {
        let ab = a * b;
        prop_assert!((ab.transform_point(&p) - a.transform_point(&b.transform_point(&p))).norm() < 1e-12);
        let id = a.inverse() * a;
        prop_assert!((id.transform_point(&p) - p).norm() < 1e-12);
        let ic = a.inv_compose(&ab);
        prop_assert!((ic.transform_point(&p) - b.transform_point(&p)).norm() < 1e-12);
    }

    #[test]
    fn cross_products_match_derivative_of_transform(m in motion(), n in motion(), f in force()) {
        // (m×)ᵀ = −(m×*): <m × n, f> = −<n, m ×* f>
        let lhs = m.cross_motion(&n).dot(&f);
        let rhs = -n.dot(&m.cross_force(&f));
        prop_assert!((lhs - rhs).abs() < 1e-11);
    }

    #[test]
    fn inertia_transform_matches_matrices(x in pose(), c in v3(), m in 0.1..5.0f64, d in v3(), v in motion()) {
        let ic = Mat3::from_diagonal(&Vec3::new(1.0 + d.x.abs(), 1.0 + d.y.abs(), 1.0 + d.z.abs()));
        let i = SpatialInertia::from_com(m, &c, &ic);
        prop_assert!((i.mul_motion(&v).to_vec6() - i.to_matrix() * v.to_vec6()).norm() < 1e-11);
        let it = i.transformed(&x);
        // a_X_b^* I b_X_a
        let mat = x.force_matrix() * i.to_matrix() * x.inverse().motion_matrix();
        prop_assert!((it.to_matrix() - mat).norm() < 1e-10);
        prop_assert!((it.com() - x.transform_point(&c)).norm() < 1e-12);
        prop_assert!((SpatialInertia::from_parameters(&it.to_parameters()).to_matrix() - it.to_matrix()).norm() < 1e-12);
    }

    #[test]
    fn quaternion_and_log_roundtrip(w in v3()) {
        let r = Rot3::exp(&w);
        let q = r.to_quaternion();
        let r2 = Rot3::from_quaternion(q[0], q[1], q[2], q[3]);
        prop_assert!((r.m - r2.m).norm() < 1e-12);
        let r3 = Rot3::exp(&r.log());
        prop_assert!((r.m - r3.m).norm() < 1e-9);
        prop_assert!((r.m.determinant() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn se3_exp_is_the_flow_of_the_twist(xi in motion()) {
        // d/ds exp(s ξ) at s = 1 equals exp(ξ) · ξ (body twist): check by central differences
        let h = 1e-6;
        let p = Pose::exp(&xi);
        let pp = Pose::exp(&(xi * (1.0 + h)));
        let pm = Pose::exp(&(xi * (1.0 - h)));
        let dt = (pp.trans - pm.trans) / (2.0 * h);
        // linear velocity of the origin in a coordinates: R v_body
        prop_assert!((dt - p.rot.m * xi.lin).norm() < 1e-6);
    }
}

#[test]
fn elementary_rotations_agree_with_axis_angle() {
    let a = 0.7;
    assert!((Rot3::rot_x(a).m - Rot3::from_axis_angle(&Vec3::x(), a).m).norm() < 1e-15);
    assert!((Rot3::rot_y(a).m - Rot3::from_axis_angle(&Vec3::y(), a).m).norm() < 1e-15);
    assert!((Rot3::rot_z(a).m - Rot3::from_axis_angle(&Vec3::z(), a).m).norm() < 1e-15);
    // x axis rotated 90° about z is the y axis
    let y = Rot3::rot_z(std::f64::consts::FRAC_PI_2).apply(&Vec3::x());
    assert!((y - Vec3::y()).norm() < 1e-15);
    // log near π
    let r = Rot3::rot_y(std::f64::consts::PI - 1e-9);
    assert!((r.log().norm() - (std::f64::consts::PI - 1e-9)).abs() < 1e-6);
}
