//! Woltring's natural B-spline of order 2m (GCVSPL, Woltring 1986, *Adv. Eng. Software*
//! 8:104–113), in the setting OpenSim uses it: error variance 0, i.e. an interpolating natural
//! spline of degree 2m − 1 (docs/theory/opensim-id.md, Eqs. 3–5).
//!
//! OpenSim's `GCVSpline(degree, …)` calls `gcvspl` with `VAR = 0`, so the smoothing parameter is
//! the "pseudo-interpolation" value `p = ε / ‖W⁻¹E‖₁` (ε = 1e-15) and the spline solves the banded
//! system `(B + p W⁻¹E) c = y` (B: B-spline tableau, E: weighted divided differences of the
//! natural end conditions, Lyche, Schumaker & Sepehrnoori 1983). Its value and derivatives come
//! from the de Boor-type evaluation of `SPLDER`. OpenSim's ID tool takes q, q̇, q̈ from degree-5
//! (m = 3) splines of the filtered coordinates; its `ExternalForce` interpolates load data with
//! degree-3 (m = 2) splines. This file reimplements those routines; results agree with OpenSim's
//! to rounding (tests against OpenSim 4.6 in `crates/kinetics/tests`).

use crate::error::{Result, SignalError};

/// Relative rounding tolerance of GCVSPL (its `EPS`).
const EPS: f64 = 1e-15;

/// An interpolating natural spline of half order `m` (degree 2m − 1) through `(x_i, y_i)`.
#[derive(Debug, Clone, PartialEq)]
pub struct GcvSpline {
    m: usize,
    x: Vec<f64>,
    c: Vec<f64>,
}

/// The factorised spline system `(B + p W⁻¹E)` of one knot sequence (it does not depend on the
/// data), to fit many columns sampled at the same times with one factorisation each.
#[derive(Debug, Clone, PartialEq)]
pub struct GcvBasis {
    m: usize,
    x: Vec<f64>,
    lu: Vec<f64>,
}

impl GcvBasis {
    /// Builds and factorises the system for half order `m` in 2..=4 (cubic, quintic, heptic) on
    /// at least `2m` strictly increasing, finite knots.
    pub fn new(m: usize, x: &[f64]) -> Result<GcvBasis> {
        let n = x.len();
        if !(2..=4).contains(&m) {
            return Err(SignalError::BadParameter {
                name: "GCV spline half order",
                value: m.to_string(),
                hint: "use 2, 3 or 4 (cubic, quintic, heptic)",
            });
        }
        if n < 2 * m {
            return Err(SignalError::TooShort { what: "GCV spline", len: n, min: 2 * m });
        }
        crate::error::check_finite("GCV spline knots", x)?;
        if let Some(i) = x.windows(2).position(|w| w[1] <= w[0]) {
            return Err(SignalError::NotIncreasing { what: "GCV spline knots", index: i + 1 });
        }
        let m2m1 = 2 * m - 1;
        let m2p1 = 2 * m + 1;
        let mut b = vec![0.0; n * m2m1];
        let mut we = vec![0.0; n * m2p1];
        let bl = basis(m, x, &mut b);
        let el = prep(m, x, &mut we) / bl;
        // pseudo-interpolation: p·el = ε (GCVSPL's SPLC with VAR = 0, P = 0)
        let dp = EPS / el;
        let (mi, ni) = (m as isize, n as isize);
        let mut bwe = vec![0.0; n * m2p1];
        for i in 1..=ni {
            let km = (-mi).max(1 - i);
            let kp = mi.min(ni - i);
            for k in km..=kp {
                let e = ((i - 1) * m2p1 as isize + k + mi) as usize;
                bwe[e] = if k.abs() == mi {
                    dp * we[e]
                } else {
                    b[((i - 1) * m2m1 as isize + k + mi - 1) as usize] + dp * we[e]
                };
            }
        }
        bandet(&mut bwe, m, n);
        Ok(GcvBasis { m, x: x.to_vec(), lu: bwe })
    }

    /// The weights of the `ider`-th derivative at `t` (`ider <= 2m`) for every spline fitted on
    /// these knots: SPLDER is linear in the coefficients, so `s⁽ⁱᵈᵉʳ⁾(t) = Σⱼ wⱼ c_{first+j}`
    /// over the at most 2m coefficients that reach `t`. One tableau per weight then serves any
    /// number of splines ([`GcvSpline::apply`]), instead of one tableau per spline.
    pub fn weights(&self, ider: usize, t: f64) -> SplineWeights {
        let (m, n) = (self.m, self.x.len());
        let l = search(&self.x, t).unsigned_abs();
        // SPLDER reads c[j − m − 1] for j in l+1 ..= l+2m within m+1 ..= n+m
        let first = l.saturating_sub(m);
        let last = (l + m).min(n).saturating_sub(1);
        let mut w = SplineWeights { first, len: (last + 1).saturating_sub(first), w: [0.0; 8] };
        for (p, wp) in w.w.iter_mut().take(w.len).enumerate() {
            *wp = splder(ider, m, t, &self.x, |i| if i == first + p { 1.0 } else { 0.0 });
        }
        w
    }

