//! In-place LU factorisation with partial pivoting of a small dense matrix, for the constraint
//! systems (KKT, least-norm); allocates nothing.

use nalgebra::DMatrix;

/// Factorises the leading `n × n` block of `a` in place (`P A = L U`, unit-diagonal L below
/// the diagonal) and solves `A x = b` in place of `b` (length `n`). Returns `false` when a
/// pivot is below `tol · max|A|` (singular to working precision).
pub(crate) fn lu_solve(a: &mut DMatrix<f64>, n: usize, piv: &mut [usize], b: &mut [f64]) -> bool {
    if !lu_factor(a, n, piv) {
        return false;
    }
    lu_apply(a, n, piv, b);
    true
}

/// Factorises in place (`P A = L U`); `false` when singular to working precision.
pub(crate) fn lu_factor(a: &mut DMatrix<f64>, n: usize, piv: &mut [usize]) -> bool {
    let mut scale = 0.0f64;
    for i in 0..n {
        for j in 0..n {
            scale = scale.max(a[(i, j)].abs());
        }
    }
    if scale.is_nan() || scale <= 0.0 || !scale.is_finite() {
        return false;
    }
    let tol = 1e-13 * scale;
    for k in 0..n {
        let mut p = k;
        let mut best = a[(k, k)].abs();
        for i in k + 1..n {
            let x = a[(i, k)].abs();
            if x > best {
                best = x;
                p = i;
            }
        }
        if best.is_nan() || best <= tol {
            return false;
        }
        piv[k] = p;
        if p != k {
            for j in 0..n {
                let t = a[(k, j)];
                a[(k, j)] = a[(p, j)];
                a[(p, j)] = t;
            }
        }
        let d = a[(k, k)];
        for i in k + 1..n {
            let f = a[(i, k)] / d;
            a[(i, k)] = f;
            if f != 0.0 {
                for j in k + 1..n {
                    a[(i, j)] -= f * a[(k, j)];
                }
            }
        }
    }
    true
}

/// Solves with a factorisation from [`lu_factor`], in place of `b`.
pub(crate) fn lu_apply(a: &DMatrix<f64>, n: usize, piv: &[usize], b: &mut [f64]) {
    for (k, &p) in piv.iter().enumerate().take(n) {
        b.swap(k, p);
    }
    for k in 0..n {
        let bk = b[k];
        for i in k + 1..n {
            b[i] -= a[(i, k)] * bk;
        }
    }
    for k in (0..n).rev() {
        let mut s = b[k];
        for j in k + 1..n {
            s -= a[(k, j)] * b[j];
        }
        b[k] = s / a[(k, k)];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_pivoting_system_and_flags_singular() {
        let mut a = DMatrix::from_row_slice(3, 3, &[0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0]);
        let x = [1.0, -2.0, 0.5];
        let a0 = a.clone();
        let mut b: Vec<f64> = (0..3).map(|i| (0..3).map(|j| a0[(i, j)] * x[j]).sum()).collect();
        let mut piv = [0; 3];
        assert!(lu_solve(&mut a, 3, &mut piv, &mut b));
        for k in 0..3 {
            assert!((b[k] - x[k]).abs() < 1e-14);
        }
        let mut s = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 4.0]);
        assert!(!lu_solve(&mut s, 2, &mut piv, &mut [1.0, 1.0]));
    }
}
