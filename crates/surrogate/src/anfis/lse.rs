//! Least-squares estimation of the consequent parameters (forward half of the hybrid rule,
//! docs/theory/anfis.md Eqs. 6–8, Jang 1993 §IV).
//!
//! With the premises fixed the output is linear in θ = [p₁ … pₙ s]ᵣ for every rule r:
//! o = a(x)ᵀθ with a(x) = [w̄₁ x̄, …, w̄_R x̄], x̄ = [x, 1]. Stacking the rows of all samples
//! gives A θ ≈ y, solved in the least-squares sense.

use super::data::Dataset;
use super::error::AnfisError;
use super::forward::Workspace;
use super::model::Anfis;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// How the consequent least-squares problem A θ ≈ y is solved.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "method", rename_all = "snake_case")]
pub enum LseMethod {
    /// Householder QR of A (stable; cond(A) not squared). Rank-deficient A (a rule that never
    /// fires on the data) falls back to the minimum-norm SVD solution.
    Qr,
    /// Normal equations with column equilibration, (D AᵀA D + λI) z = D Aᵀy, θ = D z,
    /// D = diag(1/‖aₖ‖), by Cholesky with λ = 1e-15; falls
    /// back to QR when the Cholesky factorisation fails or its pivots show cond(A) above about
    /// 1e7 (rank deficiency, e.g. duplicate rules); two steps of iterative refinement on the
    /// residual follow. Fastest for many samples.
    #[default]
    NormalEquations,
    /// Recursive (sequential) least squares, Jang 1993 Eq. (14): S₀ = γI, θ₀ = 0, one sample
    /// at a time. Approaches the batch solution as γ → ∞.
    Recursive {
        /// Initial covariance scale γ (large, e.g. 1e6).
        gamma: f64,
    },
}

/// Fills the design matrix A (samples × rules·(inputs+1)): row p is
/// [w̄₁ x̄ₚ, …, w̄_R x̄ₚ] with x̄ = [x, 1] (Eq. 6). A sample where no rule fires gets w̄ = 1/R.
pub fn design_matrix(model: &Anfis, data: &Dataset) -> Result<DMatrix<f64>, AnfisError> {
    model.check_columns(data)?;
    let mut ws = Workspace::new(model);
    let n = model.inputs().len();
    let per = n + 1;
    let r = model.n_rules();
    let mut a = DMatrix::zeros(data.n_samples(), r * per);
    for (p, (x, _)) in data.rows().enumerate() {
        let sw = model.fire(x, &mut ws);
        let inv = if sw > 0.0 { 1.0 / sw } else { 0.0 };
        for (i, w) in ws.w.iter().enumerate() {
            let wb = if sw > 0.0 { w * inv } else { 1.0 / r as f64 };
            for (j, xj) in x.iter().enumerate() {
                a[(p, i * per + j)] = wb * xj; // ok: p < rows, i*per+j < cols by construction
            }
            a[(p, i * per + n)] = wb; // ok: as above
        }
    }
    Ok(a)
}