    /// The spline through `(x_i, y_i)` (`y` finite, as long as the knots).
    pub fn fit(&self, y: &[f64]) -> Result<GcvSpline> {
        let n = self.x.len();
        if y.len() != n {
            return Err(SignalError::LengthMismatch { what: "GCV spline", a: n, b: y.len() });
        }
        crate::error::check_finite("GCV spline values", y)?;
        let mut c = vec![0.0; n];
        bansol(&self.lu, y, &mut c, self.m, n);
        crate::error::check_finite("GCV spline coefficients (knots too close?)", &c)?;
        Ok(GcvSpline { m: self.m, x: self.x.clone(), c })
    }
}

/// Linear weights of one derivative at one time over a basis's coefficients
/// ([`GcvBasis::weights`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SplineWeights {
    first: usize,
    len: usize,
    w: [f64; 8],
}

impl GcvSpline {
    /// The derivative that `w` was made for (same knots: [`GcvBasis::weights`] of the basis this
    /// spline was fitted on); NaN if `w` reaches beyond this spline's coefficients.
    pub fn apply(&self, w: &SplineWeights) -> f64 {
        match (self.c.get(w.first..w.first + w.len), w.w.get(..w.len)) {
            (Some(c), Some(w)) => c.iter().zip(w).map(|(c, w)| c * w).sum(),
            _ => f64::NAN,
        }
    }

    /// Fits the spline (half order `m` in 2..=4: cubic, quintic, heptic) through at least `2m`
    /// points with strictly increasing, finite `x` and finite `y` (see [`GcvBasis`] to fit
    /// several columns on the same knots).
    pub fn interpolating(m: usize, x: &[f64], y: &[f64]) -> Result<GcvSpline> {
        if y.len() != x.len() {
            return Err(SignalError::LengthMismatch { what: "GCV spline", a: x.len(), b: y.len() });
        }
        GcvBasis::new(m, x)?.fit(y)
    }

    /// Knots.
    pub fn knots(&self) -> &[f64] {
        &self.x
    }

    /// The `ider`-th derivative (0: the value) at `t` (`ider <= 2m`); outside the knots the
    /// spline continues as the polynomial of degree m − 1 of its end interval.
    pub fn derivative(&self, ider: usize, t: f64) -> f64 {
        splder(ider, self.m, t, &self.x, |i| self.c[i]) // ok: SPLDER reads i < n = c.len()
    }

    /// Value, first and second derivative at `t`.
    pub fn eval3(&self, t: f64) -> [f64; 3] {
        [self.derivative(0, t), self.derivative(1, t), self.derivative(2, t)]
    }
}

/// B-spline tableau `B(1−m : m−1, n)` (GCVSPL's BASIS); returns its L1 norm per row.
fn basis(m: usize, x: &[f64], b: &mut [f64]) -> f64 {
    let n = x.len() as isize;
    let mi = m as isize;
    let m2m1 = 2 * mi - 1;
    let (mm1, mp1, m2) = (mi - 1, mi + 1, 2 * mi);
    let xa = |k: isize| x[(k - 1) as usize]; // 1-based knot
    let mut q = [0.0f64; 8]; // Q(1−m : m), m <= 4
    let qi = |j: isize| (j + mi - 1) as usize;
    for l in 1..=n {
        q.iter_mut().for_each(|v| *v = 0.0);
        q[qi(mm1)] = 1.0;
        if l != 1 && l != n {
            q[qi(mm1)] = 1.0 / (xa(l + 1) - xa(l - 1));
        }
        let arg = xa(l);
        for i in 3..=m2 {
            let mut ir = mp1 - i;
            let mut v = q[qi(ir)];
            if l < i {
                // left-hand B-splines
                for j in (l + 1)..=i {
                    let u = v;
                    v = q[qi(ir + 1)];
                    q[qi(ir)] = u + (xa(j) - arg) * v;
                    ir += 1;
                }
            }
            let j1 = (l - i + 1).max(1);
            let j2 = (l - 1).min(n - i);
            if j1 <= j2 {
                // ordinary B-splines
                for j in j1..=j2 {
                    let u = v;
                    v = q[qi(ir + 1)];
                    q[qi(ir)] = if i < m2 {
                        let y = xa(i + j);
                        u + (v - u) * (y - arg) / (y - xa(j))
                    } else {
                        (arg - xa(j)) * u + (xa(i + j) - arg) * v
                    };
                    ir += 1;
                }
            }
            let nmip1 = n - i + 1;
            if nmip1 < l {
                // right-hand B-splines
                for j in nmip1..=(l - 1) {
                    let u = v;
                    v = q[qi(ir + 1)];
                    q[qi(ir)] = (arg - xa(j)) * u + v;
                    ir += 1;
                }
            }
        }
        for j in -mm1..=mm1 {
            b[((l - 1) * m2m1 + j + mi - 1) as usize] = q[qi(j)];
        }
    }
    // zero the unused corners
    for i in 1..=mm1 {
        for k in i..=mm1 {
            b[((i - 1) * m2m1 - k + mi - 1) as usize] = 0.0;
            b[((n - i) * m2m1 + k + mi - 1) as usize] = 0.0;
        }
    }
    b.iter().map(|v| v.abs()).sum::<f64>() / n as f64
}

