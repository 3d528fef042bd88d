//! Interpolating cubic spline with not-a-knot or natural end conditions
//! (docs/theory/signal.md, Eqs. 17–19).
//!
//! The spline is stored by its second derivatives `M_i` at the knots; on `[x_i, x_{i+1}]`,
//! `h = x_{i+1} − x_i`,
//! `S(x) = M_i (x_{i+1} − x)³/(6h) + M_{i+1} (x − x_i)³/(6h)
//!        + (y_i/h − M_i h/6)(x_{i+1} − x) + (y_{i+1}/h − M_{i+1} h/6)(x − x_i)` (Eq. 17),
//! and continuity of `S'` gives `h_{i−1} M_{i−1} + 2(h_{i−1} + h_i) M_i + h_i M_{i+1}
//! = 6 (d_i − d_{i−1})`, `d_i = (y_{i+1} − y_i)/h_i` (Eq. 18). Not-a-knot (`S'''` continuous at
//! `x_1` and `x_{n−2}`, Eq. 19) reproduces any cubic exactly, which makes gap filling exact for
//! cubic motion.

use crate::error::{Result, SignalError, check_finite};

/// End conditions of an interpolating cubic spline.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EndCondition {
    /// Third derivative continuous across the second and the second-last knot (MATLAB's and
    /// scipy's default); exact for cubics.
    NotAKnot,
    /// Zero second derivative at both ends.
    Natural,
}

/// An interpolating cubic spline through `(x_i, y_i)`.
#[derive(Debug, Clone, PartialEq)]
pub struct CubicSpline {
    x: Vec<f64>,
    y: Vec<f64>,
    m: Vec<f64>,
}

/// Solves a tridiagonal system in place (Thomas algorithm): `sub[i] u[i−1] + diag[i] u[i] +
/// sup[i] u[i+1] = rhs[i]`; the solution replaces `rhs`. The matrices here are diagonally
/// dominant, so no pivoting is needed.
pub(crate) fn solve_tridiagonal(sub: &[f64], diag: &mut [f64], sup: &[f64], rhs: &mut [f64]) {
    let n = diag.len();
    for i in 1..n {
        let w = sub[i] / diag[i - 1];
        diag[i] -= w * sup[i - 1];
        rhs[i] -= w * rhs[i - 1];
    }
    if n == 0 {
        return;
    }
    rhs[n - 1] /= diag[n - 1];
    for i in (0..n - 1).rev() {
        rhs[i] = (rhs[i] - sup[i] * rhs[i + 1]) / diag[i];
    }
}

impl CubicSpline {
    /// Builds the spline. `x` strictly increasing, both finite, at least 2 points (2 points give
    /// a line; 3 points with not-a-knot give the parabola through them).
    pub fn new(x: &[f64], y: &[f64], end: EndCondition) -> Result<CubicSpline> {
        if x.len() != y.len() {
            return Err(SignalError::LengthMismatch {
                what: "cubic spline",
                a: x.len(),
                b: y.len(),
            });
        }
        let n = x.len();
        if n < 2 {
            return Err(SignalError::TooShort { what: "cubic spline", len: n, min: 2 });
        }
        check_finite("cubic spline (x)", x)?;
        check_finite("cubic spline (y)", y)?;
        if let Some(i) = x.windows(2).position(|w| w[1] <= w[0]) {
            return Err(SignalError::NotIncreasing { what: "cubic spline", index: i + 1 });
        }
        let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
        let d: Vec<f64> = y.windows(2).zip(&h).map(|(w, h)| (w[1] - w[0]) / h).collect();
        let mut m = vec![0.0; n];
        if n == 3 && end == EndCondition::NotAKnot {
            // One parabola: M = 2 · second divided difference.
            let c = 2.0 * (d[1] - d[0]) / (x[2] - x[0]);
            m.fill(c);
        } else if n >= 3 {
            let k = n - 2; // unknowns M_1 … M_{n−2}
            let mut sub = vec![0.0; k];
            let mut diag = vec![0.0; k];
            let mut sup = vec![0.0; k];
            let mut rhs = vec![0.0; k];
            for j in 0..k {
                let i = j + 1;
                sub[j] = h[i - 1];
                diag[j] = 2.0 * (h[i - 1] + h[i]);
                sup[j] = h[i];
                rhs[j] = 6.0 * (d[i] - d[i - 1]);
            }
            if end == EndCondition::NotAKnot {
                // Eq. 19 eliminates M_0 = ((h0 + h1) M1 − h0 M2)/h1 from the first row …
                let (h0, h1) = (h[0], h[1]);
                diag[0] = (h0 + h1) * (h0 + 2.0 * h1) / h1;
                sup[0] = (h1 * h1 - h0 * h0) / h1;
                // … and M_{n−1} = ((a + b) M_{n−2} − b M_{n−3})/a, a = h_{n−3}, b = h_{n−2}, from the last.
                let (a, b) = (h[n - 3], h[n - 2]);
                diag[k - 1] = (a + b) * (2.0 * a + b) / a;
                sub[k - 1] = (a * a - b * b) / a;
            }
            solve_tridiagonal(&sub, &mut diag, &sup, &mut rhs);
            m[1..n - 1].copy_from_slice(&rhs);
            if end == EndCondition::NotAKnot {
                m[0] = ((h[0] + h[1]) * m[1] - h[0] * m[2]) / h[1];
                let (a, b) = (h[n - 3], h[n - 2]);
                m[n - 1] = ((a + b) * m[n - 2] - b * m[n - 3]) / a;
            }
        }
        Ok(CubicSpline { x: x.to_vec(), y: y.to_vec(), m })
    }

    /// Index `i` of the interval `[x_i, x_{i+1}]` holding `t` (end intervals extend outwards).
    fn interval(&self, t: f64) -> usize {
        let n = self.x.len();
        let i = self.x.partition_point(|&v| v <= t);
        i.saturating_sub(1).min(n - 2)
    }

    /// Value, first and second derivative at `t` (the end polynomials extrapolate outside).
    pub fn eval_all(&self, t: f64) -> [f64; 3] {
        let i = self.interval(t);
        let (x0, x1) = (self.x[i], self.x[i + 1]);
        let (y0, y1) = (self.y[i], self.y[i + 1]);
        let (m0, m1) = (self.m[i], self.m[i + 1]);
        let h = x1 - x0;
        let (a, b) = (x1 - t, t - x0);
        let v = m0 * a * a * a / (6.0 * h)
            + m1 * b * b * b / (6.0 * h)
            + (y0 / h - m0 * h / 6.0) * a
            + (y1 / h - m1 * h / 6.0) * b;
        let d1 =
            -m0 * a * a / (2.0 * h) + m1 * b * b / (2.0 * h) + (y1 - y0) / h - (m1 - m0) * h / 6.0;
        let d2 = (m0 * a + m1 * b) / h;
        [v, d1, d2]
    }

    /// Value at `t`.
    pub fn eval(&self, t: f64) -> f64 {
        self.eval_all(t)[0]
    }

    /// The knots' abscissae.
    pub fn knots(&self) -> &[f64] {
        &self.x
    }
}
