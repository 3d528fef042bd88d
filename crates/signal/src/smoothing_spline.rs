//! Natural smoothing splines of odd degree 2m − 1 (m = 1…4; m = 3 is OpenSim's quintic
//! GCVSpline) in the sense of Woltring's GCVSPL (Woltring 1986, Adv. Eng. Software 8:104–113;
//! docs/theory/signal.md, Eqs. 22–27).
//!
//! The spline minimises `Σ w_i (y_i − s(x_i))² + p ∫_{x₁}^{x_n} (s^{(m)}(x))² dx` (Eq. 22). The
//! minimiser is a natural spline with knots at the data. It is represented in the B-spline basis
//! of order 2m on the data knots (`n + 2m − 2` coefficients `c`): the normal equations
//! `(BᵀWB + pΩ) c = BᵀWy`, `Ω_ij = ∫ B_i^{(m)} B_j^{(m)}` (Eq. 23), are banded and solved by a
//! banded LDLᵀ. `p = 0` is the natural interpolating spline, solved from the interpolation
//! conditions plus the natural end conditions `s^{(j)}(x₁) = s^{(j)}(x_n) = 0`, j = m…2m−2
//! (Eq. 24). The generalised cross-validation score `V(p) = (RSS/n) / (1 − tr A(p)/n)²`
//! (Craven & Wahba 1979, Eq. 25) needs `tr A = tr(M⁻¹BᵀWB)`, computed from the band of `M⁻¹`
//! (Hutchinson & de Hoog 1985, Eq. 26). Woltring's relation between `p` and a Butterworth-like
//! cut-off for sampling interval T is `p = T⁻¹ (√2 − 1) / (2π f_c)^{2m}` (Eq. 27, as OpenSim's
//! `Signal::SmoothSpline`), giving |H(f_c)| = 1/√2.
//!
//! OpenSim's ID tool represents coordinates by `GCVSpline(5, …)` with error variance 0, i.e. the
//! natural quintic interpolating spline ([`SmoothingSpline::interpolate`] with m = 3), and takes
//! speeds and accelerations from its derivatives ([`SmoothingSpline::eval_derivatives`]).

#![allow(clippy::needless_range_loop)] // banded linear algebra reads clearer with explicit indices

use crate::bspline::{MAX_DEGREE, basis_derivatives, find_span};
use crate::error::{Result, SignalError, check_finite};

/// A fitted natural spline of degree `2m − 1`.
#[derive(Debug, Clone, PartialEq)]
pub struct SmoothingSpline {
    half_order: usize,
    knots: Vec<f64>,
    coef: Vec<f64>,
    p: f64,
    gcv: Option<f64>,
    dof: f64,
}

/// Gauss–Legendre nodes and weights on [−1, 1] for 1–4 points (exact to degree 2q − 1).
fn gauss_legendre(q: usize) -> (&'static [f64], &'static [f64]) {
    const X1: [f64; 1] = [0.0];
    const W1: [f64; 1] = [2.0];
    const X2: [f64; 2] = [-0.577_350_269_189_625_8, 0.577_350_269_189_625_8];
    const W2: [f64; 2] = [1.0, 1.0];
    const X3: [f64; 3] = [-0.774_596_669_241_483_4, 0.0, 0.774_596_669_241_483_4];
    const W3: [f64; 3] = [5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0];
    const X4: [f64; 4] = [
        -0.861_136_311_594_052_6,
        -0.339_981_043_584_856_3,
        0.339_981_043_584_856_3,
        0.861_136_311_594_052_6,
    ];
    const W4: [f64; 4] = [
        0.347_854_845_137_453_9,
        0.652_145_154_862_546_1,
        0.652_145_154_862_546_1,
        0.347_854_845_137_453_9,
    ];
    match q {
        0 | 1 => (&X1, &W1),
        2 => (&X2, &W2),
        3 => (&X3, &W3),
        _ => (&X4, &W4),
    }
}

/// Symmetric banded matrix, lower band stored: `a[i][d]` = element (i, i − d), d = 0..=bw.
struct SymBand {
    n: usize,
    bw: usize,
    a: Vec<f64>,
}

