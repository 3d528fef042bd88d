//! Sparse `LᵀDL` factorisation and solve of a symmetric positive-definite matrix with the
//! sparsity of a kinematic tree (Featherstone 2008, *Rigid Body Dynamics Algorithms* §6.5,
//! Table 6.3; docs/theory/opensim-ik.md Eq. IK6).
//!
//! With `λ(k) < k` the parent of DOF `k` (the previous DOF of its joint, or the last DOF of the
//! nearest ancestor joint), `H_ij` is zero unless one of `i, j` is an ancestor of the other
//! (the joint-space inertia, and a Gauss–Newton matrix `JᵀWJ` of points on the tree). Factored
//! from the leaves to the root, `H = Lᵀ D L` with `L` unit lower-triangular keeps exactly that
//! pattern (no fill-in): `Σ_k depth_k (depth_k − 1) / 2` multiply-adds instead of the dense `n³/6`.
//!
//! - (IK6a) for `k = n−1 … 0`, for each ancestor `i` of `k`: `a = H_ki / H_kk`,
//!   `H_ij −= a H_kj` for `j = i, λ(i), …`, then `H_ki = a`; `D_k = H_kk`.
//!   (Stored by rows, `H_ij` for `j ≤ i` contiguous, so the `j` loop is a dense `axpy` over
//!   `j ≤ i` whose terms off the chain are exact zeros.)
//! - (IK6b) `Lᵀ z = b` (from the leaves: `b_i −= L_ki b_k` for the ancestors `i` of `k`),
//!   `w = D⁻¹ z`, `L x = w` (from the root: `x_k = w_k − Σ_i L_ki x_i`).

/// Factors `h` (n × n, symmetric, zero off the tree; column-major, of which only the upper
/// triangle is read: column `k` above the diagonal holds row `k` of the lower triangle, `H_kj`
/// for `j < k`, contiguous) in place into `L` (strictly below the diagonal, stored there) and
/// `D` (the diagonal), then overwrites `b` by the solution of `H x = b`.
/// `parent[k]`: `λ(k)`, which must be `< k`. Returns false when `H` is not positive definite
/// (a pivot ≤ 0 or not finite) or the sizes disagree.
///
/// The update of row `i` runs over all `j ≤ i`, not only `i`'s ancestors: for `j ≤ i` with `i`
/// an ancestor of `k`, `H_kj ≠ 0` only when `j` is an ancestor of `i` too (the ancestors of `k`
/// are a chain), so the extra terms are exact zeros and the loop is a contiguous `axpy`.
pub(crate) fn tree_ldl_solve_in_place(
    h: &mut [f64],
    parent: &[Option<usize>],
    b: &mut [f64],
) -> bool {
    let n = b.len();
    if h.len() != n * n
        || parent.len() != n
        || parent.iter().enumerate().any(|(k, p)| p.is_some_and(|p| p >= k))
    {
        return false;
    }
    for k in (0..n).rev() {
        // Rows i < k lie before k·n; row k is h[k·n .. k·n + k + 1].
        let (above, rest) = h.split_at_mut(k * n);
        let row_k = &mut rest[..=k];
        let d = row_k[k];
        if !(d.is_finite() && d > 0.0) {
            return false;
        }
        let mut i = parent[k];
        while let Some(ii) = i {
            let a = row_k[ii] / d;
            if a != 0.0 {
                let row_i = &mut above[ii * n..=ii * n + ii];
                for (x, y) in row_i.iter_mut().zip(&row_k[..=ii]) {
                    *x -= a * y;
                }
            }
            row_k[ii] = a;
            i = parent[ii];
        }
    }
    // Lᵀ z = b from the leaves: b_j −= L_kj z_k for j < k.
    for k in (0..n).rev() {
        let (head, tail) = b.split_at_mut(k);
        let z = tail[0];
        if z != 0.0 {
            for (x, l) in head.iter_mut().zip(&h[k * n..k * n + k]) {
                *x -= l * z;
            }
        }
    }
    for (k, v) in b.iter_mut().enumerate() {
        *v /= h[k * n + k];
    }
    // L x = w from the root: x_k = w_k − Σ_{j<k} L_kj x_j.
    for k in 0..n {
        let (head, tail) = b.split_at_mut(k);
        let s: f64 = head.iter().zip(&h[k * n..k * n + k]).map(|(x, l)| x * l).sum();
        tail[0] -= s;
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    /// A tree of 9 DOFs (a root chain of 3, two branches of 3, one of them forking) and a
    /// tree-patterned SPD matrix `JᵀJ + I`: every row of `J` is non-zero on one DOF's chain.
    fn tree() -> (Vec<Option<usize>>, DMatrix<f64>) {
        let parent =
            vec![None, Some(0), Some(1), Some(2), Some(3), Some(2), Some(5), Some(5), Some(4)];
        let n = parent.len();
        let mut j = DMatrix::zeros(2 * n, n);
        for r in 0..2 * n {
            let mut k = Some(r % n);
            while let Some(kk) = k {
                j[(r, kk)] = ((r * 7 + kk * 3) % 11) as f64 - 4.5;
                k = parent[kk];
            }
        }
        (parent, j.transpose() * &j + DMatrix::identity(n, n))
    }

    #[test]
    fn tree_ldl_solve_equals_dense_cholesky() {
        let (parent, h) = tree();
        let n = parent.len();
        // the pattern: zero off the chains
        assert_eq!(h[(6, 8)], 0.0);
        assert_eq!(h[(4, 7)], 0.0);
        let b = DVector::from_fn(n, |i, _| i as f64 - 1.5);
        let want = h.clone().cholesky().map(|c| c.solve(&b)).unwrap(); // ok: SPD by construction
        let mut f: Vec<f64> = h.as_slice().to_vec();
        let mut x: Vec<f64> = b.iter().copied().collect();
        assert!(tree_ldl_solve_in_place(&mut f, &parent, &mut x));
        for (x, w) in x.iter().zip(want.iter()) {
            assert!((x - w).abs() < 1e-12 * w.abs().max(1.0), "{x} vs {w}");
        }
        // A held DOF (its row and column the identity) gets x = b there.
        let mut hh = h.clone();
        for k in 0..n {
            hh[(4, k)] = 0.0;
            hh[(k, 4)] = 0.0;
        }
        hh[(4, 4)] = 1.0;
        let want = hh.clone().cholesky().map(|c| c.solve(&b)).unwrap(); // ok: SPD
        let mut f: Vec<f64> = hh.as_slice().to_vec();
        let mut x: Vec<f64> = b.iter().copied().collect();
        assert!(tree_ldl_solve_in_place(&mut f, &parent, &mut x));
        for (x, w) in x.iter().zip(want.iter()) {
            assert!((x - w).abs() < 1e-12 * w.abs().max(1.0), "{x} vs {w}");
        }
        assert_eq!(x[4], b[4]);
    }

    #[test]
    fn not_positive_definite_or_bad_tree_is_refused() {
        let mut bad = vec![1.0, 2.0, 2.0, 1.0];
        assert!(!tree_ldl_solve_in_place(&mut bad, &[None, Some(0)], &mut [1.0, 1.0]));
        let mut h = vec![1.0, 0.0, 0.0, 1.0];
        assert!(!tree_ldl_solve_in_place(&mut h, &[Some(1), None], &mut [1.0, 1.0]));
        assert!(!tree_ldl_solve_in_place(&mut h, &[None], &mut [1.0, 1.0]));
    }
}
