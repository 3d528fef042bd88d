//! The validation chain of `exodyn compare` (seed 003 §6.5; docs/validation.md): CSV files
//! with any abscissa column, angle-convention mapping (`knee=180-knee_exp`, preset `seed003`
//! for §6.5's θ_K = 180° − θ_K,exp and θ_H = θ_H,exp − 180°), cycle cutting (by a period, by
//! the rising mid-level crossings of a column, or by given event times), the mean cycle
//! resampled to N points, and phase alignment of two mean cycles by circular cross-correlation.

// Index loops mirror the resampling formulas.
#![allow(clippy::needless_range_loop)]

use anyhow::{Context, Result, bail};
use exodyn_mocap::Table;
use exodyn_signal::{Interpolation, resample};
use std::path::Path;

/// Largest number of rows a CSV may hold (a bound on the allocation).
pub const MAX_ROWS: usize = 20_000_000;

/// Reads a CSV whose abscissa is column `x` (default: the first column, whatever its name);
/// the other columns become the table's columns and the abscissa its `time`.
pub fn parse_csv_any(text: &str, path: &Path, x: Option<&str>) -> Result<Table> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let Some((_, head)) = lines.next() else {
        bail!("{}: empty file; a CSV needs a header row", path.display());
    };
    let labels: Vec<String> = head.split(',').map(|s| s.trim().to_string()).collect();
    let xi = match x {
        Some(name) => labels.iter().position(|l| l == name).with_context(|| {
            format!(
                "{}: no column {name:?} for --x (columns: {})",
                path.display(),
                labels.join(", ")
            )
        })?,
        None => 0,
    };
    let cols: Vec<String> =
        labels.iter().enumerate().filter(|(i, _)| *i != xi).map(|(_, l)| l.clone()).collect();
    let mut t = Table::new(path.display().to_string(), cols, false);
    let mut row = vec![0.0; labels.len().saturating_sub(1)];
    for (ln, line) in lines {
        if t.n_rows() >= MAX_ROWS {
            bail!("{}: more than {MAX_ROWS} rows", path.display());
        }
        let fields: Vec<&str> = line.split(',').collect();
        if fields.len() != labels.len() {
            bail!(
                "{}: line {}: {} fields for {} columns",
                path.display(),
                ln + 1,
                fields.len(),
                labels.len()
            );
        }
        let mut k = 0;
        let mut xv = f64::NAN;
        for (i, f) in fields.iter().enumerate() {
            let f = f.trim();
            let v = if f.is_empty() {
                f64::NAN
            } else {
                f.parse::<f64>().with_context(|| {
                    format!("{}: line {}: field {:?} is not a number", path.display(), ln + 1, f)
                })?
            };
            if i == xi {
                xv = v;
            } else {
                row[k] = v;
                k += 1;
            }
        }
        if !xv.is_finite() {
            bail!(
                "{}: line {}: the abscissa {:?} is not a number",
                path.display(),
                ln + 1,
                labels[xi]
            );
        }
        if let Some(&last) = t.time.last()
            && xv <= last
        {
            bail!(
                "{}: line {}: the abscissa {:?} must increase ({xv} after {last}); choose \
                 another with --x",
                path.display(),
                ln + 1,
                labels[xi]
            );
        }
        t.push_row(xv, &row)?;
    }
    if t.n_rows() < 2 {
        bail!("{}: fewer than two rows", path.display());
    }
    Ok(t)
}

/// The named mapping presets: `seed003` (§6.5: knee flexion θ_K = 180° − θ_K,exp, hip
/// θ_H = θ_H,exp − 180°, from columns `knee_exp`, `hip_exp` into `knee_angle`, `hip_angle`).
pub fn preset_maps(name: &str) -> Option<Vec<String>> {
    match name {
        "seed003" => {
            Some(vec!["knee_angle=180-knee_exp".to_string(), "hip_angle=hip_exp-180".to_string()])
        }
        _ => None,
    }
}