impl SymBand {
    fn new(n: usize, bw: usize) -> Self {
        SymBand { n, bw, a: vec![0.0; n * (bw + 1)] }
    }
    fn idx(&self, i: usize, d: usize) -> usize {
        i * (self.bw + 1) + d
    }
    /// Adds v to (i, j), i ≥ j, i − j ≤ bw.
    fn add(&mut self, i: usize, j: usize, v: f64) {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        let k = self.idx(i, i - j);
        self.a[k] += v;
    }
    fn get(&self, i: usize, j: usize) -> f64 {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        if i - j > self.bw { 0.0 } else { self.a[self.idx(i, i - j)] }
    }
    /// In-place LDLᵀ: afterwards (i, i) holds D_i and (i, j < i) holds L_ij. Errors when the
    /// matrix is not positive definite.
    fn ldl(&mut self) -> Result<()> {
        for i in 0..self.n {
            let j0 = i.saturating_sub(self.bw);
            for j in j0..i {
                // L_ij = (A_ij − Σ_k L_ik D_k L_jk) / D_j
                let mut s = self.get(i, j);
                let k0 = i.saturating_sub(self.bw).max(j.saturating_sub(self.bw));
                for k in k0..j {
                    s -= self.get(i, k) * self.get(k, k) * self.get(j, k);
                }
                let dj = self.get(j, j);
                let id = self.idx(i, i - j);
                self.a[id] = s / dj;
            }
            let mut d = self.get(i, i);
            for k in j0..i {
                let l = self.get(i, k);
                d -= l * l * self.get(k, k);
            }
            if !(d > 0.0 && d.is_finite()) {
                return Err(SignalError::BadParameter {
                    name: "smoothing spline system",
                    value: format!("pivot {d} at {i}"),
                    hint: "numerically singular; use a larger smoothing parameter or fewer, distinct abscissae",
                });
            }
            let id = self.idx(i, 0);
            self.a[id] = d;
        }
        Ok(())
    }
    /// Solves with the factor from [`SymBand::ldl`], in place.
    fn solve(&self, b: &mut [f64]) {
        for i in 0..self.n {
            let j0 = i.saturating_sub(self.bw);
            let mut s = b[i];
            for j in j0..i {
                s -= self.get(i, j) * b[j];
            }
            b[i] = s;
        }
        for i in 0..self.n {
            b[i] /= self.get(i, i);
        }
        for i in (0..self.n).rev() {
            let mut s = b[i];
            for k in i + 1..(i + self.bw + 1).min(self.n) {
                s -= self.get(k, i) * b[k];
            }
            b[i] = s;
        }
    }
    /// Band of the inverse from the LDLᵀ factor (Eq. 26): Σ_ij = δ_ij/D_i − Σ_k L_ki Σ_kj,
    /// computed for i from the last row up, j ≥ i within the band.
    fn inverse_band(&self) -> SymBand {
        let mut s = SymBand::new(self.n, self.bw);
        for i in (0..self.n).rev() {
            let kmax = (i + self.bw).min(self.n - 1);
            for j in (i..=kmax).rev() {
                let mut v = if i == j { 1.0 / self.get(i, i) } else { 0.0 };
                for k in i + 1..=kmax {
                    v -= self.get(k, i) * s.get(k, j);
                }
                s.add(j, i, v);
            }
        }
        s
    }
}

/// General banded matrix with partial pivoting (LAPACK dgbsv-like); rows stored over the
/// absolute columns `r − kl ..= r + kl + ku`.
struct Band {
    n: usize,
    kl: usize,
    ku: usize,
    w: usize,
    a: Vec<f64>,
}

