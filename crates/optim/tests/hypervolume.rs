//! Tests of `exodyn_optim::hypervolume` (moved from the unit-test module of `src/hypervolume.rs`).

use exodyn_optim::hypervolume::*;
use rand::{RngExt, SeedableRng};

/// Exact by inclusion–exclusion: Σ over non-empty subsets S of (−1)^{|S|+1} vol(∩ boxes),
/// the intersection of boxes [p, r] being the box [max_{p∈S} p, r]. Independent of HSO.
fn inclusion_exclusion(points: &[Vec<f64>], r: &[f64]) -> f64 {
    let n = points.len();
    let mut total = 0.0;
    for mask in 1u32..(1 << n) {
        let mut corner = vec![f64::NEG_INFINITY; r.len()];
        for (i, p) in points.iter().enumerate() {
            if mask & (1 << i) != 0 {
                for k in 0..r.len() {
                    corner[k] = corner[k].max(p[k]);
                }
            }
        }
        let vol: f64 = corner.iter().zip(r).map(|(c, r)| (r - c).max(0.0)).product();
        total += if mask.count_ones() % 2 == 1 { vol } else { -vol };
    }
    total
}

#[test]
fn two_d_by_hand() {
    let p = vec![vec![1.0, 3.0], vec![2.0, 2.0], vec![3.0, 1.0], vec![2.5, 2.5]];
    // staircase under r = (4, 4): 3·1 + 2·1 + 1·1 = 6
    assert!((hypervolume(&p, &[4.0, 4.0]).unwrap() - 6.0).abs() < 1e-12);
    assert_eq!(hypervolume(&p, &[1.0, 1.0]).unwrap(), 0.0);
}

#[test]
fn matches_inclusion_exclusion_in_2_3_and_4_d() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    for d in 2..=4 {
        for _ in 0..20 {
            let pts: Vec<Vec<f64>> =
                (0..9).map(|_| (0..d).map(|_| rng.random::<f64>()).collect()).collect();
            let r = vec![1.0; d];
            let a = hypervolume(&pts, &r).unwrap();
            let b = inclusion_exclusion(&pts, &r);
            assert!((a - b).abs() < 1e-12, "d={d}: {a} vs {b}");
        }
    }
}

#[test]
fn dimension_errors() {
    assert!(hypervolume(&[vec![1.0]], &[1.0, 2.0]).is_err());
    assert!(hypervolume::<Vec<f64>>(&[], &[]).is_err());
}
