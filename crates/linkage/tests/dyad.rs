//! Tests of `exodyn_linkage::dyad` (moved from the unit-test module of `src/dyad.rs`).

use exodyn_linkage::dyad::*;
use exodyn_linkage::mechanism::Branch;
use exodyn_linkage::vec2::Vec2;

#[test]
fn half_angle_roots_satisfy_the_equation() {
    for &(a, b, c) in &[(1.0, 2.0, 0.5), (-3.0, 0.2, 1.0), (0.0, 1.0, -1.0), (2.0, 1.0, 1.0)] {
        let (p, m) = half_angle_roots(a, b, c).unwrap();
        for phi in [p, m] {
            let r: f64 = a * f64::sin(phi) + b * f64::cos(phi) + c;
            assert!(r.abs() < 1e-12, "{a} {b} {c}: {r}");
        }
    }
    assert!(half_angle_roots(1.0, 1.0, 2.0).is_none());
}

#[test]
fn rrr_branches_are_mirror_images_with_the_right_lengths() {
    let (p1, p2) = (Vec2::new(0.1, -0.2), Vec2::new(0.5, 0.3));
    for br in [Branch::Left, Branch::Right] {
        let DyadSolution::Assembled { mid, .. } = rrr(p1, p2, 0.4, 0.35, br) else {
            panic!("should assemble")
        };
        assert!(((mid - p1).norm() - 0.4).abs() < 1e-14);
        assert!(((mid - p2).norm() - 0.35).abs() < 1e-14);
        assert_eq!(side(p1, p2, mid), br);
    }
    assert!(matches!(rrr(p1, p2, 0.1, 0.1, Branch::Left), DyadSolution::Open { .. }));
}

#[test]
fn vector_form_equals_the_tangent_half_angle_form() {
    for k in 0..360 {
        let t = k as f64 * 0.0174;
        let (p1, p2) = (Vec2::new(0.02 * t.cos(), 0.02 * t.sin()), Vec2::new(-0.07, -0.04));
        for br in [Branch::Left, Branch::Right] {
            match (rrr(p1, p2, 0.08, 0.1, br), rrr_half_angle(p1, p2, 0.08, 0.1, br)) {
                (
                    DyadSolution::Assembled { mid: m1, sine: s1 },
                    DyadSolution::Assembled { mid: m2, sine: s2 },
                ) => {
                    assert!((m1 - m2).norm() < 1e-14 && (s1 - s2).abs() < 1e-12, "{k} {br:?}");
                }
                other => panic!("{k}: {other:?}"),
            }
        }
    }
}

#[test]
fn rrp_on_the_line_at_the_rod_length() {
    let (p1, l0, u) = (Vec2::new(0.0, 0.3), Vec2::new(-1.0, 0.0), Vec2::new(1.0, 0.0));
    for br in [Branch::Left, Branch::Right] {
        let DyadSolution::Assembled { mid, .. } = rrp(p1, l0, u, 0.5, br) else {
            panic!("should assemble")
        };
        assert!(mid.y.abs() < 1e-15 && ((mid - p1).norm() - 0.5).abs() < 1e-14);
        assert_eq!(rrp_side(p1, l0, u, mid), br);
    }
}
