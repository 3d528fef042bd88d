//! B-spline basis functions and their derivatives (de Boor's recurrence; Piegl & Tiller,
//! *The NURBS Book*, 2nd ed., algorithm A2.3), for splines of degree ≤ 7 (OpenSim's GCVSpline
//! supports degrees 1, 3, 5, 7). Fixed-size arrays: nothing is allocated per evaluation.
#![allow(clippy::needless_range_loop)] // the recurrence is written with the book's indices

/// Largest supported degree.
pub const MAX_DEGREE: usize = 7;

/// Index `s` of the knot span `[t_s, t_{s+1})` holding `x`, clamped to the valid spans
/// `degree ..= n_basis − 1` of a clamped knot vector (`x` outside the knots maps to an end span).
pub fn find_span(knots: &[f64], degree: usize, n_basis: usize, x: f64) -> usize {
    let last = n_basis.saturating_sub(1).max(degree);
    if x >= knots[last + 1] {
        return last;
    }
    if x <= knots[degree] {
        return degree;
    }
    // first knot greater than x, minus one
    let s = knots.partition_point(|&t| t <= x).saturating_sub(1);
    s.clamp(degree, last)
}

/// Values and derivatives up to order `nd` (≤ degree) of the `degree + 1` basis functions that
/// are non-zero on span `s`, `N_{s−degree} … N_s`, at `x`: `out[k][j]` is the k-th derivative
/// of `N_{s−degree+j}`.
pub fn basis_derivatives(
    knots: &[f64],
    degree: usize,
    s: usize,
    x: f64,
    nd: usize,
    out: &mut [[f64; MAX_DEGREE + 1]; MAX_DEGREE + 1],
) {
    let p = degree.min(MAX_DEGREE);
    let nd = nd.min(p);
    let mut ndu = [[0.0; MAX_DEGREE + 1]; MAX_DEGREE + 1];
    let mut left = [0.0; MAX_DEGREE + 1];
    let mut right = [0.0; MAX_DEGREE + 1];
    ndu[0][0] = 1.0;
    // Triangular table of basis values (ndu[j][r]) and knot differences (ndu[r][j]).
    for j in 1..=p {
        left[j] = x - knots[s + 1 - j];
        right[j] = knots[s + j] - x;
        let mut saved = 0.0;
        for r in 0..j {
            ndu[j][r] = right[r + 1] + left[j - r];
            let temp = if ndu[j][r] != 0.0 { ndu[r][j - 1] / ndu[j][r] } else { 0.0 };
            ndu[r][j] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        ndu[j][j] = saved;
    }
    for row in out.iter_mut() {
        row.fill(0.0);
    }
    for j in 0..=p {
        out[0][j] = ndu[j][p];
    }
    // Derivatives: A2.3's two-row recurrence on the coefficients a.
    let mut a = [[0.0; MAX_DEGREE + 1]; 2];
    for r in 0..=p {
        let (mut s1, mut s2) = (0usize, 1usize);
        a[0].fill(0.0);
        a[1].fill(0.0);
        a[0][0] = 1.0;
        for k in 1..=nd {
            let mut d = 0.0;
            let rk = r as isize - k as isize;
            let pk = p - k;
            if r >= k {
                let den = ndu[pk + 1][rk as usize];
                a[s2][0] = if den != 0.0 { a[s1][0] / den } else { 0.0 };
                d = a[s2][0] * ndu[rk as usize][pk];
            }
            let j1 = if rk >= -1 { 1 } else { (-rk) as usize };
            let j2 = if r as isize - 1 <= pk as isize { k - 1 } else { p - r };
            for j in j1..=j2 {
                let idx = (rk + j as isize) as usize;
                let den = ndu[pk + 1][idx];
                a[s2][j] = if den != 0.0 { (a[s1][j] - a[s1][j - 1]) / den } else { 0.0 };
                d += a[s2][j] * ndu[idx][pk];
            }
            if r <= pk {
                let den = ndu[pk + 1][r];
                a[s2][k] = if den != 0.0 { -a[s1][k - 1] / den } else { 0.0 };
                d += a[s2][k] * ndu[r][pk];
            }
            out[k][r] = d;
            std::mem::swap(&mut s1, &mut s2);
        }
    }
    // Multiply by p!/(p−k)!
    let mut factor = p as f64;
    for k in 1..=nd {
        for v in out[k].iter_mut().take(p + 1) {
            *v *= factor;
        }
        factor *= (p - k) as f64;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn partition_of_unity_and_derivative_by_finite_difference() {
        let deg = 5;
        let x = [0.0, 0.3, 0.5, 1.1, 1.2, 2.0, 2.4, 3.0];
        let mut knots = vec![x[0]; deg + 1];
        knots.extend_from_slice(&x[1..x.len() - 1]);
        knots.extend(std::iter::repeat_n(x[x.len() - 1], deg + 1));
        let nb = knots.len() - deg - 1;
        let mut out = [[0.0; 8]; 8];
        let mut o2 = [[0.0; 8]; 8];
        for i in 0..=60 {
            let t = i as f64 * 0.05;
            let s = find_span(&knots, deg, nb, t);
            basis_derivatives(&knots, deg, s, t, 3, &mut out);
            let sum: f64 = out[0][..=deg].iter().sum();
            assert!((sum - 1.0).abs() < 1e-12, "{t}: {sum}");
            let dsum: f64 = out[1][..=deg].iter().sum();
            assert!(dsum.abs() < 1e-9);
            // d/dx of each basis function by central difference inside the span
            let h = 1e-6;
            if t - h > knots[s] && t + h < knots[s + 1] {
                basis_derivatives(&knots, deg, s, t + h, 0, &mut o2);
                let up = o2[0];
                basis_derivatives(&knots, deg, s, t - h, 0, &mut o2);
                for j in 0..=deg {
                    let fd = (up[j] - o2[0][j]) / (2.0 * h);
                    assert!(
                        (fd - out[1][j]).abs() < 1e-5 * (1.0 + fd.abs()),
                        "{t} {j}: {fd} vs {}",
                        out[1][j]
                    );
                }
            }
        }
    }
}