/// Solves A θ ≈ y by `method`; θ has A's column count.
pub fn solve(a: DMatrix<f64>, y: &[f64], method: LseMethod) -> Result<Vec<f64>, AnfisError> {
    let (rows, cols) = a.shape();
    if y.len() != rows {
        return Err(AnfisError::Shape(format!("{} targets for {} rows", y.len(), rows)));
    }
    if rows < cols {
        return Err(AnfisError::LeastSquares(format!(
            "{rows} equations for {cols} unknowns (underdetermined)"
        )));
    }
    let b = DVector::from_column_slice(y);
    let theta = match method {
        LseMethod::Qr => solve_qr(a, b)?,
        LseMethod::NormalEquations => {
            // equilibrated normal equations: G = D AᵀA D with D = diag(1/‖aₖ‖), so that
            // columns of very different scale (angle vs acceleration) do not inflate cond
            // Aᵀ explicitly: the blocked GEMM of Aᵀ·A is several times faster than tr_mul
            let at = a.transpose();
            let mut g = &at * &a;
            let d: Vec<f64> = (0..cols)
                .map(|k| {
                    let n = g[(k, k)].sqrt(); // ok: k < cols
                    if n > 0.0 { 1.0 / n } else { 1.0 }
                })
                .collect();
            for j in 0..cols {
                for i in 0..cols {
                    g[(i, j)] *= d[i] * d[j]; // ok: i, j < cols
                }
                g[(j, j)] += 1e-15; // λ relative to the unit diagonal
            }
            // a pivot of L below 1e-7 of the largest means cond(AD) ≳ 1e7: the normal
            // equations lose too many digits, and a (numerically) rank-deficient A needs the
            // minimum-norm solution, so QR/SVD takes over
            let chol = g.cholesky().filter(|ch| {
                let l = ch.l_dirty();
                let diag = (0..cols).map(|k| l[(k, k)].abs()); // ok: k < cols
                let (lo, hi) =
                    diag.fold((f64::INFINITY, 0.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
                lo > 1e-7 * hi
            });
            // θ = D G⁻¹ D Aᵀ r
            let step = |ch: &nalgebra::Cholesky<f64, nalgebra::Dyn>, r: &DVector<f64>| {
                let mut z = &at * r;
                for (zk, dk) in z.iter_mut().zip(&d) {
                    *zk *= dk;
                }
                let mut z = ch.solve(&z);
                for (zk, dk) in z.iter_mut().zip(&d) {
                    *zk *= dk;
                }
                z
            };
            match chol {
                Some(ch) => {
                    // two steps of iterative refinement, θ ← θ + D G⁻¹ D Aᵀ(y − Aθ):
                    // recovers the accuracy the squared condition number costs and removes
                    // the bias of λ when AᵀA is regular
                    let mut theta = step(&ch, &b);
                    for _ in 0..2 {
                        let r = &b - &a * &theta;
                        theta += step(&ch, &r);
                    }
                    theta
                }
                None => solve_qr(a, b)?,
            }
        }
        LseMethod::Recursive { gamma } => {
            if !(gamma.is_finite() && gamma > 0.0) {
                return Err(AnfisError::Setting {
                    name: "recursive LSE gamma",
                    value: gamma.to_string(),
                    hint: "must be a positive finite number, e.g. 1e6",
                });
            }
            solve_recursive(&a, &b, gamma)
        }
    };
    if theta.iter().any(|v| !v.is_finite()) {
        return Err(AnfisError::LeastSquares(
            "solution is not finite; the inputs may be badly scaled or collinear".into(),
        ));
    }
    Ok(theta.as_slice().to_vec())
}

/// θ = R⁻¹ (Qᵀ y)[..M]; minimum-norm SVD solution when R has a (relatively) zero pivot.
fn solve_qr(a: DMatrix<f64>, mut b: DVector<f64>) -> Result<DVector<f64>, AnfisError> {
    let cols = a.ncols();
    let qr = a.clone().qr();
    let r = qr.r();
    let dmax = (0..cols).map(|k| r[(k, k)].abs()).fold(0.0, f64::max); // ok: k < cols
    let rank_ok = (0..cols).all(|k| r[(k, k)].abs() > 1e-12 * dmax); // ok: k < cols
    if rank_ok {
        qr.q_tr_mul(&mut b);
        let qtb = b.rows(0, cols).into_owned();
        if let Some(x) = r.solve_upper_triangular(&qtb) {
            return Ok(x);
        }
    }
    let svd = a.svd(true, true);
    let eps = 1e-12 * svd.singular_values.max();
    svd.solve(&DVector::from_column_slice(b.as_slice()), eps)
        .map_err(|e| AnfisError::LeastSquares(e.to_string()))
}

/// Jang 1993 Eq. (14): Sₚ₊₁ = Sₚ − Sₚaaᵀ Sₚ/(1 + aᵀSₚa), θₚ₊₁ = θₚ + Sₚ₊₁ a (y − aᵀθₚ).
fn solve_recursive(a: &DMatrix<f64>, b: &DVector<f64>, gamma: f64) -> DVector<f64> {
    let m = a.ncols();
    let mut s = DMatrix::<f64>::identity(m, m) * gamma;
    let mut theta = DVector::<f64>::zeros(m);
    let mut sa = DVector::<f64>::zeros(m);
    for p in 0..a.nrows() {
        let row = a.row(p).transpose();
        s.mul_to(&row, &mut sa);
        let denom = 1.0 + row.dot(&sa);
        // S ← S − (S a)(S a)ᵀ / (1 + aᵀ S a)   (S symmetric)
        s.ger(-1.0 / denom, &sa, &sa, 1.0);
        let e = b[p] - row.dot(&theta); // ok: p < rows = b.len()
        s.mul_to(&row, &mut sa);
        theta.axpy(e, &sa, 1.0);
    }
    theta
}

/// Least-squares consequents for the model's current premises on `data`; the model is not
/// changed. Errors when there are fewer samples than consequent parameters.
pub fn estimate_consequents(
    model: &Anfis,
    data: &Dataset,
    method: LseMethod,
) -> Result<Vec<f64>, AnfisError> {
    let m = model.n_consequent_params();
    if data.n_samples() < m {
        return Err(AnfisError::TooFewSamples {
            samples: data.n_samples(),
            parameters: m,
            rules: model.n_rules(),
            per_rule: model.inputs().len() + 1,
        });
    }
    solve(design_matrix(model, data)?, data.y(), method)
}