/// A linear mapping `NEW = a·COL + b` parsed from `NEW=EXPR`, EXPR a sum of terms `±c`,
/// `±COL`, `±c*COL` or `±COL*c` naming one column.
#[derive(Debug, Clone, PartialEq)]
pub struct Mapping {
    /// The new (or replaced) column.
    pub target: String,
    /// The source column.
    pub source: String,
    /// Factor a.
    pub scale: f64,
    /// Offset b.
    pub offset: f64,
}

/// Parses `NEW=EXPR` (see [`Mapping`]).
pub fn parse_map(s: &str) -> Result<Mapping> {
    let Some((target, expr)) = s.split_once('=') else {
        bail!("--map {s:?}: expected NEW=EXPR, e.g. knee=180-knee_exp, or a preset (seed003)");
    };
    let target = target.trim().to_string();
    let mut terms: Vec<(f64, String)> = Vec::new();
    let mut cur = String::new();
    let mut sign = 1.0;
    let flush = |cur: &mut String, sign: f64, terms: &mut Vec<(f64, String)>| {
        if !cur.trim().is_empty() {
            terms.push((sign, cur.trim().to_string()));
        }
        cur.clear();
    };
    for ch in expr.chars() {
        match ch {
            '+' | '-' if !exponent_pending(&cur) => {
                flush(&mut cur, sign, &mut terms);
                sign = if ch == '-' { -1.0 } else { 1.0 };
            }
            _ => cur.push(ch),
        }
    }
    flush(&mut cur, sign, &mut terms);
    let (mut scale, mut offset, mut source) = (0.0, 0.0, None::<String>);
    for (sg, term) in terms {
        let (k, col) = match term.split_once('*') {
            Some((a, b)) => match (a.trim().parse::<f64>(), b.trim().parse::<f64>()) {
                (Ok(k), Err(_)) => (k, Some(b.trim().to_string())),
                (Err(_), Ok(k)) => (k, Some(a.trim().to_string())),
                _ => bail!("--map {s:?}: term {term:?} must be NUMBER*COLUMN"),
            },
            None => match term.parse::<f64>() {
                Ok(c) => (c, None),
                Err(_) => (1.0, Some(term.clone())),
            },
        };
        match col {
            None => offset += sg * k,
            Some(c) => {
                if source.as_ref().is_some_and(|s| *s != c) {
                    bail!("--map {s:?}: the expression may name one column only");
                }
                source = Some(c);
                scale += sg * k;
            }
        }
    }
    let Some(source) = source else { bail!("--map {s:?}: the expression names no column") };
    if target.is_empty() || !(scale.is_finite() && offset.is_finite()) {
        bail!("--map {s:?}: give a target name and finite numbers");
    }
    Ok(Mapping { target, source, scale, offset })
}

/// Whether `cur` is a number's mantissa followed by `e`/`E` (so a sign continues it).
fn exponent_pending(cur: &str) -> bool {
    let c = cur.trim();
    (c.ends_with('e') || c.ends_with('E')) && c[..c.len() - 1].parse::<f64>().is_ok()
}

/// Applies `m` to `t` (adds the target column, or replaces it).
pub fn apply_map(t: &mut Table, m: &Mapping, path: &Path) -> Result<()> {
    let src = t.column_by_name(&m.source).with_context(|| {
        format!(
            "--map: column {:?} is not in {} (columns: {})",
            m.source,
            path.display(),
            t.columns.join(", ")
        )
    })?;
    let vals: Vec<f64> = src.iter().map(|v| m.scale * v + m.offset).collect();
    let nc = t.columns.len();
    match t.column_index(&m.target) {
        Some(c) => {
            for (r, v) in vals.iter().enumerate() {
                t.data[r * nc + c] = *v;
            }
        }
        None => {
            let mut data = Vec::with_capacity(t.data.len() + vals.len());
            for (r, v) in vals.iter().enumerate() {
                data.extend_from_slice(&t.data[r * nc..(r + 1) * nc]);
                data.push(*v);
            }
            t.data = data;
            t.columns.push(m.target.clone());
        }
    }
    Ok(())
}

