//! Scalar functions that drive a custom joint's transform axes (OpenSim's `Constant`,
//! `LinearFunction`, `NaturalCubicSpline`, `SimmSpline`, `PiecewiseLinearFunction`,
//! `MultiplierFunction`).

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
    /// OpenSim's `SimmSpline`: an interpolating cubic spline whose end conditions match the
    /// third derivatives of the cubics through the first and last four knots (Forsythe,
    /// Malcolm & Moler 1977, `spline`); linear extrapolation with the end slopes.
    SimmSpline(SimmSpline),
    /// OpenSim's `PiecewiseLinearFunction`: straight lines between knots, extrapolated with the
    /// first and last segments' slopes; `f''` is 0.
    PiecewiseLinear(PiecewiseLinear),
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
            AxisFunction::SimmSpline(s) => s.eval(x),
            AxisFunction::PiecewiseLinear(s) => s.eval(x),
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
            AxisFunction::SimmSpline(s) => s.y.windows(2).all(|w| w[0] == w[1]),
            AxisFunction::PiecewiseLinear(s) => s.y.windows(2).all(|w| w[0] == w[1]),
            AxisFunction::Multiplier { function, scale } => *scale == 0.0 || function.is_constant(),
        }
    }

    /// Checks that every number is finite.
    pub(crate) fn is_finite(&self) -> bool {
        match self {
            AxisFunction::Constant(c) => c.is_finite(),
            AxisFunction::Linear { slope, intercept } => slope.is_finite() && intercept.is_finite(),
            AxisFunction::NaturalCubicSpline(s) => s.x.iter().chain(&s.y).all(|v| v.is_finite()),
            AxisFunction::SimmSpline(s) => s.x.iter().chain(&s.y).all(|v| v.is_finite()),
            AxisFunction::PiecewiseLinear(s) => s.x.iter().chain(&s.y).all(|v| v.is_finite()),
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

/// Checks knots shared by the splines: as many `y` as `x`, at least 2, finite, `x` strictly
/// increasing.
fn check_knots(x: &[f64], y: &[f64]) -> Result<(), ModelError> {
    let bad = |reason: String| ModelError::InvalidSpline { joint: String::new(), reason };
    if x.len() != y.len() {
        return Err(bad(format!("has {} x values but {} y values", x.len(), y.len())));
    }
    if x.len() < 2 {
        return Err(bad("needs at least 2 knots".into()));
    }
    if !x.iter().chain(y).all(|v| v.is_finite()) {
        return Err(bad("has a non-finite knot".into()));
    }
    if x.windows(2).any(|w| w[1] <= w[0]) {
        return Err(bad("x values are not strictly increasing".into()));
    }
    Ok(())
}

/// Index k of the knot interval `[x_k, x_{k+1}]` holding `t` (`x[0] <= t <= x[n-1]`, n >= 2).
fn interval(x: &[f64], t: f64) -> usize {
    let n = x.len();
    match x.binary_search_by(|v| v.total_cmp(&t)) {
        Ok(i) => i.min(n - 2),
        Err(i) => i.saturating_sub(1).min(n - 2),
    }
}

/// OpenSim's `SimmSpline` (SIMM's cubic spline): on `[x_k, x_{k+1}]`,
/// `f = y_k + b_k Δ + c_k Δ² + d_k Δ³` with `Δ = x − x_k`; the end conditions take the third
/// derivative at each end from the divided differences of the four end knots (Forsythe, Malcolm
/// & Moler 1977); with 2 knots it is the straight line. Outside the knots it continues with the
/// end slope (`f'' = 0`), as OpenSim does.
#[derive(Debug, Clone, PartialEq)]
pub struct SimmSpline {
    x: Vec<f64>,
    y: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    d: Vec<f64>,
}

impl SimmSpline {
    /// Builds the spline through `(x[k], y[k])` (at least 2 knots, `x` strictly increasing).
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Result<Self, ModelError> {
        check_knots(&x, &y)?;
        let n = x.len();
        let (mut b, mut c, mut d) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        if n == 2 {
            let s = (y[1] - y[0]) / (x[1] - x[0]);
            b.fill(s);
            return Ok(SimmSpline { x, y, b, c, d });
        }
        let (nm1, nm2) = (n - 1, n - 2);
        // tridiagonal system: b = diagonal, d = off-diagonal, c = right-hand side
        d[0] = x[1] - x[0];
        c[1] = (y[1] - y[0]) / d[0];
        for i in 1..nm1 {
            d[i] = x[i + 1] - x[i];
            b[i] = 2.0 * (d[i - 1] + d[i]);
            c[i + 1] = (y[i + 1] - y[i]) / d[i];
            c[i] = c[i + 1] - c[i];
        }
        // end conditions: third derivatives at both ends from divided differences
        b[0] = -d[0];
        b[nm1] = -d[nm2];
        c[0] = 0.0;
        c[nm1] = 0.0;
        if n > 3 {
            let d31 = x[3] - x[1];
            let d20 = x[2] - x[0];
            let d1 = x[nm1] - x[n - 3];
            let d2 = x[nm2] - x[n - 4];
            let d30 = x[3] - x[0];
            let d3 = x[nm1] - x[n - 4];
            c[0] = (c[2] / d31 - c[1] / d20) * d[0] * d[0] / d30;
            c[nm1] = -(c[nm2] / d1 - c[n - 3] / d2) * d[nm2] * d[nm2] / d3;
        }
        // forward elimination, back substitution
        for i in 1..n {
            let t = d[i - 1] / b[i - 1];
            b[i] -= t * d[i - 1];
            c[i] -= t * c[i - 1];
        }
        c[nm1] /= b[nm1];
        for i in (0..nm1).rev() {
            c[i] = (c[i] - d[i] * c[i + 1]) / b[i];
        }
        // polynomial coefficients
        b[nm1] = (y[nm1] - y[nm2]) / d[nm2] + d[nm2] * (c[nm2] + 2.0 * c[nm1]);
        for i in 0..nm1 {
            b[i] = (y[i + 1] - y[i]) / d[i] - d[i] * (c[i + 1] + 2.0 * c[i]);
            d[i] = (c[i + 1] - c[i]) / d[i];
            c[i] *= 3.0;
        }
        c[nm1] *= 3.0;
        d[nm1] = d[nm2];
        Ok(SimmSpline { x, y, b, c, d })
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
        let (x, y, b, c, d) = (&self.x, &self.y, &self.b, &self.c, &self.d);
        if t < x[0] {
            return (y[0] + (t - x[0]) * b[0], b[0], 0.0);
        }
        if t > x[n - 1] {
            return (y[n - 1] + (t - x[n - 1]) * b[n - 1], b[n - 1], 0.0);
        }
        let k = interval(x, t);
        let dx = t - x[k];
        (
            y[k] + dx * (b[k] + dx * (c[k] + dx * d[k])),
            b[k] + dx * (2.0 * c[k] + 3.0 * dx * d[k]),
            2.0 * c[k] + 6.0 * dx * d[k],
        )
    }
}

/// OpenSim's `PiecewiseLinearFunction`: linear interpolation between knots, linear
/// extrapolation with the end segments' slopes.
#[derive(Debug, Clone, PartialEq)]
pub struct PiecewiseLinear {
    x: Vec<f64>,
    y: Vec<f64>,
}

impl PiecewiseLinear {
    /// Builds the function through `(x[k], y[k])` (at least 2 knots, `x` strictly increasing).
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Result<Self, ModelError> {
        check_knots(&x, &y)?;
        Ok(PiecewiseLinear { x, y })
    }

    /// Knot abscissae.
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// Knot values.
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// Value, first and second derivative (0) at `t`.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let n = self.x.len();
        let k = if t <= self.x[0] {
            0
        } else if t >= self.x[n - 1] {
            n - 2
        } else {
            interval(&self.x, t)
        };
        let s = (self.y[k + 1] - self.y[k]) / (self.x[k + 1] - self.x[k]);
        (self.y[k] + s * (t - self.x[k]), s, 0.0)
    }
}
