//! Scalar functions that drive a custom joint's transform axes (OpenSim's `Constant`,
//! `LinearFunction`, `NaturalCubicSpline`, `MultiplierFunction`).

use crate::ModelError;

/// A scalar function `y = f(x)` of one joint coordinate, with its first two derivatives.
/// `x` is the coordinate (rad or m), `y` an angle [rad] or a length [m].
#[derive(Debug, Clone, PartialEq)]
pub enum AxisFunction {
    /// `f(x) = c` (the axis does not move).
    Constant(f64),
    /// `f(x) = slope · x + intercept`.
    Linear {
        /// Slope (y units per x unit).
        slope: f64,
        /// Value at x = 0.
        intercept: f64,
    },
    /// A natural cubic spline through knots (zero second derivative at both ends; linear
    /// extrapolation outside the knots, which keeps f, f' and f'' continuous).
    NaturalCubicSpline(NaturalCubicSpline),
    /// `f(x) = scale · g(x)` (OpenSim's `MultiplierFunction`, used when scaling a model).
    Multiplier {
        /// The inner function g.
        function: Box<AxisFunction>,
        /// The factor.
        scale: f64,
    },
}

impl AxisFunction {
    /// The identity `f(x) = x`.
    pub fn identity() -> Self {
        AxisFunction::Linear { slope: 1.0, intercept: 0.0 }
    }

    /// Value, first and second derivative at `x`: `(f, f', f'')`.
    pub fn eval(&self, x: f64) -> (f64, f64, f64) {
        match self {
            AxisFunction::Constant(c) => (*c, 0.0, 0.0),
            AxisFunction::Linear { slope, intercept } => (slope * x + intercept, *slope, 0.0),
            AxisFunction::NaturalCubicSpline(s) => s.eval(x),
            AxisFunction::Multiplier { function, scale } => {
                let (f, d, dd) = function.eval(x);
                (scale * f, scale * d, scale * dd)
            }
        }
    }

    /// True when the function does not depend on `x`.
    pub fn is_constant(&self) -> bool {
        match self {
            AxisFunction::Constant(_) => true,
            AxisFunction::Linear { slope, .. } => *slope == 0.0,
            AxisFunction::NaturalCubicSpline(_) => false,
            AxisFunction::Multiplier { function, scale } => *scale == 0.0 || function.is_constant(),
        }
    }

    /// Checks that every number is finite.
    pub(crate) fn is_finite(&self) -> bool {
        match self {
            AxisFunction::Constant(c) => c.is_finite(),
            AxisFunction::Linear { slope, intercept } => slope.is_finite() && intercept.is_finite(),
            AxisFunction::NaturalCubicSpline(s) => s.x.iter().chain(&s.y).all(|v| v.is_finite()),
            AxisFunction::Multiplier { function, scale } => {
                scale.is_finite() && function.is_finite()
            }
        }
    }
}

/// A natural cubic spline interpolant (Burden & Faires, *Numerical Analysis*, alg. 3.4).
#[derive(Debug, Clone, PartialEq)]
pub struct NaturalCubicSpline {
    x: Vec<f64>,
    y: Vec<f64>,
    /// Second derivatives at the knots (zero at both ends).
    m: Vec<f64>,
}

impl NaturalCubicSpline {
    /// Builds the spline through `(x[k], y[k])`. Needs at least 2 knots, `x` strictly
    /// increasing and finite, as many `y` as `x`.
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Result<Self, ModelError> {
        let bad = |reason: &str| ModelError::InvalidSpline {
            joint: String::new(),
            reason: reason.into(),
        };
        if x.len() != y.len() {
            return Err(bad(&format!("has {} x values but {} y values", x.len(), y.len())));
        }
        if x.len() < 2 {
            return Err(bad("needs at least 2 knots"));
        }
        if !x.iter().chain(&y).all(|v| v.is_finite()) {
            return Err(bad("has a non-finite knot"));
        }
        if x.windows(2).any(|w| w[1] <= w[0]) {
            return Err(bad("x values are not strictly increasing"));
        }
        let n = x.len();
        let mut m = vec![0.0; n];
        if n > 2 {
            // tridiagonal system for the interior second derivatives (Thomas algorithm):
            // h_{k-1} m_{k-1} + 2 (h_{k-1} + h_k) m_k + h_k m_{k+1} = 6 (Δ_k − Δ_{k-1})
            let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
            let d: Vec<f64> = (0..n - 1).map(|k| (y[k + 1] - y[k]) / h[k]).collect();
            let mut c = vec![0.0; n];
            let mut r = vec![0.0; n];
            for k in 1..n - 1 {
                let diag = 2.0 * (h[k - 1] + h[k]) - h[k - 1] * c[k - 1];
                c[k] = h[k] / diag;
                r[k] = (6.0 * (d[k] - d[k - 1]) - h[k - 1] * r[k - 1]) / diag;
            }
            for k in (1..n - 1).rev() {
                m[k] = r[k] - c[k] * m[k + 1];
            }
        }
        Ok(NaturalCubicSpline { x, y, m })
    }

