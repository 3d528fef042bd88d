//! Fitting and prediction of an ordinary-kriging model.
//!
//! Correlation `R(z, z') = exp(−Σₖ θₖ (zₖ − z'ₖ)²)` in coded inputs (as for response surfaces);
//! outputs are standardised. For given θ the mean and variance have closed forms,
//! `μ̂ = 1ᵀR⁻¹y / 1ᵀR⁻¹1`, `σ̂² = (y − 1μ̂)ᵀR⁻¹(y − 1μ̂)/n`, and θ maximises the concentrated
//! log-likelihood `ln L = −(n/2) ln σ̂² − ½ ln|R|` (Eq. 18), searched over log₁₀θ ∈ [−3, 3] by
//! Nelder–Mead from three starts. Predictor `ŷ(x) = μ̂ + rᵀR⁻¹(y − 1μ̂)` (Eq. 19); mean squared
//! error `s²(x) = σ̂²[1 − rᵀR⁻¹r + (1 − 1ᵀR⁻¹r)²/(1ᵀR⁻¹1)]` (Eq. 20).

use super::nelder_mead::nelder_mead;
use crate::Surrogate;
use crate::rsm::RsmError;
use crate::rsm::distributions::normal_quantile;
use crate::rsm::fit::{check_data, coding};
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// Settings of a Kriging fit.
#[derive(Debug, Clone, PartialEq)]
pub struct KrigingSettings {
    /// Nugget added to the correlation diagonal (relative to the process variance), for
    /// conditioning; 1e-8 keeps the model an interpolator to ~1e-8 of the output spread.
    pub nugget: f64,
    /// Nelder–Mead iterations per start.
    pub max_iter: usize,
}

impl Default for KrigingSettings {
    fn default() -> Self {
        KrigingSettings { nugget: 1e-8, max_iter: 400 }
    }
}

/// A fitted Kriging model of one output.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Kriging {
    /// Input names, in order.
    pub input_names: Vec<String>,
    /// Output name.
    pub output_name: String,
    /// Coding centre of each input.
    pub center: Vec<f64>,
    /// Coding half-range of each input.
    pub half_range: Vec<f64>,
    /// Correlation parameters θₖ (per coded input; length scale ℓₖ = 1/√(2θₖ)).
    pub theta: Vec<f64>,
    /// Nugget used.
    pub nugget: f64,
    /// Mean μ̂ (output units).
    pub mean: f64,
    /// Process variance σ̂² (output units²).
    pub variance: f64,
    /// Output standardisation: mean and standard deviation of the samples.
    pub y_shift: f64,
    /// See `y_shift`.
    pub y_scale: f64,
    /// Coded training inputs.
    pub z_train: Vec<Vec<f64>>,
    /// Weights R⁻¹(ỹ − 1μ̃) of the standardised outputs.
    pub weights: Vec<f64>,
    /// Lower Cholesky factor of R, n×n row-major.
    pub chol: Vec<f64>,
    /// 1ᵀR⁻¹1.
    pub one_rinv_one: f64,
    /// Concentrated log-likelihood at θ.
    pub log_likelihood: f64,
    /// Leave-one-out residuals (closed form, θ fixed: eᵢ = [R⁻¹(ỹ − 1μ̃)]ᵢ / [R⁻¹]ᵢᵢ), output units.
    pub loo_residuals: Vec<f64>,
    /// Predicted R² from the leave-one-out residuals, 1 − Σeᵢ²/SS_T.
    pub r2_predicted: f64,
}

struct Factorised {
    chol: DMatrix<f64>,
    mu: f64,
    sigma2: f64,
    one_rinv_one: f64,
    loglik: f64,
}

fn factorise(z: &[Vec<f64>], y: &DVector<f64>, theta: &[f64], nugget: f64) -> Option<Factorised> {
    let n = z.len();
    let r = DMatrix::from_fn(n, n, |i, j| {
        let d: f64 =
            theta.iter().zip(z[i].iter().zip(&z[j])).map(|(t, (a, b))| t * (a - b).powi(2)).sum();
        (-d).exp() + if i == j { nugget } else { 0.0 }
    });
    let ch = r.cholesky()?;
    let ones = DVector::from_element(n, 1.0);
    let ri1 = ch.solve(&ones);
    let riy = ch.solve(y);
    let one_rinv_one = ones.dot(&ri1);
    let mu = ones.dot(&riy) / one_rinv_one;
    let res = y - &ones * mu;
    let sigma2 = res.dot(&ch.solve(&res)) / n as f64;
    let l = ch.l();
    let ln_det: f64 = 2.0 * (0..n).map(|i| l[(i, i)].ln()).sum::<f64>();
    let loglik = -0.5 * n as f64 * sigma2.ln() - 0.5 * ln_det;
    (loglik.is_finite() && sigma2 > 0.0).then_some(Factorised {
        chol: l,
        mu,
        sigma2,
        one_rinv_one,
        loglik,
    })
}

