//! Tests of `exodyn_surrogate::doe::factorial` (moved from the unit-test module of `src/doe/factorial.rs`).

use exodyn_surrogate::doe::Design;
use exodyn_surrogate::doe::factorial::*;

fn dot(d: &Design, a: &[usize]) -> f64 {
    d.points.iter().map(|p| a.iter().map(|&j| p[j]).product::<f64>()).sum()
}

#[test]
fn full_factorial_counts_order_and_orthogonality() {
    let d = full_factorial(3).unwrap();
    assert_eq!(d.len(), 8);
    assert_eq!(d.points[0], vec![-1.0, -1.0, -1.0]);
    assert_eq!(d.points[1], vec![1.0, -1.0, -1.0]); // Yates order: A fastest
    assert_eq!(d.points[2], vec![-1.0, 1.0, -1.0]);
    // every main-effect and interaction column is balanced and mutually orthogonal
    for a in 0..3 {
        assert_eq!(dot(&d, &[a]), 0.0);
        for b in (a + 1)..3 {
            assert_eq!(dot(&d, &[a, b]), 0.0);
        }
    }
    assert_eq!(dot(&d, &[0, 1, 2]), 0.0);
}

#[test]
fn half_fraction_has_its_defining_relation() {
    let d = fractional_factorial(6, &["F=ABCDE".into()]).unwrap();
    assert_eq!(d.len(), 32);
    // I = ABCDEF: the product of all six columns is +1 in every run
    assert!(d.points.iter().all(|p| p.iter().product::<f64>() == 1.0));
    // resolution VI: main effects and two-factor interactions are orthogonal
    for a in 0..6 {
        for b in (a + 1)..6 {
            assert_eq!(dot(&d, &[a, b]), 0.0);
            for c in 0..6 {
                if c != a && c != b {
                    assert_eq!(dot(&d, &[a, b, c]).abs() + dot(&d, &[c]).abs(), 0.0);
                }
            }
        }
    }
    let neg = fractional_factorial(4, &["D=-ABC".into()]).unwrap();
    assert!(neg.points.iter().all(|p| p.iter().product::<f64>() == -1.0));
}

#[test]
fn bad_generators_are_errors() {
    for g in ["F", "F=AB F", "C=AB", "F=AF", "F=A", "F=AAB", "F=AB1"] {
        assert!(fractional_factorial(6, &[g.to_string()]).is_err(), "{g}");
    }
    // too many generators for the factors: an error, not an overflow
    assert!(fractional_factorial(1, &["A=AB".to_string()]).is_err());
    assert!(fractional_factorial(2, &["B=A".to_string()]).is_err());
}