impl Band {
    fn new(n: usize, kl: usize, ku: usize) -> Self {
        let w = 2 * kl + ku + 1;
        Band { n, kl, ku, w, a: vec![0.0; n * w] }
    }
    fn slot(&self, r: usize, c: usize) -> Option<usize> {
        let lo = r as isize - self.kl as isize;
        let off = c as isize - lo;
        (off >= 0 && (off as usize) < self.w).then(|| r * self.w + off as usize)
    }
    fn get(&self, r: usize, c: usize) -> f64 {
        self.slot(r, c).map(|k| self.a[k]).unwrap_or(0.0)
    }
    fn set(&mut self, r: usize, c: usize, v: f64) {
        if let Some(k) = self.slot(r, c) {
            self.a[k] = v;
        }
    }
    /// Solves A x = b in place (b becomes x).
    fn solve(mut self, b: &mut [f64]) -> Result<()> {
        let n = self.n;
        let reach = self.kl + self.ku;
        for c in 0..n {
            let rmax = (c + self.kl).min(n - 1);
            let piv = (c..=rmax)
                .max_by(|&x, &y| self.get(x, c).abs().total_cmp(&self.get(y, c).abs()))
                .unwrap_or(c); // ok: the range is never empty
            if self.get(piv, c).abs() < 1e-300 {
                return Err(SignalError::BadParameter {
                    name: "spline interpolation system",
                    value: format!("zero pivot at {c}"),
                    hint: "abscissae must be distinct and increasing",
                });
            }
            let cmax = (c + reach).min(n - 1);
            if piv != c {
                for col in c..=cmax {
                    let (u, v) = (self.get(c, col), self.get(piv, col));
                    self.set(c, col, v);
                    self.set(piv, col, u);
                }
                b.swap(c, piv);
            }
            let d = self.get(c, c);
            for r in c + 1..=rmax {
                let f = self.get(r, c) / d;
                if f == 0.0 {
                    continue;
                }
                for col in c..=cmax {
                    let v = self.get(r, col) - f * self.get(c, col);
                    self.set(r, col, v);
                }
                b[r] -= f * b[c];
            }
        }
        for r in (0..n).rev() {
            let mut s = b[r];
            for col in r + 1..=(r + reach).min(n - 1) {
                s -= self.get(r, col) * b[col];
            }
            b[r] = s / self.get(r, r);
        }
        Ok(())
    }
}

/// Woltring's smoothing parameter for a Butterworth-like cut-off `cutoff_hz` at sampling
/// interval `dt` s: `p = (√2 − 1) / (dt (2π f_c)^{2m})` (Eq. 27).
pub fn woltring_p_for_cutoff(cutoff_hz: f64, dt: f64, half_order: usize) -> f64 {
    let w = 2.0 * std::f64::consts::PI * cutoff_hz;
    (2f64.sqrt() - 1.0) / (dt * w.powi(2 * half_order as i32))
}

fn check_inputs(x: &[f64], y: &[f64], m: usize) -> Result<()> {
    if !(1..=4).contains(&m) {
        return Err(SignalError::BadParameter {
            name: "spline half-order m",
            value: m.to_string(),
            hint: "1 (linear), 2 (cubic), 3 (quintic) or 4 (heptic)",
        });
    }
    if x.len() != y.len() {
        return Err(SignalError::LengthMismatch {
            what: "smoothing spline",
            a: x.len(),
            b: y.len(),
        });
    }
    if x.len() < 2 * m {
        return Err(SignalError::TooShort { what: "smoothing spline", len: x.len(), min: 2 * m });
    }
    check_finite("smoothing spline (x)", x)?;
    check_finite("smoothing spline (y)", y)?;
    if let Some(i) = x.windows(2).position(|w| w[1] <= w[0]) {
        return Err(SignalError::NotIncreasing { what: "smoothing spline", index: i + 1 });
    }
    Ok(())
}

/// Clamped knot vector of degree `d` on the data abscissae.
fn knots_for(x: &[f64], d: usize) -> Vec<f64> {
    let n = x.len();
    let mut k = Vec::with_capacity(n + 2 * d);
    k.extend(std::iter::repeat_n(x[0], d + 1));
    k.extend_from_slice(&x[1..n - 1]);
    k.extend(std::iter::repeat_n(x[n - 1], d + 1));
    k
}

/// The pieces shared by every fit: collocation rows and the penalty matrix.
struct Setup {
    d: usize,
    nb: usize,
    knots: Vec<f64>,
    /// Per data point: first basis index and the d + 1 basis values.
    rows: Vec<(usize, [f64; MAX_DEGREE + 1])>,
    omega: SymBand,
}