/// Fits a Kriging model to rows `x` (natural units) and outputs `y`.
pub fn fit_kriging(
    x: &[Vec<f64>],
    y: &[f64],
    input_names: &[String],
    output_name: &str,
    settings: &KrigingSettings,
) -> Result<Kriging, RsmError> {
    check_data(x, y, input_names, output_name)?;
    let n = x.len();
    let k = input_names.len();
    if n < 3 {
        return Err(RsmError::TooFewSamples {
            what: format!("Kriging model of {output_name}"),
            n,
            needed: 3,
        });
    }
    if n > 2000 {
        return Err(RsmError::Numerical(format!(
            "{n} samples is too many for exact Kriging (limit 2000)"
        )));
    }
    let (center, half_range) = coding(x, input_names)?;
    let z: Vec<Vec<f64>> = x
        .iter()
        .map(|r| {
            r.iter().zip(center.iter().zip(&half_range)).map(|(v, (c, h))| (v - c) / h).collect()
        })
        .collect();
    let y_shift = y.iter().sum::<f64>() / n as f64;
    let y_scale = (y.iter().map(|v| (v - y_shift).powi(2)).sum::<f64>() / n as f64).sqrt();
    let y_scale = if y_scale > 0.0 { y_scale } else { 1.0 };
    let ys = DVector::from_iterator(n, y.iter().map(|v| (v - y_shift) / y_scale));
    // maximise ln L over ψ = log₁₀θ
    let mut neg = |psi: &[f64]| {
        let th: Vec<f64> = psi.iter().map(|p| 10f64.powf(*p)).collect();
        factorise(&z, &ys, &th, settings.nugget).map_or(f64::INFINITY, |f| -f.loglik)
    };
    let mut best: Option<(Vec<f64>, f64)> = None;
    for start in [-1.0, 0.0, 1.0] {
        let (p, v) =
            nelder_mead(&mut neg, &vec![start; k], 0.5, -3.0, 3.0, settings.max_iter, 1e-9);
        if best.as_ref().is_none_or(|b| v < b.1) {
            best = Some((p, v));
        }
    }
    let (psi, _) = best.ok_or_else(|| RsmError::Numerical("no likelihood evaluation".into()))?;
    let theta: Vec<f64> = psi.iter().map(|p| 10f64.powf(*p)).collect();
    let fz = factorise(&z, &ys, &theta, settings.nugget).ok_or_else(|| {
        RsmError::Numerical(format!("{output_name}: the Kriging correlation matrix is not positive definite; duplicate design points? raise the nugget"))
    })?;
    let ones = DVector::from_element(n, 1.0);
    let res = &ys - &ones * fz.mu;
    let ch = nalgebra::Cholesky::pack_dirty(fz.chol.clone());
    let w = ch.solve(&res);
    let rinv = ch.inverse();
    let loo: Vec<f64> = (0..n).map(|i| w[i] / rinv[(i, i)] * y_scale).collect();
    let sst: f64 = y.iter().map(|v| (v - y_shift).powi(2)).sum();
    let r2_predicted = 1.0 - loo.iter().map(|e| e * e).sum::<f64>() / sst;
    Ok(Kriging {
        input_names: input_names.to_vec(),
        output_name: output_name.to_string(),
        center,
        half_range,
        theta,
        nugget: settings.nugget,
        mean: y_shift + y_scale * fz.mu,
        variance: fz.sigma2 * y_scale * y_scale,
        y_shift,
        y_scale,
        z_train: z,
        weights: w.iter().copied().collect(),
        chol: (0..n * n).map(|idx| fz.chol[(idx / n, idx % n)]).collect(),
        one_rinv_one: fz.one_rinv_one,
        log_likelihood: fz.loglik,
        loo_residuals: loo,
        r2_predicted,
    })
}

impl Kriging {
    fn correlation(&self, x: &[f64], zi: &[f64]) -> f64 {
        let mut d = 0.0;
        for k in 0..self.theta.len() {
            let z = match (x.get(k), self.center.get(k), self.half_range.get(k), zi.get(k)) {
                (Some(x), Some(c), Some(h), Some(t)) => (x - c) / h - t,
                _ => f64::NAN,
            };
            d += self.theta[k] * z * z;
        }
        (-d).exp()
    }

    /// Kriging mean squared error s²(x) (output units², Eq. 20).
    pub fn mse(&self, x: &[f64]) -> f64 {
        let n = self.z_train.len();
        if self.chol.len() != n * n {
            return f64::NAN;
        }
        let l = DMatrix::from_row_slice(n, n, &self.chol);
        let r = DVector::from_iterator(n, self.z_train.iter().map(|zi| self.correlation(x, zi)));
        let ch = nalgebra::Cholesky::pack_dirty(l);
        let rir = ch.solve(&r);
        let one_rir: f64 = rir.iter().sum();
        let s2 = self.variance / (self.y_scale * self.y_scale)
            * (1.0 + self.nugget - r.dot(&rir) + (1.0 - one_rir).powi(2) / self.one_rinv_one);
        (s2.max(0.0)) * self.y_scale * self.y_scale
    }

