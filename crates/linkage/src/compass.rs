//! Compass (pattern) search: a derivative-free local minimiser within box bounds (Kolda, Lewis &
//! Torczon 2003, SIAM Review 45:385, Algorithm 3.2). Used to polish the design NSGA-II picks.
//!
//! From x, try x ± Δ·(ub − lb)_i e_i for each coordinate; move to the first improving point,
//! otherwise halve Δ; stop when Δ < `min_step` or after `max_evals` evaluations. Infeasible
//! points (objective `None`) never improve.

/// Minimises `f` from `x0` inside `[lower, upper]`; returns the best point, its value and the
/// number of evaluations.
pub fn compass_search(
    f: &dyn Fn(&[f64]) -> Option<f64>,
    x0: &[f64],
    lower: &[f64],
    upper: &[f64],
    initial_step: f64,
    min_step: f64,
    max_evals: usize,
) -> (Vec<f64>, f64, usize) {
    let mut x = x0.to_vec();
    let Some(mut fx) = f(&x) else { return (x, f64::INFINITY, 1) };
    let mut step = initial_step;
    let mut evals = 1;
    let mut trial = x.clone();
    while step >= min_step && evals < max_evals {
        let mut improved = false;
        'dirs: for i in 0..x.len() {
            for sgn in [1.0, -1.0] {
                trial.copy_from_slice(&x);
                let span = upper[i] - lower[i];
                trial[i] = (x[i] + sgn * step * span).clamp(lower[i], upper[i]);
                if trial[i] == x[i] {
                    continue;
                }
                evals += 1;
                if let Some(ft) = f(&trial).filter(|v| *v < fx) {
                    x.copy_from_slice(&trial);
                    fx = ft;
                    improved = true;
                    break 'dirs;
                }
                if evals >= max_evals {
                    break 'dirs;
                }
            }
        }
        if !improved {
            step *= 0.5;
        }
    }
    (x, fx, evals)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_minimum_of_a_bounded_quadratic() {
        let f = |x: &[f64]| Some((x[0] - 0.3).powi(2) + 2.0 * (x[1] + 0.2).powi(2));
        let (x, fx, _) =
            compass_search(&f, &[0.9, 0.9], &[-1.0, -1.0], &[1.0, 1.0], 0.1, 1e-9, 10_000);
        assert!((x[0] - 0.3).abs() < 1e-7 && (x[1] + 0.2).abs() < 1e-7 && fx < 1e-13);
        // the bound is active when the minimum lies outside
        let g = |x: &[f64]| Some((x[0] - 3.0).powi(2));
        let (x, _, _) = compass_search(&g, &[0.0], &[-1.0], &[1.0], 0.1, 1e-9, 10_000);
        assert_eq!(x[0], 1.0);
    }
}