/// How to cut a file into cycles.
#[derive(Debug, Clone, PartialEq)]
pub enum Cycles {
    /// Consecutive windows of this length (abscissa units) from the first sample.
    Period(f64),
    /// Between successive upward crossings of this column's mid-level (with 10 % hysteresis).
    Rise(String),
    /// Between these successive event abscissae.
    Events(Vec<f64>),
}

/// Parses `period:P`, `rise:COLUMN` or `events:T1,T2,…`.
pub fn parse_cycles(s: &str) -> Result<Cycles> {
    match s.split_once(':') {
        Some(("period", v)) => match v.trim().parse::<f64>() {
            Ok(p) if p > 0.0 && p.is_finite() => Ok(Cycles::Period(p)),
            _ => bail!("--cycles {s}: the period must be a positive number"),
        },
        Some(("rise", c)) if !c.trim().is_empty() => Ok(Cycles::Rise(c.trim().to_string())),
        Some(("events", v)) => {
            let ev: Result<Vec<f64>, _> = v.split(',').map(|x| x.trim().parse::<f64>()).collect();
            match ev {
                Ok(e) if e.len() >= 2 && e.windows(2).all(|w| w[1] > w[0]) => Ok(Cycles::Events(e)),
                _ => bail!("--cycles {s}: give at least two increasing event abscissae"),
            }
        }
        _ => bail!("--cycles {s}: expected period:P, rise:COLUMN or events:T1,T2,..."),
    }
}

/// The cycle windows `[start, end)` of `t` by `c`.
pub fn windows(t: &Table, c: &Cycles, path: &Path) -> Result<Vec<(f64, f64)>> {
    let (x0, x1) = match (t.time.first(), t.time.last()) {
        (Some(a), Some(b)) => (*a, *b),
        _ => bail!("{}: no samples", path.display()),
    };
    let w: Vec<(f64, f64)> = match c {
        Cycles::Period(p) => {
            let n = ((x1 - x0) / p + 1e-9).floor() as usize;
            (0..n.min(100_000)).map(|k| (x0 + k as f64 * p, x0 + (k + 1) as f64 * p)).collect()
        }
        Cycles::Events(e) => {
            e.windows(2).map(|w| (w[0], w[1])).filter(|w| w.0 >= x0 && w.1 <= x1).collect()
        }
        Cycles::Rise(col) => {
            let v = t.column_by_name(col).with_context(|| {
                format!("--cycles rise:{col}: no column {col:?} in {}", path.display())
            })?;
            let (lo, hi) = v
                .iter()
                .filter(|x| x.is_finite())
                .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
            let mid = 0.5 * (lo + hi);
            let hyst = 0.1 * (hi - lo);
            let mut armed = false;
            let mut cross = Vec::new();
            for i in 1..v.len() {
                if v[i] < mid - hyst {
                    armed = true;
                }
                if armed && v[i - 1] < mid && v[i] >= mid {
                    let f = (mid - v[i - 1]) / (v[i] - v[i - 1]);
                    cross.push(t.time[i - 1] + f * (t.time[i] - t.time[i - 1]));
                    armed = false;
                }
            }
            cross.windows(2).map(|w| (w[0], w[1])).collect()
        }
    };
    if w.is_empty() {
        bail!("{}: no complete cycle found by {c:?}", path.display());
    }
    Ok(w)
}

