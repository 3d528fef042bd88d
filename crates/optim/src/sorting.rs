//! Pareto dominance, constrained non-dominated sorting and crowding distance
//! (Deb, Pratap, Agarwal & Meyarivan 2002, IEEE TEC 6(2), §III-A, §III-B and §VI).
//! See docs/theory/rsm-nsga2.md, Eqs. (10)–(12).

use std::cmp::Ordering;

/// True when `a` Pareto-dominates `b` (all objectives minimised): `a_k ≤ b_k` for every `k`
/// and `a_k < b_k` for at least one (Eq. 10).
pub fn dominates(a: &[f64], b: &[f64]) -> bool {
    let mut strictly = false;
    for (x, y) in a.iter().zip(b) {
        if x > y {
            return false;
        }
        if x < y {
            strictly = true;
        }
    }
    strictly
}

/// Constraint domination (Deb 2002 §VI, Eq. 11): a feasible design dominates an infeasible one;
/// of two infeasible designs the one with the smaller total violation dominates; of two
/// feasible designs, Pareto dominance decides. `va`, `vb` are total violations (0 = feasible).
pub fn constrained_dominates(fa: &[f64], va: f64, fb: &[f64], vb: f64) -> bool {
    match (va <= 0.0, vb <= 0.0) {
        (true, true) => dominates(fa, fb),
        (true, false) => true,
        (false, true) => false,
        (false, false) => va < vb,
    }
}

/// Constraint-domination between `a` and `b` in one pass: +1 when `a` dominates `b`, −1 when
/// `b` dominates `a`, 0 when neither does (same relation as [`constrained_dominates`]).
#[inline]
fn compare(fa: &[f64], va: f64, fb: &[f64], vb: f64) -> i8 {
    match (va <= 0.0, vb <= 0.0) {
        (true, true) => {
            let (mut a_better, mut b_better) = (false, false);
            for (x, y) in fa.iter().zip(fb) {
                if x < y {
                    a_better = true;
                } else if y < x {
                    b_better = true;
                }
                if a_better && b_better {
                    return 0;
                }
            }
            i8::from(a_better) - i8::from(b_better)
        }
        (true, false) => 1,
        (false, true) => -1,
        (false, false) => i8::from(va < vb) - i8::from(vb < va),
    }
}

/// Fast non-dominated sort under constraint domination: returns the fronts, each a list of
/// indices into `f` in increasing order, first front first. `violation` gives each point's total
/// constraint violation; pass an empty slice when there are no constraints. O(M·N²) time and N²
/// bytes of memory: callers bound N (NSGA-II sorts 2× its population; enumeration its grid).
pub fn non_dominated_sort<F: AsRef<[f64]>>(f: &[F], violation: &[f64]) -> Vec<Vec<usize>> {
    let n = f.len();
    let m = f.first().map_or(0, |r| r.as_ref().len());
    // objectives row-major in one block (missing entries of ragged rows count as +∞)
    let mut flat = vec![f64::INFINITY; n * m];
    for (i, r) in f.iter().enumerate() {
        for (k, &x) in r.as_ref().iter().take(m).enumerate() {
            flat[i * m + k] = x;
        }
    }
    let v: Vec<f64> = (0..n).map(|i| violation.get(i).copied().unwrap_or(0.0)).collect();
    // dominates[p·n + q] = p dominates q; count[q] = number of points dominating q
    let mut dom = vec![false; n * n];
    let mut count = vec![0u32; n];
    for p in 0..n {
        let fp = &flat[p * m..(p + 1) * m];
        for q in (p + 1)..n {
            let fq = &flat[q * m..(q + 1) * m];
            let c = if v[p] <= 0.0 && v[q] <= 0.0 {
                // both feasible: branch-free Pareto comparison
                let (mut less, mut more) = (false, false);
                for (x, y) in fp.iter().zip(fq) {
                    less |= x < y;
                    more |= x > y;
                }
                i8::from(less & !more) - i8::from(more & !less)
            } else {
                compare(fp, v[p], fq, v[q])
            };
            if c > 0 {
                dom[p * n + q] = true;
                count[q] += 1;
            } else if c < 0 {
                dom[q * n + p] = true;
                count[p] += 1;
            }
        }
    }
    let mut fronts = Vec::new();
    let mut current: Vec<usize> = (0..n).filter(|&i| count[i] == 0).collect();
    while !current.is_empty() {
        let mut next = Vec::new();
        for &p in &current {
            let row = &dom[p * n..(p + 1) * n];
            for (q, _) in row.iter().enumerate().filter(|(_, d)| **d) {
                count[q] -= 1;
                if count[q] == 0 {
                    next.push(q);
                }
            }
        }
        next.sort_unstable();
        fronts.push(std::mem::take(&mut current));
        current = next;
    }
    fronts
}

