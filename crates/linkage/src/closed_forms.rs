//! Textbook closed forms used to check the general solvers: Freudenstein's equation of the
//! four-bar, Grashof's classification, and the offset slider-crank (Norton, *Design of
//! Machinery*, §4.5, §2.12, §4.6, §7.3; docs/theory/linkage.md Eqs. 23–27).

/// Grashof class of a four-bar with ground `d`, crank `a`, coupler `b`, rocker `c`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GrashofClass {
    /// s + l < p + q and the shortest link is the crank: crank-rocker.
    CrankRocker,
    /// s + l < p + q and the shortest is the ground: double crank (drag link).
    DoubleCrank,
    /// s + l < p + q and the shortest is the coupler: double rocker (Grashof).
    GrashofDoubleRocker,
    /// s + l > p + q: no link turns fully (triple rocker).
    NonGrashof,
    /// s + l = p + q: change point (passes a dead centre where it may change branch).
    ChangePoint,
}

/// Grashof's condition `s + l ≤ p + q` and the resulting class; the crank is `a`.
pub fn grashof(a: f64, b: f64, c: f64, d: f64) -> GrashofClass {
    let mut v = [a, b, c, d];
    v.sort_by(f64::total_cmp);
    let (s, l, pq) = (v[0], v[3], v[1] + v[2]);
    let tol = 1e-12 * l;
    if (s + l - pq).abs() <= tol {
        GrashofClass::ChangePoint
    } else if s + l > pq {
        GrashofClass::NonGrashof
    } else if s == d {
        GrashofClass::DoubleCrank
    } else if s == a || s == c {
        // shortest on a pivoted side link: it is the crank (if a) or the rocker turns (if c)
        GrashofClass::CrankRocker
    } else {
        GrashofClass::GrashofDoubleRocker
    }
}

/// Freudenstein's output angle θ4 of a four-bar (ground d along +x from A to D, crank a at θ2,
/// coupler b, rocker c): `K1 cos θ4 − K2 cos θ2 + K3 = cos(θ2 − θ4)` with `K1 = d/a`,
/// `K2 = d/c`, `K3 = (a² − b² + c² + d²)/(2ac)`, solved as
/// `θ4 = 2 atan((−B ± √(B² − 4AC)) / (2A))`, `A = cos θ2 − K1 − K2 cos θ2 + K3`,
/// `B = −2 sin θ2`, `C = K1 − (K2 + 1) cos θ2 + K3`. `open = true` takes the "−" root (open
/// circuit), `false` the "+" (crossed). `None` when the linkage cannot close at θ2.
pub fn freudenstein_theta4(a: f64, b: f64, c: f64, d: f64, theta2: f64, open: bool) -> Option<f64> {
    let (k1, k2, k3) = (d / a, d / c, (a * a - b * b + c * c + d * d) / (2.0 * a * c));
    let (s2, c2) = theta2.sin_cos();
    let ca = c2 - k1 - k2 * c2 + k3;
    let cb = -2.0 * s2;
    let cc = k1 - (k2 + 1.0) * c2 + k3;
    let disc = cb * cb - 4.0 * ca * cc;
    if disc < 0.0 {
        return None;
    }
    let root = if open { -disc.sqrt() } else { disc.sqrt() };
    Some(2.0 * ((-cb + root) / (2.0 * ca)).atan())
}

/// Slider position x_C, velocity and acceleration of an offset slider-crank (crank r at θ with
/// rate ω, constant; rod l; slider on y = e, on the +x side):
/// `x = r cos θ + √(l² − (r sin θ − e)²)` and its first two time derivatives [m, m/s, m/s²].
pub fn slider_crank(r: f64, l: f64, e: f64, theta: f64, omega: f64) -> Option<(f64, f64, f64)> {
    let (s, c) = theta.sin_cos();
    let h = r * s - e;
    let w2 = l * l - h * h;
    if !(w2 > 0.0) {
        return None;
    }
    let w = w2.sqrt();
    let x = r * c + w;
    // h' = r c ω; w' = −h h'/w
    let hd = r * c * omega;
    let hdd = -r * s * omega * omega;
    let wd = -h * hd / w;
    let wdd = -(hd * hd + h * hdd + wd * wd) / w;
    let v = -r * s * omega + wd;
    let acc = -r * c * omega * omega + wdd;
    Some((x, v, acc))
}