/// Weighted divided-difference matrix `WE(−m : m, n)` with unit weights (GCVSPL's PREP);
/// returns its L1 norm per row.
fn prep(m: usize, x: &[f64], we: &mut [f64]) -> f64 {
    let n = x.len() as isize;
    let mi = m as isize;
    let (m2, mp1, m2m1, m2p1, nm) = (2 * mi, mi + 1, 2 * mi - 1, 2 * mi + 1, n - mi);
    let xa = |k: isize| x[(k - 1) as usize];
    let mut f1 = -1.0f64;
    for i in 2..=mi {
        f1 *= -(i as f64);
    }
    for i in mp1..=m2m1 {
        f1 *= i as f64;
    }
    let (mut i1, mut i2, mut jm) = (1isize, mi, mp1);
    for j in 1..=n {
        let mut inc = m2p1;
        let f;
        if j > nm {
            f1 = -f1;
            f = f1;
        } else if j < mp1 {
            inc = 1;
            f = f1;
        } else {
            f = f1 * (xa(j + mi) - xa(j - mi));
        }
        if j > mp1 {
            i1 += 1;
        }
        if i2 < n {
            i2 += 1;
        }
        let mut jj = jm;
        // divided-difference coefficients
        let mut ff = f;
        let y = xa(i1);
        for i in (i1 + 1)..=i2 {
            ff /= y - xa(i);
        }
        we[(jj - 1) as usize] = ff;
        jj += m2;
        for l in (i1 + 1)..=(i2 - 1) {
            let mut ff = f;
            let y = xa(l);
            for i in i1..=(l - 1) {
                ff /= y - xa(i);
            }
            for i in (l + 1)..=i2 {
                ff /= y - xa(i);
            }
            we[(jj - 1) as usize] = ff;
            jj += m2;
        }
        let mut ff = f;
        let y = xa(i2);
        for i in i1..=(i2 - 1) {
            ff /= y - xa(i);
        }
        we[(jj - 1) as usize] = ff;
        jm += inc;
    }
    // zero the upper-left and lower-right corners
    let mut kl = 1isize;
    let n2m = m2p1 * n + 1;
    for i in 1..=mi {
        let ku = kl + mi - i;
        for k in kl..=ku {
            we[(k - 1) as usize] = 0.0;
            we[(n2m - k - 1) as usize] = 0.0;
        }
        kl += m2p1;
    }
    we.iter().map(|v| v.abs()).sum::<f64>() / n as f64
}

/// In-place LU decomposition (no pivoting) of a band matrix `E(−m : m, n)` (GCVSPL's BANDET).
fn bandet(e: &mut [f64], m: usize, n: usize) {
    let (mi, ni) = (m as isize, n as isize);
    let w = 2 * mi + 1;
    let at = |i: isize, k: isize| ((i - 1) * w + k + mi) as usize; // element e(i, i+k)
    for i in 1..=ni {
        let mut di = e[at(i, 0)];
        let mlo = mi.min(i - 1);
        for k in 1..=mlo {
            di -= e[at(i, -k)] * e[at(i - k, k)];
        }
        e[at(i, 0)] = di;
        let lm = mi.min(ni - i);
        for l in 1..=lm {
            let mut dl = e[at(i + l, -l)];
            let km = (mi - l).min(i - 1);
            if km >= 1 {
                let mut du = e[at(i, l)];
                for k in 1..=km {
                    du -= e[at(i, -k)] * e[at(i - k, l + k)];
                    dl -= e[at(i + l, -l - k)] * e[at(i - k, k)];
                }
                e[at(i, l)] = du;
            }
            e[at(i + l, -l)] = dl / di;
        }
    }
}

