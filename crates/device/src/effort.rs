//! Static muscular effort and its response-surface study (seed 001,
//! `001_94cce2797cee93b4.txt`, "Response Surface Analysis", Eqs. 2–9).
//!
//! - **TME** (Eq. 2): the total muscular effort index `TME = Σ τᵢ²` over the independent joint
//!   torques at static conditions (`q̇ = q̈ = 0`, so `τ = Gᵀ g(q)`, gravity only) [N² m²].
//! - **The 2ᵏ study** (Eqs. 4–9): at an instant of swing, each of `k` factors (coordinates) at a
//!   low and a high level, all `2ᵏ` combinations (a full factorial), TME at each design point,
//!   and the first-order regression `TME = β₀ + Σ βᵢ θᵢ` by least squares, in coded units
//!   (`xᵢ = (θᵢ − mᵢ)/hᵢ ∈ {−1, +1}`, `mᵢ` the centre and `hᵢ` the half-range) and in natural
//!   units (`βᵢ^nat = βᵢ^coded / hᵢ`, `β₀^nat = β₀^coded − Σ βᵢ^coded mᵢ / hᵢ`), with R² and each
//!   coefficient's t-statistic (`n − k − 1` residual degrees of freedom).
//!
//! Theory: docs/theory/coupling.md (TME and the study).

use crate::DeviceError;
use exodyn_dynamics::{CoupledModel, Workspace};
use exodyn_model::Model;
use nalgebra::{DMatrix, DVector};

/// Evaluates TME at static states of a (possibly coupled) model; buffers allocated once.
pub struct StaticEffort {
    coupled: CoupledModel,
    ws: Workspace,
    zeros: Vec<f64>,
    q: Vec<f64>,
    /// Independent torques at the last state [N m or N].
    tau: Vec<f64>,
}

impl StaticEffort {
    /// For `model` with its couplings already resolved in `coupled`.
    pub fn new(model: &Model, coupled: CoupledModel) -> StaticEffort {
        StaticEffort {
            ws: Workspace::new(model),
            zeros: vec![0.0; model.nv()],
            q: vec![0.0; model.nq()],
            tau: vec![0.0; coupled.independent_dofs().len()],
            coupled,
        }
    }

    /// The couplings (and the independent DOF order of [`StaticEffort::torques`]).
    pub fn coupled(&self) -> &CoupledModel {
        &self.coupled
    }

    /// TME at configuration `q` (length nq; dependent coordinates recomputed) [N² m²].
    pub fn tme(&mut self, model: &Model, q: &[f64]) -> Result<f64, DeviceError> {
        if q.len() != model.nq() {
            return Err(DeviceError::Mismatch {
                what: format!("a state has {} coordinates, model needs {}", q.len(), model.nq()),
            });
        }
        self.q.copy_from_slice(q);
        self.coupled.complete_positions(&mut self.q);
        let (tau, _) = self.coupled.inverse_dynamics(
            model,
            &mut self.ws,
            &self.q,
            &self.zeros,
            &self.zeros,
            None,
        )?;
        self.tau.copy_from_slice(tau);
        Ok(self.tau.iter().map(|t| t * t).sum())
    }

    /// The independent static torques of the last [`StaticEffort::tme`] call, in
    /// [`CoupledModel::independent_dofs`] order [N m or N].
    pub fn torques(&self) -> &[f64] {
        &self.tau
    }
}

/// A factor of a two-level design: its low and high level (natural units, e.g. rad).
#[derive(Debug, Clone, PartialEq)]
pub struct Factor {
    /// Name (a coordinate of the model).
    pub name: String,
    /// Low level.
    pub low: f64,
    /// High level.
    pub high: f64,
}

impl Factor {
    /// Centre `m = (low + high)/2`.
    pub fn centre(&self) -> f64 {
        0.5 * (self.low + self.high)
    }
    /// Half-range `h = (high − low)/2`.
    pub fn half_range(&self) -> f64 {
        0.5 * (self.high - self.low)
    }
}

/// The `2ᵏ` full factorial in coded units (±1), standard (Yates) order: the first factor
/// alternates fastest. `k` at most 16.
pub fn full_factorial(k: usize) -> Result<Vec<Vec<f64>>, DeviceError> {
    if k == 0 || k > 16 {
        return Err(DeviceError::InvalidInput {
            what: format!("{k} factors"),
            hint: "a two-level full factorial needs 1 to 16 factors".into(),
        });
    }
    Ok((0..1usize << k)
        .map(|run| (0..k).map(|i| if run >> i & 1 == 1 { 1.0 } else { -1.0 }).collect())
        .collect())
}

