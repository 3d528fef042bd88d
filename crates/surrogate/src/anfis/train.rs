//! Hybrid learning (Jang 1993; seed 000 §4): each epoch a forward pass with least-squares
//! consequents, then a backward pass with one gradient step on the premises by Jang's
//! step-size rule. With checking data, the model of least checking error is kept.

use super::backward::{GradWorkspace, premise_gradient};
use super::data::Dataset;
use super::error::AnfisError;
use super::lse::{LseMethod, estimate_consequents};
use super::model::Anfis;
use super::step::StepSize;
use serde::{Deserialize, Serialize};

/// Settings of [`train`]. Defaults follow MATLAB's `anfis`: initial step 0.01, rates 1.1/0.9.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrainOptions {
    /// Number of epochs (each: one LSE and one premise step).
    pub epochs: usize,
    /// Initial step size k₀ (Eq. 14), premise-parameter units.
    pub step_size: f64,
    /// Factor on k after 4 consecutive error decreases.
    pub step_increase: f64,
    /// Factor on k after 2 increase–decrease alternations.
    pub step_decrease: f64,
    /// Stop when the training RMSE falls to this value (output unit); 0 disables.
    pub error_goal: f64,
    /// How the consequents are estimated.
    pub lse: LseMethod,
    /// Adapt the premises (hybrid rule); `false` = least squares only.
    pub learn_premises: bool,
}

impl Default for TrainOptions {
    fn default() -> Self {
        TrainOptions {
            epochs: 100,
            step_size: 0.01,
            step_increase: 1.1,
            step_decrease: 0.9,
            error_goal: 0.0,
            lse: LseMethod::default(),
            learn_premises: true,
        }
    }
}

impl TrainOptions {
    fn validate(&self) -> Result<(), AnfisError> {
        let bad = |name, v: f64, hint| AnfisError::Setting { name, value: v.to_string(), hint };
        if self.epochs == 0 {
            return Err(bad("epochs", 0.0, "must be at least 1"));
        }
        if !(self.step_size.is_finite() && self.step_size > 0.0) {
            return Err(bad("step_size", self.step_size, "must be positive and finite"));
        }
        if !(self.step_increase >= 1.0 && self.step_increase.is_finite()) {
            return Err(bad("step_increase", self.step_increase, "must be ≥ 1"));
        }
        if !(self.step_decrease > 0.0 && self.step_decrease <= 1.0) {
            return Err(bad("step_decrease", self.step_decrease, "must be in (0, 1]"));
        }
        if !(self.error_goal >= 0.0 && self.error_goal.is_finite()) {
            return Err(bad("error_goal", self.error_goal, "must be ≥ 0"));
        }
        Ok(())
    }
}

/// Per-epoch history and the epoch whose model was kept.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct TrainReport {
    /// Training RMSE after each epoch's least-squares step (output unit).
    pub train_rmse: Vec<f64>,
    /// Checking RMSE of the same model each epoch (empty without checking data).
    pub check_rmse: Vec<f64>,
    /// Step size k used for each epoch's premise step.
    pub step_size: Vec<f64>,
    /// 0-based epoch of the model returned (least checking error, or least training error).
    pub best_epoch: usize,
    /// Training RMSE of the returned model.
    pub best_train_rmse: f64,
    /// Checking RMSE of the returned model (NaN without checking data).
    pub best_check_rmse: f64,
}

/// Trains `model` in place by the hybrid rule on `train`, optionally watching `check`.
/// On return the model holds the parameters of the epoch with least checking error (least
/// training error without checking data), as MATLAB's `anfis` does.
///
/// Errors: column names differing from the model's, fewer training samples than consequent
/// parameters, bad settings, a least-squares failure.
pub fn train(
    model: &mut Anfis,
    train: &Dataset,
    check: Option<&Dataset>,
    opts: &TrainOptions,
) -> Result<TrainReport, AnfisError> {
    opts.validate()?;
    model.check_columns(train)?;
    if let Some(c) = check {
        model.check_columns(c)?;
    }
    let n_train = train.n_samples() as f64;
    let mut report = TrainReport { best_check_rmse: f64::NAN, ..Default::default() };
    let mut best: Option<(f64, Anfis)> = None;
    let mut step = StepSize::new(opts.step_size, opts.step_increase, opts.step_decrease);
    let mut gws = GradWorkspace::new(model);
    let mut grad = vec![0.0; model.n_premise_params()];
    let mut premise = model.premise_params();
    for epoch in 0..opts.epochs {
        // forward pass: consequents by least squares for the current premises
        let theta = estimate_consequents(model, train, opts.lse)?;
        model.set_consequent_params(&theta)?;
        // backward pass: E and ∂E/∂α with the new consequents
        let sse = premise_gradient(model, train, &mut gws, &mut grad)?;
        let rmse = (sse / n_train).sqrt();
        report.train_rmse.push(rmse);
        report.step_size.push(step.k());
        let score = match check {
            Some(c) => {
                let e = model.rmse(c);
                report.check_rmse.push(e);
                e
            }
            None => rmse,
        };
        if best.as_ref().is_none_or(|(s, _)| score < *s) {
            best = Some((score, model.clone()));
            report.best_epoch = epoch;
        }
        if rmse <= opts.error_goal || !opts.learn_premises || epoch + 1 == opts.epochs {
            break;
        }
        // Δα = −k ∇E / ‖∇E‖ (Eq. 14)
        let norm = grad.iter().map(|g| g * g).sum::<f64>().sqrt();
        if norm > 0.0 && norm.is_finite() {
            let eta = step.k() / norm;
            for (a, g) in premise.iter_mut().zip(&grad) {
                *a -= eta * g;
            }
            model.set_premise_params(&premise)?;
            premise = model.premise_params(); // widths may have been clamped
        }
        step.record(rmse);
    }
    if let Some((_, m)) = best {
        *model = m;
    }
    report.best_train_rmse = model.rmse(train);
    if let Some(c) = check {
        report.best_check_rmse = model.rmse(c);
    }
    Ok(report)
}