fn setup(x: &[f64], m: usize) -> Setup {
    let d = 2 * m - 1;
    let knots = knots_for(x, d);
    let nb = x.len() + d - 1;
    let mut buf = [[0.0; MAX_DEGREE + 1]; MAX_DEGREE + 1];
    let rows = x
        .iter()
        .map(|&xi| {
            let s = find_span(&knots, d, nb, xi);
            basis_derivatives(&knots, d, s, xi, 0, &mut buf);
            (s - d, buf[0])
        })
        .collect();
    // Ω_ij = ∫ B_i^{(m)} B_j^{(m)} dx by m-point Gauss–Legendre per knot interval (the
    // integrand has degree 2(d − m) = 2m − 2, so this is exact).
    let mut omega = SymBand::new(nb, d);
    let (gx, gw) = gauss_legendre(m);
    for w in x.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
        for (&u, &wt) in gx.iter().zip(gw) {
            let t = mid + half * u;
            let s = find_span(&knots, d, nb, t);
            basis_derivatives(&knots, d, s, t, m, &mut buf);
            let dm = buf[m];
            for i in 0..=d {
                for j in 0..=i {
                    omega.add(s - d + i, s - d + j, wt * half * dm[i] * dm[j]);
                }
            }
        }
    }
    Setup { d, nb, knots, rows, omega }
}

/// One penalised fit: coefficients, weighted RSS and tr A.
fn solve_penalised(
    st: &Setup,
    y: &[f64],
    w: &[f64],
    p: f64,
    want_trace: bool,
) -> Result<(Vec<f64>, f64, f64)> {
    let mut g = SymBand::new(st.nb, st.d);
    let mut rhs = vec![0.0; st.nb];
    for ((j0, b), (&yi, &wi)) in st.rows.iter().zip(y.iter().zip(w)) {
        for i in 0..=st.d {
            rhs[j0 + i] += wi * b[i] * yi;
            for j in 0..=i {
                g.add(j0 + i, j0 + j, wi * b[i] * b[j]);
            }
        }
    }
    let mut mat = SymBand::new(st.nb, st.d);
    for (k, v) in mat.a.iter_mut().enumerate() {
        *v = g.a[k] + p * st.omega.a[k];
    }
    mat.ldl()?;
    let mut c = rhs;
    mat.solve(&mut c);
    let mut rss = 0.0;
    for ((j0, b), (&yi, &wi)) in st.rows.iter().zip(y.iter().zip(w)) {
        let fit: f64 = (0..=st.d).map(|i| b[i] * c[j0 + i]).sum();
        rss += wi * (yi - fit) * (yi - fit);
    }
    let mut tr = 0.0;
    if want_trace {
        // tr(M⁻¹G) = Σ_ij Σ_ij G_ji over the band.
        let inv = mat.inverse_band();
        for i in 0..st.nb {
            for j in i.saturating_sub(st.d)..=i {
                let v = inv.get(i, j) * g.get(i, j);
                tr += if i == j { v } else { 2.0 * v };
            }
        }
    }
    Ok((c, rss, tr))
}

impl SmoothingSpline {
    /// The natural interpolating spline of degree `2m − 1` through `(x_i, y_i)` (p = 0; for
    /// m = 3 OpenSim's `GCVSpline(5, …)` with error variance 0). Needs at least 2m points.
    pub fn interpolate(x: &[f64], y: &[f64], half_order: usize) -> Result<SmoothingSpline> {
        check_inputs(x, y, half_order)?;
        let m = half_order;
        let d = 2 * m - 1;
        let knots = knots_for(x, d);
        let n = x.len();
        let nb = n + d - 1;
        let mut a = Band::new(nb, d, d);
        let mut b = vec![0.0; nb];
        let mut buf = [[0.0; MAX_DEGREE + 1]; MAX_DEGREE + 1];
        // Rows: m − 1 natural conditions at x₁, n data rows, m − 1 natural conditions at x_n (Eq. 24).
        let mut row = 0;
        let mut put_derivs = |a: &mut Band, at: f64, row: &mut usize| {
            let s = find_span(&knots, d, nb, at);
            basis_derivatives(&knots, d, s, at, d, &mut buf);
            for order in m..=2 * m - 2 {
                for j in 0..=d {
                    a.set(*row, s - d + j, buf[order][j]);
                }
                *row += 1;
            }
        };
        put_derivs(&mut a, x[0], &mut row);
        let mut vb = [[0.0; MAX_DEGREE + 1]; MAX_DEGREE + 1];
        for (&xi, &yi) in x.iter().zip(y) {
            let s = find_span(&knots, d, nb, xi);
            basis_derivatives(&knots, d, s, xi, 0, &mut vb);
            for j in 0..=d {
                a.set(row, s - d + j, vb[0][j]);
            }
            b[row] = yi;
            row += 1;
        }
        put_derivs(&mut a, x[n - 1], &mut row);
        a.solve(&mut b)?;
        Ok(SmoothingSpline { half_order: m, knots, coef: b, p: 0.0, gcv: None, dof: n as f64 })
    }