/// A first-order regression `y = β₀ + Σ βᵢ xᵢ`.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearFit {
    /// Factor names, in coefficient order after the intercept.
    pub names: Vec<String>,
    /// Coefficients in natural units: `[β₀, β₁, …]` (β₀ in y's unit, βᵢ in y per factor unit).
    pub natural: Vec<f64>,
    /// Coefficients in coded units (y's unit): `[β₀, β₁, …]`.
    pub coded: Vec<f64>,
    /// t-statistics of the natural-unit coefficients (the slopes' equal the coded ones'; the
    /// intercepts' differ). Infinite when the residuals vanish.
    pub t_natural: Vec<f64>,
    /// t-statistics of the coded-unit coefficients.
    pub t_coded: Vec<f64>,
    /// Coefficient of determination.
    pub r2: f64,
    /// Residual standard deviation (y's unit), with `n − k − 1` degrees of freedom.
    pub residual_sd: f64,
    /// Residual degrees of freedom `n − k − 1`.
    pub dof: usize,
}

impl LinearFit {
    /// Prediction at natural-unit factor values.
    pub fn predict_natural(&self, x: &[f64]) -> f64 {
        self.natural[0] + self.natural[1..].iter().zip(x).map(|(b, v)| b * v).sum::<f64>()
    }
    /// Prediction at coded factor values.
    pub fn predict_coded(&self, x: &[f64]) -> f64 {
        self.coded[0] + self.coded[1..].iter().zip(x).map(|(b, v)| b * v).sum::<f64>()
    }
}

/// Least-squares first-order fit of `y` on the coded design `coded` (rows of ±1 or any coded
/// values; `factors` give the natural units). Solved by QR of the coded design matrix.
pub fn fit_linear(
    factors: &[Factor],
    coded: &[Vec<f64>],
    y: &[f64],
) -> Result<LinearFit, DeviceError> {
    let (n, k) = (coded.len(), factors.len());
    if y.len() != n || coded.iter().any(|r| r.len() != k) {
        return Err(DeviceError::Mismatch {
            what: format!("{n} design rows of {k} factors and {} responses", y.len()),
        });
    }
    if n < k + 2 {
        return Err(DeviceError::TooFewSamples {
            found: n,
            needed: k + 2,
            context: " design points for a first-order fit with residual degrees of freedom".into(),
        });
    }
    if let Some(f) =
        factors.iter().find(|f| !(f.half_range().abs() > 0.0 && f.half_range().is_finite()))
    {
        return Err(DeviceError::InvalidInput {
            what: format!("factor {} from {} to {}", f.name, f.low, f.high),
            hint: "the low and high levels must differ".into(),
        });
    }
    let x = DMatrix::from_fn(n, k + 1, |r, c| if c == 0 { 1.0 } else { coded[r][c - 1] });
    let yv = DVector::from_column_slice(y);
    // thin QR: X = Q R, β = R⁻¹ Qᵀ y
    let qr = x.clone().qr();
    let (q, r) = (qr.q(), qr.r());
    let scale = (0..=k).map(|i| r[(i, i)].abs()).fold(0.0, f64::max);
    let rank_deficient = || DeviceError::InvalidInput {
        what: "the design matrix".into(),
        hint: "it is rank deficient: the factors are not varied independently".into(),
    };
    if (0..=k).any(|i| r[(i, i)].abs() <= 1e-12 * scale) {
        return Err(rank_deficient());
    }
    let beta = r.solve_upper_triangular(&(q.transpose() * &yv)).ok_or_else(rank_deficient)?;
    let resid = &yv - &x * &beta;
    let dof = n - k - 1;
    let sse = resid.norm_squared();
    let mean = y.iter().sum::<f64>() / n as f64;
    let sst: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
    let r2 = if sst > 0.0 { 1.0 - sse / sst } else { 1.0 };
    let s2 = sse / dof as f64;
    let xtx_inv = (x.transpose() * &x).try_inverse().ok_or_else(|| DeviceError::InvalidInput {
        what: "the design matrix".into(),
        hint: "it is rank deficient".into(),
    })?;
    let coded_b: Vec<f64> = beta.iter().copied().collect();
    // natural = A · coded: β_i^nat = β_i / h_i, β_0^nat = β_0 − Σ β_i m_i / h_i
    let mut a = DMatrix::zeros(k + 1, k + 1);
    a[(0, 0)] = 1.0;
    for (i, f) in factors.iter().enumerate() {
        a[(0, i + 1)] = -f.centre() / f.half_range();
        a[(i + 1, i + 1)] = 1.0 / f.half_range();
    }
    let natural: Vec<f64> = (&a * &beta).iter().copied().collect();
    let cov = &xtx_inv * s2;
    let cov_nat = &a * &cov * a.transpose();
    let t = |b: f64, var: f64| if var > 0.0 { b / var.sqrt() } else { b.signum() * f64::INFINITY };
    let t_coded = (0..=k).map(|i| t(coded_b[i], cov[(i, i)])).collect();
    let t_natural = (0..=k).map(|i| t(natural[i], cov_nat[(i, i)])).collect();
    Ok(LinearFit {
        names: factors.iter().map(|f| f.name.clone()).collect(),
        natural,
        coded: coded_b,
        t_natural,
        t_coded,
        r2,
        residual_sd: s2.sqrt(),
        dof,
    })
}
