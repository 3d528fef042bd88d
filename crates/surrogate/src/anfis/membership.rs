//! Membership functions of layer 1 (docs/theory/anfis.md Eqs. 1–2).
//!
//! - Generalised bell (seed 000 Eq. 9, Jang 1993): μ(x) = 1 / (1 + |(x − c)/a|^(2b)).
//! - Gaussian: μ(x) = exp(−(x − c)² / (2σ²)).
//!
//! Parameters are in the unit of the input they belong to (b is dimensionless).

use serde::{Deserialize, Serialize};

/// Smallest width (a or σ) a membership function keeps after a gradient step, relative to
/// nothing: widths are clamped to this absolute floor so μ stays finite.
pub const MIN_WIDTH: f64 = 1e-12;
/// Smallest bell exponent b kept after a gradient step.
pub const MIN_SLOPE: f64 = 1e-3;

/// Which family of membership function to build during structure identification.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum MfKind {
    /// Generalised bell (seed 000 Eq. 9), the default.
    #[default]
    Bell,
    /// Gaussian.
    Gaussian,
}

/// One membership function of one input.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum MembershipFunction {
    /// Generalised bell μ = 1 / (1 + |(x − c)/a|^(2b)): half-width `a` (> 0, input unit),
    /// slope `b` (> 0), centre `c` (input unit). μ(c ± a) = 1/2.
    Bell {
        /// Half-width at μ = 1/2, input unit.
        a: f64,
        /// Slope exponent, dimensionless.
        b: f64,
        /// Centre, input unit.
        c: f64,
    },
    /// Gaussian μ = exp(−(x − c)²/(2σ²)): centre `c`, standard deviation `sigma` (> 0).
    Gaussian {
        /// Centre, input unit.
        c: f64,
        /// Width, input unit.
        sigma: f64,
    },
}

impl MembershipFunction {
    /// Number of adjustable (premise) parameters: 3 for a bell, 2 for a Gaussian.
    pub fn n_params(&self) -> usize {
        match self {
            MembershipFunction::Bell { .. } => 3,
            MembershipFunction::Gaussian { .. } => 2,
        }
    }

    /// Centre c, input unit.
    pub fn centre(&self) -> f64 {
        match *self {
            MembershipFunction::Bell { c, .. } | MembershipFunction::Gaussian { c, .. } => c,
        }
    }

