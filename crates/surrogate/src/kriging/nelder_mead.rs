//! Nelder–Mead downhill simplex (Nelder & Mead 1965; Lagarias et al. 1998 coefficients
//! ρ = 1, χ = 2, γ = ½, σ = ½) for minimising a function of a few variables inside a box
//! (points are clamped to the box).

/// Minimises `f` from `x0` with initial step `step` inside `[lo, hi]`; stops after `max_iter`
/// iterations or when the simplex's function values span less than `ftol`.
/// Returns (best point, best value).
pub fn nelder_mead(
    f: &mut dyn FnMut(&[f64]) -> f64,
    x0: &[f64],
    step: f64,
    lo: f64,
    hi: f64,
    max_iter: usize,
    ftol: f64,
) -> (Vec<f64>, f64) {
    let n = x0.len();
    let clamp = |v: Vec<f64>| v.into_iter().map(|x| x.clamp(lo, hi)).collect::<Vec<f64>>();
    let mut eval = |x: &[f64]| {
        let v = f(x);
        if v.is_nan() { f64::INFINITY } else { v }
    };
    let mut simplex: Vec<Vec<f64>> = vec![clamp(x0.to_vec())];
    for i in 0..n {
        let mut x = x0.to_vec();
        x[i] += if x[i] + step <= hi { step } else { -step };
        simplex.push(clamp(x));
    }
    let mut fv: Vec<f64> = simplex.iter().map(|x| eval(x)).collect();
    for _ in 0..max_iter {
        let mut order: Vec<usize> = (0..=n).collect();
        order.sort_by(|&a, &b| fv[a].total_cmp(&fv[b]));
        simplex = order.iter().map(|&i| simplex[i].clone()).collect();
        fv = order.iter().map(|&i| fv[i]).collect();
        if (fv[n] - fv[0]).abs() <= ftol {
            break;
        }
        let centroid: Vec<f64> =
            (0..n).map(|j| simplex[..n].iter().map(|x| x[j]).sum::<f64>() / n as f64).collect();
        let along = |t: f64| {
            clamp((0..n).map(|j| centroid[j] + t * (simplex[n][j] - centroid[j])).collect())
        };
        let xr = along(-1.0);
        let fr = eval(&xr);
        if fr < fv[0] {
            let xe = along(-2.0);
            let fe = eval(&xe);
            if fe < fr {
                simplex[n] = xe;
                fv[n] = fe;
            } else {
                simplex[n] = xr;
                fv[n] = fr;
            }
        } else if fr < fv[n - 1] {
            simplex[n] = xr;
            fv[n] = fr;
        } else {
            let (xc, fc) = if fr < fv[n] {
                let x = along(-0.5);
                let v = eval(&x);
                (x, v)
            } else {
                let x = along(0.5);
                let v = eval(&x);
                (x, v)
            };
            if fc < fv[n].min(fr) {
                simplex[n] = xc;
                fv[n] = fc;
            } else {
                // shrink towards the best point
                for i in 1..=n {
                    let x: Vec<f64> = (0..n)
                        .map(|j| simplex[0][j] + 0.5 * (simplex[i][j] - simplex[0][j]))
                        .collect();
                    fv[i] = eval(&x);
                    simplex[i] = x;
                }
            }
        }
    }
    let best = (0..=n).min_by(|&a, &b| fv[a].total_cmp(&fv[b])).unwrap_or(0);
    (simplex[best].clone(), fv[best])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_rosenbrock_minimum() {
        let mut f = |x: &[f64]| 100.0 * (x[1] - x[0] * x[0]).powi(2) + (1.0 - x[0]).powi(2);
        let (x, v) = nelder_mead(&mut f, &[-1.2, 1.0], 0.5, -5.0, 5.0, 5000, 1e-14);
        assert!(v < 1e-8 && (x[0] - 1.0).abs() < 1e-3 && (x[1] - 1.0).abs() < 2e-3, "{x:?} {v}");
    }
}