/// Solves `E c = y` with the LU factors from [`bandet`] (GCVSPL's BANSOL).
fn bansol(e: &[f64], y: &[f64], c: &mut [f64], m: usize, n: usize) {
    let (mi, ni) = (m as isize, n as isize);
    let w = 2 * mi + 1;
    let at = |i: isize, k: isize| ((i - 1) * w + k + mi) as usize;
    let ci = |i: isize| (i - 1) as usize;
    c[0] = y[0];
    for i in 2..=ni {
        let mut d = y[ci(i)];
        for k in 1..=mi.min(i - 1) {
            d -= e[at(i, -k)] * c[ci(i - k)];
        }
        c[ci(i)] = d;
    }
    c[ci(ni)] /= e[at(ni, 0)];
    for i in (1..ni).rev() {
        let mut d = c[ci(i)];
        for k in 1..=mi.min(ni - i) {
            d -= e[at(i, k)] * c[ci(i + k)];
        }
        c[ci(i)] = d / e[at(i, 0)];
    }
}

/// Knot interval `L` with `x_L <= t < x_{L+1}` (1-based; 0 left of the knots, n at or right of
/// the last) (GCVSPL's SEARCH, by bisection).
fn search(x: &[f64], t: f64) -> isize {
    let n = x.len();
    if t < x[0] {
        return 0;
    }
    if t >= x[n - 1] {
        return n as isize;
    }
    // x[l-1] <= t < x[l]  (1-based l)
    x.partition_point(|&v| v <= t) as isize
}

/// Value (`ider = 0`) or `ider`-th derivative of the spline at `t` (GCVSPL's SPLDER).
/// `c(i)` is coefficient `i` (0-based), read for `i` in `l − m ..= l + m − 1` within the knots.
fn splder(ider: usize, m: usize, t: f64, x: &[f64], c: impl Fn(usize) -> f64) -> f64 {
    let m2 = 2 * m as isize;
    let id = ider as isize;
    let k = m2 - id;
    if k < 1 {
        return 0.0;
    }
    let n = x.len() as isize;
    let mi = m as isize;
    let l = search(x, t);
    let xa = |j: isize| x[(j - 1) as usize];
    let mut q = [0.0f64; 8]; // Q(1 : 2m)
    let qa = |j: isize| (j - 1) as usize;
    let (mp1, npm, m2m1, k1, nk) = (mi + 1, n + mi, m2 - 1, k - 1, n - k);
    let lk = l - k;
    let lk1 = lk + 1;
    let mut jl = l + 1;
    let ju = l + m2;
    let mut ii = n - m2;
    let mut ml = -l;
    for j in jl..=ju {
        q[qa(j + ml)] = if j >= mp1 && j <= npm { c((j - mi - 1) as usize) } else { 0.0 };
    }
    // differences of the B-spline coefficients for a derivative
    if id > 0 {
        jl -= m2;
        ml += m2;
        for i in 1..=id {
            jl += 1;
            ii += 1;
            let j1 = jl.max(1);
            let j2 = l.min(ii);
            let mi2 = m2 - i;
            let mut j = j2 + 1;
            for _ in j1..=j2 {
                j -= 1;
                let jm = ml + j;
                q[qa(jm)] = (q[qa(jm)] - q[qa(jm - 1)]) / (xa(j + mi2) - xa(j));
            }
            if jl < 1 {
                let i1 = i + 1;
                let mut j = ml + 1;
                for _ in i1..=ml {
                    j -= 1;
                    q[qa(j)] = -q[qa(j - 1)];
                }
            }
        }
        for j in 1..=k {
            q[qa(j)] = q[qa(j + id)];
        }
    }
    // lower half of the evaluation tableau
    for i in 1..=k1 {
        let nki = nk + i;
        let mut ir = k;
        let mut jj = l;
        let ki = k - i;
        let nki1 = nki + 1;
        // right-hand splines
        for _ in nki1..=l {
            q[qa(ir)] = q[qa(ir - 1)] + (t - xa(jj)) * q[qa(ir)];
            jj -= 1;
            ir -= 1;
        }
        // middle B-splines
        let lk1i = lk1 + i;
        let j1 = lk1i.max(1);
        let j2 = l.min(nki);
        for _ in j1..=j2 {
            let xjki = xa(jj + ki);
            let z = q[qa(ir)];
            q[qa(ir)] = z + (xjki - t) * (q[qa(ir - 1)] - z) / (xjki - xa(jj));
            ir -= 1;
            jj -= 1;
        }
        // left-hand B-splines
        if lk1i <= 0 {
            let mut jj = ki;
            for _ in 1..=(1 - lk1i) {
                q[qa(ir)] += (xa(jj) - t) * q[qa(ir - 1)];
                jj -= 1;
                ir -= 1;
            }
        }
    }
    let mut z = q[qa(k)];
    for j in k..=m2m1 {
        if id > 0 {
            z *= j as f64;
        }
    }
    z
}
