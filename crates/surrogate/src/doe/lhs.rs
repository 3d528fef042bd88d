//! Latin hypercube designs optimised by the maximin criterion (Morris & Mitchell 1995):
//! each of the `n` runs falls in a different one of `n` equal strata of every factor (at the
//! stratum centre), and column swaps are accepted while they increase the smallest pairwise
//! distance (ties broken by fewer pairs at that distance). Seeded ChaCha8: deterministic.

use super::{Design, DoeError, PointType};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Maximin Latin hypercube of `n` runs in `k` factors (coded −1…+1), improved by `iterations`
/// random swap trials.
pub fn maximin_lhs(n: usize, k: usize, seed: u64, iterations: usize) -> Result<Design, DoeError> {
    if n < 2 || k == 0 {
        return Err(DoeError::BadSetting {
            what: format!(
                "a Latin hypercube needs ≥ 2 runs and ≥ 1 factor (got {n} runs, {k} factors)"
            ),
        });
    }
    if n.saturating_mul(n) > 100_000_000 {
        return Err(DoeError::BadSetting {
            what: format!("{n} runs is too many for the maximin search (limit 10000)"),
        });
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    // columns are permutations of 0..n (Fisher–Yates)
    let mut perm: Vec<Vec<usize>> = (0..k)
        .map(|_| {
            let mut p: Vec<usize> = (0..n).collect();
            for i in (1..n).rev() {
                let j = rng.random_range(0..=i);
                p.swap(i, j);
            }
            p
        })
        .collect();
    let coord = |perm: &Vec<Vec<usize>>, r: usize, c: usize| {
        (2.0 * perm[c][r] as f64 + 1.0) / n as f64 - 1.0
    };
    let score = |perm: &Vec<Vec<usize>>| {
        let mut dmin = f64::INFINITY;
        let mut count = 0usize;
        for a in 0..n {
            for b in (a + 1)..n {
                let d: f64 = (0..k).map(|c| (coord(perm, a, c) - coord(perm, b, c)).powi(2)).sum();
                if d < dmin - 1e-12 {
                    dmin = d;
                    count = 1;
                } else if (d - dmin).abs() <= 1e-12 {
                    count += 1;
                }
            }
        }
        (dmin, count)
    };
    let better = |a: (f64, usize), b: (f64, usize)| {
        a.0 > b.0 + 1e-12 || ((a.0 - b.0).abs() <= 1e-12 && a.1 < b.1)
    };
    let mut best = score(&perm);
    for _ in 0..iterations {
        let c = rng.random_range(0..k);
        let r1 = rng.random_range(0..n);
        let r2 = rng.random_range(0..n);
        if r1 == r2 {
            continue;
        }
        perm[c].swap(r1, r2);
        let s = score(&perm);
        if better(s, best) {
            best = s;
        } else {
            perm[c].swap(r1, r2);
        }
    }
    let points = (0..n).map(|r| (0..k).map(|c| coord(&perm, r, c)).collect()).collect();
    Ok(Design {
        description: format!(
            "maximin latin hypercube n={n} seed={seed} min_distance={:.6}",
            best.0.sqrt()
        ),
        points,
        types: vec![PointType::Lhs; n],
        factorial_level: None,
    })
}