    /// Membership grade μ(x) ∈ [0, 1].
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        match *self {
            MembershipFunction::Bell { a, b, c } => {
                let d = (x - c) / a;
                // |d|^(2b) = (d²)^b
                1.0 / (1.0 + (d * d).powf(b))
            }
            MembershipFunction::Gaussian { c, sigma } => {
                let d = (x - c) / sigma;
                (-0.5 * d * d).exp()
            }
        }
    }

    /// μ(x) and its derivatives with respect to the parameters, in the order of
    /// [`MembershipFunction::params`] (bell: a, b, c; Gaussian: c, σ). `grad` must hold
    /// at least [`MembershipFunction::n_params`] values.
    ///
    /// Bell (Jang 1993): ∂μ/∂a = 2b μ(1−μ)/a, ∂μ/∂b = −2 ln|d| μ(1−μ), ∂μ/∂c = 2b μ(1−μ)/(x−c),
    /// with d = (x − c)/a (the last two are 0 at x = c, their limit for b > 1/2).
    /// Gaussian: ∂μ/∂c = μ (x−c)/σ², ∂μ/∂σ = μ (x−c)²/σ³.
    #[inline]
    pub fn eval_with_grad(&self, x: f64, grad: &mut [f64]) -> f64 {
        match *self {
            MembershipFunction::Bell { a, b, c } => {
                let d = (x - c) / a;
                let mu = 1.0 / (1.0 + (d * d).powf(b));
                let m1 = mu * (1.0 - mu);
                let (db, dc) = if d != 0.0 {
                    (-(d * d).ln() * m1, 2.0 * b * m1 / (x - c))
                } else {
                    (0.0, 0.0)
                };
                if let [ga, gb, gc, ..] = grad {
                    *ga = 2.0 * b * m1 / a;
                    *gb = db;
                    *gc = dc;
                }
                mu
            }
            MembershipFunction::Gaussian { c, sigma } => {
                let dx = x - c;
                let mu = (-0.5 * dx * dx / (sigma * sigma)).exp();
                if let [gc, gs, ..] = grad {
                    *gc = mu * dx / (sigma * sigma);
                    *gs = mu * dx * dx / (sigma * sigma * sigma);
                }
                mu
            }
        }
    }

    /// Writes the parameters into `out` (bell: a, b, c; Gaussian: c, σ).
    pub fn params(&self, out: &mut [f64]) {
        match *self {
            MembershipFunction::Bell { a, b, c } => {
                if let [pa, pb, pc, ..] = out {
                    (*pa, *pb, *pc) = (a, b, c);
                }
            }
            MembershipFunction::Gaussian { c, sigma } => {
                if let [pc, ps, ..] = out {
                    (*pc, *ps) = (c, sigma);
                }
            }
        }
    }

    /// Sets the parameters from `p` (same order as [`MembershipFunction::params`]); widths
    /// and slopes are kept positive ([`MIN_WIDTH`], [`MIN_SLOPE`]) since μ depends only on
    /// |a| and a gradient step may overshoot through zero.
    pub fn set_params(&mut self, p: &[f64]) {
        match self {
            MembershipFunction::Bell { a, b, c } => {
                if let [pa, pb, pc, ..] = p {
                    *a = pa.abs().max(MIN_WIDTH);
                    *b = pb.max(MIN_SLOPE);
                    *c = *pc;
                }
            }
            MembershipFunction::Gaussian { c, sigma } => {
                if let [pc, ps, ..] = p {
                    *c = *pc;
                    *sigma = ps.abs().max(MIN_WIDTH);
                }
            }
        }
    }

    /// Whether every parameter is finite and the widths positive.
    pub fn is_valid(&self) -> bool {
        match *self {
            MembershipFunction::Bell { a, b, c } => {
                a.is_finite() && b.is_finite() && c.is_finite() && a > 0.0 && b > 0.0
            }
            MembershipFunction::Gaussian { c, sigma } => {
                c.is_finite() && sigma.is_finite() && sigma > 0.0
            }
        }
    }

    /// A function of `kind` centred at `c` whose value is 1/2 at `c ± half_width`.
    /// For a bell that is a = half_width, b = 2 (MATLAB genfis1's default slope);
    /// for a Gaussian σ = half_width / √(2 ln 2).
    pub fn with_half_width(kind: MfKind, c: f64, half_width: f64) -> Self {
        match kind {
            MfKind::Bell => MembershipFunction::Bell { a: half_width, b: 2.0, c },
            MfKind::Gaussian => MembershipFunction::Gaussian {
                c,
                sigma: half_width / (2.0 * std::f64::consts::LN_2).sqrt(),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fd_check(mf: MembershipFunction, x: f64) {
        let n = mf.n_params();
        let mut g = [0.0; 3];
        mf.eval_with_grad(x, &mut g);
        let mut p = [0.0; 3];
        mf.params(&mut p);
        for k in 0..n {
            let h = 1e-6 * p[k].abs().max(1.0);
            let (mut pp, mut pm) = (p, p);
            pp[k] += h;
            pm[k] -= h;
            let (mut fp, mut fm) = (mf, mf);
            fp.set_params(&pp);
            fm.set_params(&pm);
            let fd = (fp.eval(x) - fm.eval(x)) / (2.0 * h);
            assert!((fd - g[k]).abs() < 1e-7, "param {k}: fd {fd} analytic {}", g[k]);
        }
    }

    #[test]
    fn bell_half_value_at_c_plus_a_and_grad_matches_fd() {
        let mf = MembershipFunction::Bell { a: 0.7, b: 1.6, c: 0.2 };
        assert!((mf.eval(0.9) - 0.5).abs() < 1e-15);
        assert_eq!(mf.eval(0.2), 1.0);
        for x in [-1.3, 0.0, 0.5, 0.9, 2.0] {
            fd_check(mf, x);
        }
    }

    #[test]
    fn gaussian_half_width_and_grad_matches_fd() {
        let mf = MembershipFunction::with_half_width(MfKind::Gaussian, 1.0, 0.5);
        assert!((mf.eval(1.5) - 0.5).abs() < 1e-14);
        for x in [-1.0, 0.7, 1.0, 1.2, 3.0] {
            fd_check(mf, x);
        }
    }
}