    /// Prediction interval `ŷ ± z_{(1+level)/2} s(x)` (normal, Eq. 20).
    pub fn prediction_interval(&self, x: &[f64], level: f64) -> Option<(f64, f64)> {
        let half = normal_quantile(0.5 * (1.0 + level)) * self.mse(x).sqrt();
        let y = self.predict(x);
        half.is_finite().then_some((y - half, y + half))
    }
}

impl Surrogate for Kriging {
    fn n_inputs(&self) -> usize {
        self.input_names.len()
    }
    fn input_names(&self) -> &[String] {
        &self.input_names
    }
    fn output_name(&self) -> &str {
        &self.output_name
    }
    /// ŷ = μ̂ + σ_y Σᵢ wᵢ R(x, xᵢ); no allocation.
    fn predict(&self, x: &[f64]) -> f64 {
        let mut s = 0.0;
        for (zi, w) in self.z_train.iter().zip(&self.weights) {
            s += w * self.correlation(x, zi);
        }
        self.mean + self.y_scale * s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    type TestResult = Result<(), Box<dyn std::error::Error>>;

    fn data() -> (Vec<Vec<f64>>, Vec<f64>) {
        let x: Vec<Vec<f64>> = (0..12).map(|i| vec![i as f64 / 11.0 * 4.0]).collect();
        let y = x.iter().map(|r| (1.5 * r[0]).sin() + 0.2 * r[0]).collect();
        (x, y)
    }

    #[test]
    fn interpolates_and_predicts_a_smooth_function() -> TestResult {
        let (x, y) = data();
        let m = fit_kriging(&x, &y, &["x".into()], "y", &KrigingSettings::default())?;
        for (xi, yi) in x.iter().zip(&y) {
            // the nugget (1e-8) on an ill-conditioned R lets the fit deviate slightly from the data
            assert!((m.predict(xi) - yi).abs() < 1e-4, "{} vs {yi}", m.predict(xi));
            assert!(m.mse(xi) < 1e-6);
        }
        // between samples: close to the function, with a non-zero error estimate
        let xm = [4.0f64 * 5.5 / 11.0];
        let truth = (1.5 * xm[0]).sin() + 0.2 * xm[0];
        assert!((m.predict(&xm) - truth).abs() < 1e-2);
        assert!(m.mse(&xm) > 0.0);
        let (lo, hi) = m.prediction_interval(&xm, 0.95).ok_or("no prediction interval")?;
        assert!(lo < truth && truth < hi);
        Ok(())
    }

    #[test]
    fn theta_is_a_likelihood_maximum() -> TestResult {
        let (x, y) = data();
        let m = fit_kriging(&x, &y, &["x".into()], "y", &KrigingSettings::default())?;
        let ys = DVector::from_iterator(y.len(), y.iter().map(|v| (v - m.y_shift) / m.y_scale));
        for f in [0.8, 1.25] {
            let other = factorise(&m.z_train, &ys, &[m.theta[0] * f], m.nugget)
                .ok_or("R is not positive definite")?;
            assert!(
                other.loglik <= m.log_likelihood + 1e-9,
                "θ·{f}: {} > {}",
                other.loglik,
                m.log_likelihood
            );
        }
        Ok(())
    }

    #[test]
    fn loo_residual_closed_form_matches_refit_with_fixed_theta() -> TestResult {
        let (x, y) = data();
        let m = fit_kriging(&x, &y, &["x".into()], "y", &KrigingSettings::default())?;
        // refit without sample 3 with the same θ and the same (GLS) mean, predict sample 3
        let i = 3;
        let zs: Vec<Vec<f64>> =
            m.z_train.iter().enumerate().filter(|(j, _)| *j != i).map(|(_, z)| z.clone()).collect();
        let ys: Vec<f64> = y
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != i)
            .map(|(_, v)| (v - m.y_shift) / m.y_scale)
            .collect();
        let n = zs.len();
        let r = DMatrix::from_fn(n, n, |a, b| {
            (-m.theta[0] * (zs[a][0] - zs[b][0]).powi(2)).exp()
                + if a == b { m.nugget } else { 0.0 }
        });
        let mu = (m.mean - m.y_shift) / m.y_scale;
        let w = r
            .cholesky()
            .ok_or("R is not positive definite")?
            .solve(&DVector::from_iterator(n, ys.iter().map(|v| v - mu)));
        let pred: f64 = mu
            + zs.iter()
                .zip(w.iter())
                .map(|(z, w)| w * (-m.theta[0] * (z[0] - m.z_train[i][0]).powi(2)).exp())
                .sum::<f64>();
        let e = y[i] - (m.y_shift + m.y_scale * pred);
        assert!(
            (e - m.loo_residuals[i]).abs() < 1e-6 * (1.0 + e.abs()),
            "{e} vs {}",
            m.loo_residuals[i]
        );
        Ok(())
    }
}
