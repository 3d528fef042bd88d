//! Tests of `exodyn_surrogate::doe::lhs` (moved from the unit-test module of `src/doe/lhs.rs`).

use exodyn_surrogate::doe::Design;
use exodyn_surrogate::doe::lhs::*;

fn min_dist(d: &Design) -> f64 {
    let mut m = f64::INFINITY;
    for a in 0..d.len() {
        for b in (a + 1)..d.len() {
            let s: f64 = d.points[a].iter().zip(&d.points[b]).map(|(x, y)| (x - y).powi(2)).sum();
            m = m.min(s.sqrt());
        }
    }
    m
}

#[test]
fn one_point_per_stratum_deterministic_and_improved() {
    let d = maximin_lhs(10, 3, 42, 2000).unwrap();
    for c in 0..3 {
        let mut strata: Vec<usize> =
            d.points.iter().map(|p| ((p[c] + 1.0) / 2.0 * 10.0).floor() as usize).collect();
        strata.sort_unstable();
        assert_eq!(strata, (0..10).collect::<Vec<_>>());
    }
    assert_eq!(d, maximin_lhs(10, 3, 42, 2000).unwrap());
    let raw = maximin_lhs(10, 3, 42, 0).unwrap();
    assert!(min_dist(&d) > min_dist(&raw));
    assert!(maximin_lhs(1, 3, 1, 1).is_err());
}