    /// The natural smoothing spline for smoothing parameter `p ≥ 0` (Eq. 22), unit weights.
    pub fn fit(x: &[f64], y: &[f64], half_order: usize, p: f64) -> Result<SmoothingSpline> {
        if !(p.is_finite() && p >= 0.0) {
            return Err(SignalError::BadParameter {
                name: "smoothing parameter p",
                value: p.to_string(),
                hint: "must be finite and ≥ 0 (0 interpolates)",
            });
        }
        if p == 0.0 {
            return Self::interpolate(x, y, half_order);
        }
        check_inputs(x, y, half_order)?;
        let st = setup(x, half_order);
        let w = vec![1.0; x.len()];
        let (coef, rss, tr) = solve_penalised(&st, y, &w, p, true)?;
        let n = x.len() as f64;
        let gcv = (rss / n) / (1.0 - tr / n).powi(2);
        Ok(SmoothingSpline { half_order, knots: st.knots, coef, p, gcv: Some(gcv), dof: tr })
    }

    /// The natural smoothing spline whose `p` minimises the GCV score (Eq. 25): a search over
    /// `log p` (49-point grid over 24 decades around the data's natural scale, then golden
    /// section). Needs more than 2m points.
    pub fn fit_gcv(x: &[f64], y: &[f64], half_order: usize) -> Result<SmoothingSpline> {
        check_inputs(x, y, half_order)?;
        let st = setup(x, half_order);
        let w = vec![1.0; x.len()];
        let n = x.len() as f64;
        // Natural scale: p₀ with p₀ tr Ω = tr BᵀB = n.
        let tr_omega: f64 = (0..st.nb).map(|i| st.omega.get(i, i)).sum();
        let p0 = if tr_omega > 0.0 { n / tr_omega } else { 1.0 };
        let score = |lp: f64| -> f64 {
            match solve_penalised(&st, y, &w, p0 * 10f64.powf(lp), true) {
                // Near interpolation (tr A → n) the score is 0/0 in floating point; keep at least one
                // residual degree of freedom.
                Ok((_, rss, tr)) if tr < n - 1.0 => (rss / n) / (1.0 - tr / n).powi(2),
                _ => f64::INFINITY,
            }
        };
        let (lo, hi, steps) = (-12.0, 12.0, 48);
        let grid: Vec<(f64, f64)> = (0..=steps)
            .map(|i| {
                let lp = lo + (hi - lo) * i as f64 / steps as f64;
                (lp, score(lp))
            })
            .collect();
        let best = grid
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.1.total_cmp(&b.1.1))
            .map(|(i, _)| i)
            .unwrap_or(0); // ok: grid is not empty
        let step = (hi - lo) / steps as f64;
        let (mut a, mut b) = (grid[best].0 - step, grid[best].0 + step);
        let g = 0.5 * (5f64.sqrt() - 1.0);
        let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
        let (mut fc, mut fd) = (score(c), score(d));
        for _ in 0..40 {
            if fc < fd {
                b = d;
                d = c;
                fd = fc;
                c = b - g * (b - a);
                fc = score(c);
            } else {
                a = c;
                c = d;
                fc = fd;
                d = a + g * (b - a);
                fd = score(d);
            }
        }
        let lp = if fc < fd { c } else { d };
        let lp = if score(lp) <= grid[best].1 { lp } else { grid[best].0 };
        let p = p0 * 10f64.powf(lp);
        let (coef, rss, tr) = solve_penalised(&st, y, &w, p, true)?;
        let gcv = (rss / n) / (1.0 - tr / n).powi(2);
        Ok(SmoothingSpline { half_order, knots: st.knots, coef, p, gcv: Some(gcv), dof: tr })
    }

    /// The natural smoothing spline with Woltring's `p` for a cut-off `cutoff_hz`
    /// ([`woltring_p_for_cutoff`], T = mean sample interval).
    pub fn fit_cutoff(
        x: &[f64],
        y: &[f64],
        half_order: usize,
        cutoff_hz: f64,
    ) -> Result<SmoothingSpline> {
        check_inputs(x, y, half_order)?;
        let dt = (x[x.len() - 1] - x[0]) / (x.len() - 1) as f64;
        crate::butterworth::check_cutoff(cutoff_hz, 1.0 / dt)?;
        Self::fit(x, y, half_order, woltring_p_for_cutoff(cutoff_hz, dt, half_order))
    }

    /// Value (`deriv = 0`) or derivative of order `deriv` at `t`. Inside `[x₁, x_n]` the
    /// spline; outside, its natural extension (the degree m − 1 Taylor polynomial at the end).
    pub fn eval(&self, t: f64, deriv: usize) -> f64 {
        let d = 2 * self.half_order - 1;
        let (x0, x1) = (self.knots[0], self.knots[self.knots.len() - 1]);
        if t < x0 || t > x1 {
            let e = if t < x0 { x0 } else { x1 };
            let h = t - e;
            // Σ_{j=deriv}^{m−1} s^{(j)}(e) h^{j−deriv}/(j−deriv)!
            let mut s = 0.0;
            let mut fact = 1.0;
            for j in deriv..self.half_order {
                if j > deriv {
                    fact *= (j - deriv) as f64;
                }
                s += self.eval(e, j) * h.powi((j - deriv) as i32) / fact;
            }
            return s;
        }
        if deriv > d {
            return 0.0;
        }
        let nb = self.coef.len();
        let s = find_span(&self.knots, d, nb, t);
        let mut buf = [[0.0; MAX_DEGREE + 1]; MAX_DEGREE + 1];
        basis_derivatives(&self.knots, d, s, t, deriv, &mut buf);
        (0..=d).map(|j| buf[deriv][j] * self.coef[s - d + j]).sum()
    }

    /// Value, first and second derivative at `t` (what OpenSim's ID tool takes from its
    /// coordinate splines: q, q̇, q̈).
    pub fn eval_derivatives(&self, t: f64) -> [f64; 3] {
        let d = 2 * self.half_order - 1;
        let (x0, x1) = (self.knots[0], self.knots[self.knots.len() - 1]);
        if t < x0 || t > x1 {
            return [self.eval(t, 0), self.eval(t, 1), self.eval(t, 2)];
        }
        // One basis evaluation for all three orders.
        let nb = self.coef.len();
        let s = find_span(&self.knots, d, nb, t);
        let mut buf = [[0.0; MAX_DEGREE + 1]; MAX_DEGREE + 1];
        basis_derivatives(&self.knots, d, s, t, 2.min(d), &mut buf);
        let mut out = [0.0; 3];
        for (k, o) in out.iter_mut().enumerate().take(d.min(2) + 1) {
            *o = (0..=d).map(|j| buf[k][j] * self.coef[s - d + j]).sum();
        }
        out
    }

    /// Degree of the spline, `2m − 1`.
    pub fn degree(&self) -> usize {
        2 * self.half_order - 1
    }

    /// The smoothing parameter used (0 for interpolation).
    pub fn smoothing_parameter(&self) -> f64 {
        self.p
    }

    /// GCV score of the fit (`None` for interpolation).
    pub fn gcv_score(&self) -> Option<f64> {
        self.gcv
    }

    /// Effective degrees of freedom, `tr A(p)` (n for interpolation).
    pub fn effective_dof(&self) -> f64 {
        self.dof
    }
}