    /// Knot abscissae.
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// Knot values.
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// Value, first and second derivative at `t`.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let n = self.x.len();
        let (x, y, m) = (&self.x, &self.y, &self.m);
        // slope at an end knot, for linear extrapolation
        let end_slope = |k: usize, j: usize| {
            let h = x[j] - x[k];
            (y[j] - y[k]) / h - h * (2.0 * m[k] + m[j]) / 6.0
        };
        if t <= x[0] {
            let s = end_slope(0, 1);
            return (y[0] + s * (t - x[0]), s, 0.0);
        }
        if t >= x[n - 1] {
            // slope at the right end: Δ + h (m_{k} + 2 m_{k+1}) / 6
            let h = x[n - 1] - x[n - 2];
            let s = (y[n - 1] - y[n - 2]) / h + h * (m[n - 2] + 2.0 * m[n - 1]) / 6.0;
            return (y[n - 1] + s * (t - x[n - 1]), s, 0.0);
        }
        let k = match x.binary_search_by(|v| v.total_cmp(&t)) {
            Ok(i) => i.min(n - 2),
            Err(i) => i - 1, // x[0] < t < x[n-1] so 1 <= i <= n-1
        };
        let h = x[k + 1] - x[k];
        let a = (x[k + 1] - t) / h;
        let b = (t - x[k]) / h;
        let f = a * y[k]
            + b * y[k + 1]
            + ((a * a * a - a) * m[k] + (b * b * b - b) * m[k + 1]) * h * h / 6.0;
        let d = (y[k + 1] - y[k]) / h
            + ((1.0 - 3.0 * a * a) * m[k] + (3.0 * b * b - 1.0) * m[k + 1]) * h / 6.0;
        let dd = a * m[k] + b * m[k + 1];
        (f, d, dd)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spline_interpolates_and_is_natural() {
        let x = vec![0.0, 0.5, 1.2, 2.0, 3.0];
        let y: Vec<f64> = x.iter().map(|v: &f64| v.sin()).collect();
        let s = NaturalCubicSpline::new(x.clone(), y.clone()).unwrap();
        for (xi, yi) in x.iter().zip(&y) {
            assert!((s.eval(*xi).0 - yi).abs() < 1e-14);
        }
        assert!(s.eval(0.0).2.abs() < 1e-14 && s.eval(3.0).2.abs() < 1e-14);
        // derivatives against central differences, inside and outside the knots
        for t in [-0.5, 0.1, 0.5, 0.9, 1.7, 2.5, 3.5] {
            let h = 1e-6;
            let (_, d, dd) = s.eval(t);
            let fd = (s.eval(t + h).0 - s.eval(t - h).0) / (2.0 * h);
            let fdd = (s.eval(t + h).1 - s.eval(t - h).1) / (2.0 * h);
            assert!((d - fd).abs() < 1e-7, "t={t}: {d} vs {fd}");
            assert!((dd - fdd).abs() < 1e-6, "t={t}: {dd} vs {fdd}");
        }
        // continuity of the slope at the ends
        assert!((s.eval(3.0 - 1e-9).1 - s.eval(3.0 + 1e-9).1).abs() < 1e-6);
        assert!((s.eval(-1e-9).1 - s.eval(1e-9).1).abs() < 1e-6);
    }

    #[test]
    fn spline_rejects_bad_knots() {
        assert!(NaturalCubicSpline::new(vec![0.0], vec![1.0]).is_err());
        assert!(NaturalCubicSpline::new(vec![0.0, 0.0], vec![1.0, 2.0]).is_err());
        assert!(NaturalCubicSpline::new(vec![0.0, 1.0], vec![1.0]).is_err());
        assert!(NaturalCubicSpline::new(vec![0.0, f64::NAN], vec![1.0, 2.0]).is_err());
    }
}