/// The mean over `wins` of each column resampled (cubic spline) to `n` points from 0 to 100 %
/// of each window; a table with time 0…100 [%].
pub fn mean_cycle(t: &Table, wins: &[(f64, f64)], n: usize, path: &Path) -> Result<Table> {
    let mut out = Table::new(t.name.clone(), t.columns.clone(), t.in_degrees);
    let mut acc = vec![vec![0.0; n]; t.columns.len()];
    for (c, name) in t.columns.iter().enumerate() {
        let col = t.column(c).unwrap_or_default();
        if col.iter().any(|v| !v.is_finite()) {
            bail!(
                "{}: column {name:?} has gaps (NaN); fill them first (exodyn convert --fill-gaps N)",
                path.display()
            );
        }
        for &(a, b) in wins {
            let u: Vec<f64> = (0..n).map(|k| a + (b - a) * k as f64 / (n - 1) as f64).collect();
            let r = resample(&t.time, &col, &u, Interpolation::Spline)?;
            for (s, v) in acc[c].iter_mut().zip(r) {
                *s += v / wins.len() as f64;
            }
        }
    }
    let mut row = vec![0.0; t.columns.len()];
    for k in 0..n {
        for c in 0..t.columns.len() {
            row[c] = acc[c][k];
        }
        out.push_row(100.0 * k as f64 / (n - 1) as f64, &row)?;
    }
    Ok(out)
}

/// Value of the periodic cycle `x` (points 0…n−1 over 0…100 %, the last equal in phase to the
/// first) at fractional index `u` (Catmull–Rom cubic, periodic).
fn periodic_at(x: &[f64], u: f64) -> f64 {
    let m = x.len() - 1; // distinct phases
    let i = u.floor();
    let f = u - i;
    let at = |k: f64| x[(k.rem_euclid(m as f64)) as usize % m];
    let (p0, p1, p2, p3) = (at(i - 1.0), at(i), at(i + 1.0), at(i + 2.0));
    0.5 * (2.0 * p1
        + (-p0 + p2) * f
        + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * f * f
        + (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * f * f * f)
}

/// `x` shifted by `s` points of its cycle: `y(k) = x(k + s)`.
pub fn shift_cycle(x: &[f64], s: f64) -> Vec<f64> {
    (0..x.len()).map(|k| periodic_at(x, k as f64 + s)).collect()
}

/// The shift `s` (points of the cycle, within ±half a cycle) maximising the summed normalised
/// circular cross-correlation of `a[c]` with `b[c]` shifted by `s`: b(k + s) ≈ a(k).
pub fn best_shift(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    let Some(n) = a.first().map(|v| v.len()) else { return 0.0 };
    if n < 4 {
        return 0.0;
    }
    let m = n - 1;
    let corr = |s: f64| -> f64 {
        let mut tot = 0.0;
        for (xa, xb) in a.iter().zip(b) {
            let sb = shift_cycle(xb, s);
            let ma = xa[..m].iter().sum::<f64>() / m as f64;
            let mb = sb[..m].iter().sum::<f64>() / m as f64;
            let (mut num, mut da, mut db) = (0.0, 0.0, 0.0);
            for k in 0..m {
                num += (xa[k] - ma) * (sb[k] - mb);
                da += (xa[k] - ma).powi(2);
                db += (sb[k] - mb).powi(2);
            }
            if da > 0.0 && db > 0.0 {
                tot += num / (da * db).sqrt();
            }
        }
        tot
    };
    // integer lags, then golden-section refinement within ±1 point
    let mut best = (f64::MIN, 0.0);
    for l in 0..m {
        let c = corr(l as f64);
        if c > best.0 {
            best = (c, l as f64);
        }
    }
    let (mut lo, mut hi) = (best.1 - 1.0, best.1 + 1.0);
    let g = 0.618_033_988_749_895;
    for _ in 0..40 {
        let (x1, x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if corr(x1) > corr(x2) {
            hi = x2;
        } else {
            lo = x1;
        }
    }
    let s = 0.5 * (lo + hi);
    let half = m as f64 / 2.0;
    if s > half { s - m as f64 } else { s }
}

#[cfg(test)]
#[path = "tests/chain_unit.rs"]
mod tests;
