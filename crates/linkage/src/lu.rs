//! Dense LU factorisation with partial pivoting on caller-owned buffers (no allocation), with
//! solves for `A x = b` and `Aᵀ x = b` from the same factors. Used on the diagonal blocks of the
//! block-triangular constraint Jacobian and on Newton groups.

/// Factors the row-major `n × n` matrix `a` in place (`P A = L U`, unit lower L), recording the
/// row permutation in `piv`. Returns `Err(k)` when the pivot of column `k` is below
/// `tol · max|a|` (the matrix is singular to working precision), with `Ok(min_pivot_ratio)`
/// otherwise (smallest |pivot| / max|a|, a conditioning indicator).
pub fn factor(a: &mut [f64], n: usize, piv: &mut [usize], tol: f64) -> Result<f64, (usize, f64)> {
    if n <= SMALL && a.len() >= n * n && piv.len() >= n {
        return factor_small(a, n, piv, tol);
    }
    let scale = a.iter().take(n * n).fold(0.0_f64, |m, v| m.max(v.abs()));
    if !(scale > 0.0) || a.len() < n * n || piv.len() < n {
        return Err((0, 0.0));
    }
    let mut min_ratio = f64::INFINITY;
    for k in 0..n {
        // pivot: largest |a[i][k]| for i ≥ k
        let mut p = k;
        let mut best = a[k * n + k].abs();
        for i in k + 1..n {
            let v = a[i * n + k].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        piv[k] = p;
        let ratio = best / scale;
        min_ratio = min_ratio.min(ratio);
        if !(ratio > tol) {
            return Err((k, ratio));
        }
        if p != k {
            for c in 0..n {
                a.swap(k * n + c, p * n + c);
            }
        }
        let d = a[k * n + k];
        for i in k + 1..n {
            let f = a[i * n + k] / d;
            a[i * n + k] = f;
            if f != 0.0 {
                for c in k + 1..n {
                    a[i * n + c] -= f * a[k * n + c];
                }
            }
        }
    }
    Ok(min_ratio)
}

/// Solves `A x = b` in place with the factors of [`factor`].
pub fn solve(lu: &[f64], n: usize, piv: &[usize], b: &mut [f64]) {
    if n <= SMALL && lu.len() >= n * n && piv.len() >= n && b.len() >= n {
        return solve_small(lu, n, piv, b, false);
    }
    for k in 0..n {
        b.swap(k, piv[k]);
    }
    // L y = P b
    for i in 1..n {
        let mut s = b[i];
        for c in 0..i {
            s -= lu[i * n + c] * b[c];
        }
        b[i] = s;
    }
    // U x = y
    for i in (0..n).rev() {
        let mut s = b[i];
        for c in i + 1..n {
            s -= lu[i * n + c] * b[c];
        }
        b[i] = s / lu[i * n + i];
    }
}

/// Solves `Aᵀ x = b` in place with the factors of [`factor`]: `Uᵀ z = b`, `Lᵀ w = z`, `x = Pᵀ w`.
pub fn solve_transposed(lu: &[f64], n: usize, piv: &[usize], b: &mut [f64]) {
    if n <= SMALL && lu.len() >= n * n && piv.len() >= n && b.len() >= n {
        return solve_small(lu, n, piv, b, true);
    }
    // Uᵀ z = b (forward)
    for i in 0..n {
        let mut s = b[i];
        for r in 0..i {
            s -= lu[r * n + i] * b[r];
        }
        b[i] = s / lu[i * n + i];
    }
    // Lᵀ w = z (backward, unit diagonal)
    for i in (0..n).rev() {
        let mut s = b[i];
        for r in i + 1..n {
            s -= lu[r * n + i] * b[r];
        }
        b[i] = s;
    }
    for k in (0..n).rev() {
        b.swap(k, piv[k]);
    }
}

/// Largest order handled by the fixed-size path (the dyad blocks are 6 × 6).
const SMALL: usize = 6;

/// [`factor`] for n ≤ 6 on a stack copy with fixed strides (the loops then carry no bounds
/// checks); same algorithm, same results.
fn factor_small(a: &mut [f64], n: usize, piv: &mut [usize], tol: f64) -> Result<f64, (usize, f64)> {
    let mut m = [[0.0_f64; SMALL]; SMALL];
    for i in 0..n {
        m[i][..n].copy_from_slice(&a[i * n..i * n + n]);
    }
    let scale = m.iter().flatten().fold(0.0_f64, |s, v| s.max(v.abs()));
    if !(scale > 0.0) {
        return Err((0, 0.0));
    }
    let mut min_ratio = f64::INFINITY;
    let mut result = Ok(0.0);
    for k in 0..n {
        let mut p = k;
        let mut best = m[k][k].abs();
        for (i, row) in m.iter().enumerate().take(n).skip(k + 1) {
            if row[k].abs() > best {
                best = row[k].abs();
                p = i;
            }
        }
        piv[k] = p;
        let ratio = best / scale;
        min_ratio = min_ratio.min(ratio);
        if !(ratio > tol) {
            result = Err((k, ratio));
            break;
        }
        m.swap(k, p);
        let pivot_row = m[k];
        let d = pivot_row[k];
        for row in m.iter_mut().take(n).skip(k + 1) {
            let f = row[k] / d;
            row[k] = f;
            if f != 0.0 {
                for c in k + 1..SMALL {
                    row[c] -= f * pivot_row[c];
                }
            }
        }
    }
    for i in 0..n {
        a[i * n..i * n + n].copy_from_slice(&m[i][..n]);
    }
    result.map(|_| min_ratio)
}

fn solve_small(lu: &[f64], n: usize, piv: &[usize], b: &mut [f64], transposed: bool) {
    let mut m = [[0.0_f64; SMALL]; SMALL];
    for i in 0..n {
        m[i][..n].copy_from_slice(&lu[i * n..i * n + n]);
    }
    let mut x = [0.0_f64; SMALL];
    x[..n].copy_from_slice(&b[..n]);
    if !transposed {
        for k in 0..n {
            x.swap(k, piv[k].min(SMALL - 1));
        }
        for i in 1..n {
            let mut s = x[i];
            for c in 0..i {
                s -= m[i][c] * x[c];
            }
            x[i] = s;
        }
        for i in (0..n).rev() {
            let mut s = x[i];
            for c in i + 1..n {
                s -= m[i][c] * x[c];
            }
            x[i] = s / m[i][i];
        }
    } else {
        for i in 0..n {
            let mut s = x[i];
            for r in 0..i {
                s -= m[r][i] * x[r];
            }
            x[i] = s / m[i][i];
        }
        for i in (0..n).rev() {
            let mut s = x[i];
            for r in i + 1..n {
                s -= m[r][i] * x[r];
            }
            x[i] = s;
        }
        for k in (0..n).rev() {
            x.swap(k, piv[k].min(SMALL - 1));
        }
    }
    b[..n].copy_from_slice(&x[..n]);
}