/// Crowding distance of the points `front` (indices into `f`), Deb 2002 §III-B, Eq. (12):
/// for each objective, the boundary points get ∞ and an interior point adds the normalised
/// gap between its two neighbours, `(f_{k}[i+1] − f_{k}[i−1]) / (f_k^max − f_k^min)`.
/// Returned in the order of `front`.
pub fn crowding_distance<F: AsRef<[f64]>>(f: &[F], front: &[usize]) -> Vec<f64> {
    let m = front.len();
    let mut d = vec![0.0; m];
    if m <= 2 {
        return vec![f64::INFINITY; m];
    }
    let n_obj = front.first().map_or(0, |&i| f[i].as_ref().len());
    let mut order: Vec<usize> = (0..m).collect();
    for k in 0..n_obj {
        let val = |j: usize| f[front[j]].as_ref()[k];
        order.sort_by(|&a, &b| val(a).total_cmp(&val(b)).then(a.cmp(&b)));
        let (lo, hi) = (val(order[0]), val(order[m - 1]));
        d[order[0]] = f64::INFINITY;
        d[order[m - 1]] = f64::INFINITY;
        let span = hi - lo;
        if span.is_nan() || span <= 0.0 || span.is_infinite() {
            continue;
        }
        for w in 1..m - 1 {
            let gap = (val(order[w + 1]) - val(order[w - 1])) / span;
            d[order[w]] += gap;
        }
    }
    d
}

/// Crowded-comparison order (Deb 2002 §III-C): lower rank first, then larger crowding.
pub(crate) fn crowded_cmp(rank_a: usize, crowd_a: f64, rank_b: usize, crowd_b: f64) -> Ordering {
    rank_a.cmp(&rank_b).then(crowd_b.total_cmp(&crowd_a))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dominance_basics() {
        assert!(dominates(&[1.0, 2.0], &[1.0, 3.0]));
        assert!(!dominates(&[1.0, 2.0], &[1.0, 2.0]));
        assert!(!dominates(&[0.0, 3.0], &[1.0, 2.0]));
        assert!(constrained_dominates(&[9.0], 0.0, &[0.0], 0.1));
        assert!(constrained_dominates(&[9.0], 0.05, &[0.0], 0.1));
        assert!(!constrained_dominates(&[0.0], 0.1, &[9.0], 0.0));
    }

    #[test]
    fn sort_finds_fronts_by_hand() {
        // (1,4) (2,2) (4,1) are mutually non-dominated; (3,3) is dominated by (2,2); (5,5) by all.
        let f =
            vec![vec![3.0, 3.0], vec![1.0, 4.0], vec![5.0, 5.0], vec![2.0, 2.0], vec![4.0, 1.0]];
        let fronts = non_dominated_sort(&f, &[]);
        assert_eq!(fronts, vec![vec![1, 3, 4], vec![0], vec![2]]);
        // an infeasible point goes behind every feasible one
        let fronts = non_dominated_sort(&f, &[0.0, 0.5, 0.0, 0.0, 0.0]);
        assert_eq!(fronts, vec![vec![3, 4], vec![0], vec![2], vec![1]]);
    }

    #[test]
    fn one_pass_compare_agrees_with_the_definition() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        for _ in 0..5000 {
            // coarse values make ties frequent
            let a: Vec<f64> = (0..3).map(|_| rng.random_range(0..3) as f64).collect();
            let b: Vec<f64> = (0..3).map(|_| rng.random_range(0..3) as f64).collect();
            let va = [0.0, 0.0, 0.5, 1.0][rng.random_range(0..4)];
            let vb = [0.0, 0.0, 0.5, 1.0][rng.random_range(0..4)];
            let want = i8::from(constrained_dominates(&a, va, &b, vb))
                - i8::from(constrained_dominates(&b, vb, &a, va));
            assert_eq!(compare(&a, va, &b, vb), want, "{a:?} {va} {b:?} {vb}");
        }
    }

    #[test]
    fn fronts_satisfy_their_definition_on_random_sets() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for _ in 0..30 {
            let n = 60;
            let f: Vec<Vec<f64>> =
                (0..n).map(|_| (0..3).map(|_| rng.random_range(0..6) as f64).collect()).collect();
            let v: Vec<f64> = (0..n)
                .map(
                    |_| if rng.random::<f64>() < 0.2 { rng.random_range(1..4) as f64 } else { 0.0 },
                )
                .collect();
            let fronts = non_dominated_sort(&f, &v);
            assert_eq!(fronts.iter().map(Vec::len).sum::<usize>(), n);
            let cd = |a: usize, b: usize| constrained_dominates(&f[a], v[a], &f[b], v[b]);
            for (r, front) in fronts.iter().enumerate() {
                for &q in front {
                    // nobody in this or a later front dominates q
                    assert!(fronts[r..].iter().flatten().all(|&p| !cd(p, q)));
                    // someone in the previous front dominates q
                    if r > 0 {
                        assert!(fronts[r - 1].iter().any(|&p| cd(p, q)));
                    }
                }
            }
        }
    }

    #[test]
    fn crowding_by_hand() {
        let f = vec![vec![0.0, 4.0], vec![1.0, 2.0], vec![3.0, 1.0], vec![4.0, 0.0]];
        let d = crowding_distance(&f, &[0, 1, 2, 3]);
        assert!(d[0].is_infinite() && d[3].is_infinite());
        // point 1: (3−0)/4 + (4−1)/4 = 1.5; point 2: (4−1)/4 + (2−0)/4 = 1.25
        assert!((d[1] - 1.5).abs() < 1e-12 && (d[2] - 1.25).abs() < 1e-12);
    }
}
