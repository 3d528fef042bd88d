//! Tests of `exodyn_surrogate::doe::bbd` (moved from the unit-test module of `src/doe/bbd.rs`).

use exodyn_surrogate::doe::bbd::*;

#[test]
fn counts_and_orthogonality() {
    let d = box_behnken(3, 3).unwrap();
    assert_eq!(d.len(), 15);
    let d4 = box_behnken(4, 1).unwrap();
    assert_eq!(d4.len(), 25);
    for d in [&d, &d4] {
        let k = d.points[0].len();
        // no corner points: every run has at most two non-zero coordinates, none outside ±1
        assert!(d.points.iter().all(|p| p.iter().filter(|z| **z != 0.0).count() <= 2));
        for i in 0..k {
            for j in 0..k {
                let s: f64 = d.points.iter().map(|p| p[i] * if i == j { 1.0 } else { p[j] }).sum();
                assert_eq!(s, 0.0);
            }
        }
    }
    assert!(box_behnken(2, 1).is_err());
}

/// A huge centre-point count is an error naming the limit, not an allocation abort.
#[test]
fn huge_center_count_is_an_error_not_an_abort() {
    let max = exodyn_surrogate::doe::MAX_CENTER_POINTS;
    let e = box_behnken(3, usize::MAX).unwrap_err();
    assert!(e.to_string().contains("centre points is too many"), "{e}");
    assert_eq!(box_behnken(3, max).unwrap().len(), 12 + max);
}
