//! Is a point inside the convex hull of a set of points? Feasibility of
//! `Σ λ_i p_i = x, Σ λ_i = 1, λ ≥ 0`, decided by phase I of the simplex method with Bland's
//! rule (no cycling): the point is inside when the sum of the artificial variables reaches 0.

/// True when `x` lies in the convex hull of `points` (all of the same dimension as `x`), to the
/// tolerance `tol` on the equality residuals (in the units of the coordinates; scale the
/// coordinates, e.g. to coded units, before calling). Empty `points` → false.
pub fn in_convex_hull(points: &[Vec<f64>], x: &[f64], tol: f64) -> bool {
    let n = points.len();
    let m = x.len() + 1; // d coordinate rows + the Σλ = 1 row
    if n == 0 || points.iter().any(|p| p.len() != x.len()) {
        return false;
    }
    // tableau rows: [A | I | b] with b ≥ 0 (rows with negative b are negated)
    let cols = n + m + 1;
    let mut t = vec![0.0; (m + 1) * cols];
    for r in 0..m {
        let b = if r < x.len() { x[r] } else { 1.0 };
        let s = if b < 0.0 { -1.0 } else { 1.0 };
        for (i, p) in points.iter().enumerate() {
            t[r * cols + i] = s * if r < x.len() { p[r] } else { 1.0 };
        }
        t[r * cols + n + r] = 1.0;
        t[r * cols + cols - 1] = s * b;
    }
    let mut basis: Vec<usize> = (n..n + m).collect();
    // objective row: minimise Σ artificials → reduced costs = −Σ rows over the λ columns
    let obj = m * cols;
    for r in 0..m {
        for c in 0..cols {
            if c < n || c == cols - 1 {
                t[obj + c] -= t[r * cols + c];
            }
        }
    }
    for _ in 0..50 * (n + m) {
        // Bland: the first column with a negative reduced cost enters
        let Some(enter) = (0..n + m).find(|&c| t[obj + c] < -1e-12) else { break };
        // ratio test, ties to the smallest basis index
        let mut leave: Option<usize> = None;
        for r in 0..m {
            let a = t[r * cols + enter];
            if a > 1e-12 {
                let ratio = t[r * cols + cols - 1] / a;
                let better = match leave {
                    None => true,
                    Some(l) => {
                        let lr = t[l * cols + cols - 1] / t[l * cols + enter];
                        ratio < lr - 1e-15 || (ratio <= lr + 1e-15 && basis[r] < basis[l])
                    }
                };
                if better {
                    leave = Some(r);
                }
            }
        }
        let Some(l) = leave else { break };
        let piv = t[l * cols + enter];
        for c in 0..cols {
            t[l * cols + c] /= piv;
        }
        for r in 0..=m {
            if r != l {
                let f = t[r * cols + enter];
                if f != 0.0 {
                    for c in 0..cols {
                        t[r * cols + c] -= f * t[l * cols + c];
                    }
                }
            }
        }
        basis[l] = enter;
    }
    // remaining infeasibility = Σ artificials = −(objective value)
    -t[obj + cols - 1] <= tol
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_and_cross() {
        let sq = vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![0.0, 1.0], vec![1.0, 1.0]];
        assert!(in_convex_hull(&sq, &[0.5, 0.5], 1e-9));
        assert!(in_convex_hull(&sq, &[1.0, 0.3], 1e-9));
        assert!(!in_convex_hull(&sq, &[1.01, 0.3], 1e-9));
        assert!(!in_convex_hull(&sq, &[-0.2, 0.5], 1e-9));
        // a cross-polytope (CCD axial points): the corner (0.6, 0.6) is outside, (0.4, 0.4) inside
        let cross = vec![vec![1.0, 0.0], vec![-1.0, 0.0], vec![0.0, 1.0], vec![0.0, -1.0]];
        assert!(in_convex_hull(&cross, &[0.4, 0.4], 1e-9));
        assert!(!in_convex_hull(&cross, &[0.6, 0.6], 1e-9));
        assert!(!in_convex_hull(&[], &[0.0], 1e-9));
    }
}
