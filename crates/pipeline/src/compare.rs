//! Comparing two motion files (`exodyn compare A B`): RMSE, maximum absolute deviation and
//! correlation per column, optionally after normalising each to one cycle of N points (seed
//! 003_64053849cb45ee17, §6.5: time-normalised to 0–100 % and resampled to 101 points, Eqs.
//! 15–16), after angle-convention maps, mean cycles and phase alignment ([`chain`]). Values are
//! in the files' units.

pub mod chain;

use anyhow::{Context, Result, bail};
use exodyn_mocap::Table;
use exodyn_mocap::io::{Motion, markers_table, read_motion};
use exodyn_signal::{
    Interpolation, max_abs_deviation, normalize_cycle, pearson, resample, rmse, rmse_2d,
};
use serde::Serialize;
use std::path::{Path, PathBuf};

use crate::UsageError;

/// Options of a comparison (the command line's, `exodyn compare --help`).
#[derive(Debug, Clone, Default)]
pub struct CompareOptions {
    /// File A (the reference).
    pub a: PathBuf,
    /// File B.
    pub b: PathBuf,
    /// Columns to compare (default: every column the files share).
    pub columns: Option<Vec<String>>,
    /// Normalise each file to one cycle of N points first.
    pub normalize_cycles: Option<usize>,
    /// Two columns X, Y for a 2-D RMSE.
    pub rmse_2d: Option<Vec<String>>,
    /// The abscissa column of CSV files (default: the first).
    pub x: Option<String>,
    /// Maps of A's columns, `NEW=EXPR` or a preset (`seed003`).
    pub map: Vec<String>,
    /// How to cut cycles (`period:P`, `rise:COLUMN`, `events:...`).
    pub cycles: Option<String>,
    /// How to cut B's cycles (default: as A's).
    pub cycles_b: Option<String>,
    /// Align B's mean cycle to A's in phase.
    pub align: bool,
    /// Columns the alignment uses (default: the compared columns).
    pub align_on: Option<Vec<String>>,
}

/// The result of [`compare`].
#[derive(Debug, Clone)]
pub struct Comparison {
    /// The report.
    pub report: Report,
    /// The two (possibly cycle-averaged) files have the same sample times.
    pub same_times: bool,
}

/// Comparison of one column.
#[derive(Debug, Clone, Serialize)]
pub struct ColumnReport {
    /// Column label.
    pub column: String,
    /// Samples compared.
    pub n: usize,
    /// Root-mean-square error (file units), Eq. 15.
    pub rmse: f64,
    /// Maximum absolute deviation (file units).
    pub max_abs_deviation: f64,
    /// Pearson correlation; `null` when a signal is constant.
    pub correlation: Option<f64>,
}

/// The whole report (`exodyn compare --json` prints it).
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// File A as given.
    pub a: String,
    /// File B as given.
    pub b: String,
    /// Points of the one-cycle normalisation (with --normalize-cycles, without --cycles).
    pub normalized_points: Option<usize>,
    /// One report per compared column.
    pub columns: Vec<ColumnReport>,
    /// The 2-D RMSE of two columns (with --rmse-2d).
    pub rmse_2d: Option<Rmse2d>,
    /// Cycles averaged in A and B (with --cycles).
    pub cycles: Option<(usize, usize)>,
    /// Phase shift applied to B, % of the cycle (with --align): B(p + shift) is compared with A(p).
    pub phase_shift_percent: Option<f64>,
}

/// The 2-D RMSE of a pair of columns (file units), seed 003 Eq. 16.
#[derive(Debug, Clone, Serialize)]
pub struct Rmse2d {
    /// The X column.
    pub x: String,
    /// The Y column.
    pub y: String,
    /// √(mean((xa − xb)² + (ya − yb)²)).
    pub rmse_2d: f64,
}

fn load(path: &Path, x: Option<&str>) -> Result<Table> {
    let is_csv = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv"));
    if is_csv {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let first = text.lines().next().unwrap_or("").split(',').next().unwrap_or("").trim();
        if x.is_some() || !first.eq_ignore_ascii_case("time") {
            return chain::parse_csv_any(&text, path, x);
        }
    }
    Ok(match read_motion(path)? {
        Motion::Table(t) => t,
        Motion::Trial(t, meta) => markers_table(&t, meta.map(|m| m.start_time_s)),
        Motion::C3d(f) => markers_table(&f.trial, None),
    })
}

/// The two aligned series of `col`.
fn aligned(
    (a, pa): (&Table, &Path),
    (b, pb): (&Table, &Path),
    col: &str,
    norm: Option<usize>,
) -> Result<(Vec<f64>, Vec<f64>)> {
    let get = |t: &Table, which: &Path| {
        t.column_by_name(col)
            .with_context(|| format!("column {col:?} is not in {}", which.display()))
    };
    let (xa, xb) = (get(a, pa)?, get(b, pb)?);
    let has_gaps = xa.iter().chain(&xb).any(|v| !v.is_finite());
    match norm {
        Some(_) if has_gaps => bail!(
            "column {col:?} has gaps (NaN) in {} or {}; a cycle cannot be normalised across \
             them; fill them first (exodyn convert --fill-gaps N)",
            pa.display(),
            pb.display()
        ),
        Some(n) => Ok((normalize_cycle(&xa, n)?, normalize_cycle(&xb, n)?)),
        None => {
            if a.time.len() == b.time.len()
                && a.time.iter().zip(&b.time).all(|(x, y)| (x - y).abs() < 1e-6)
            {
                // Same samples: compare where both are present (gaps are skipped, n says how many).
                let (ka, kb): (Vec<f64>, Vec<f64>) = xa
                    .iter()
                    .zip(&xb)
                    .filter(|(p, q)| p.is_finite() && q.is_finite())
                    .map(|(p, q)| (*p, *q))
                    .unzip();
                if ka.is_empty() {
                    bail!(
                        "column {col:?} has no sample present in both {} and {}",
                        pa.display(),
                        pb.display()
                    );
                }
                return Ok((ka, kb));
            }
            if has_gaps {
                bail!(
                    "column {col:?} has gaps (NaN) in {} or {} and the files' times differ, so \
                     B cannot be interpolated across them; fill them first (exodyn convert \
                     --fill-gaps N)",
                    pa.display(),
                    pb.display()
                );
            }
            // B at A's times inside the overlap.
            let (b0, b1) =
                (b.time.first().copied().unwrap_or(0.0), b.time.last().copied().unwrap_or(0.0));
            let idx: Vec<usize> =
                (0..a.time.len()).filter(|&i| a.time[i] >= b0 && a.time[i] <= b1).collect();
            if idx.len() < 2 {
                bail!(
                    "the time ranges of {} and {} do not overlap; use --normalize-cycles to \
                     compare shapes",
                    pa.display(),
                    pb.display()
                );
            }
            let t: Vec<f64> = idx.iter().map(|&i| a.time[i]).collect();
            let yb = resample(&b.time, &xb, &t, Interpolation::Spline)?;
            Ok((idx.iter().map(|&i| xa[i]).collect(), yb))
        }
    }
}

/// Compares two files as `exodyn compare` does (see the module documentation); what the options
/// refuse is a [`UsageError`].
pub fn compare(args: &CompareOptions) -> Result<Comparison> {
    if args.normalize_cycles.is_some_and(|n| n < 2) {
        return Err(
            UsageError("--normalize-cycles needs at least 2 points (101 is usual)".into()).into()
        );
    }
    let mut a = load(&args.a, args.x.as_deref())?;
    let mut b = load(&args.b, args.x.as_deref())?;
    for m in &args.map {
        let preset = chain::preset_maps(m);
        let is_preset = preset.is_some();
        let mut applied = 0;
        for e in preset.unwrap_or_else(|| vec![m.clone()]) {
            let mp = chain::parse_map(&e).map_err(|e| UsageError(e.to_string()))?;
            // a preset maps the columns the file has
            if is_preset && a.column_index(&mp.source).is_none() {
                continue;
            }
            chain::apply_map(&mut a, &mp, &args.a)?;
            applied += 1;
        }
        if applied == 0 {
            bail!(
                "--map {m}: {} has none of the preset's columns (knee_exp, hip_exp)",
                args.a.display()
            );
        }
    }
    if args.align && args.cycles.is_none() {
        return Err(UsageError(
            "--align needs --cycles (period:P, rise:COLUMN or events:...)".into(),
        )
        .into());
    }
    let mut cycles_used = None;
    let mut shift_percent = None;
    let mut norm = args.normalize_cycles;
    if let Some(how) = &args.cycles {
        let ca = chain::parse_cycles(how).map_err(|e| UsageError(e.to_string()))?;
        let cb = match &args.cycles_b {
            Some(h) => chain::parse_cycles(h).map_err(|e| UsageError(e.to_string()))?,
            None => ca.clone(),
        };
        let n = args.normalize_cycles.unwrap_or(101);
        let (wa, wb) = (chain::windows(&a, &ca, &args.a)?, chain::windows(&b, &cb, &args.b)?);
        a = chain::mean_cycle(&a, &wa, n, &args.a)?;
        b = chain::mean_cycle(&b, &wb, n, &args.b)?;
        cycles_used = Some((wa.len(), wb.len()));
        norm = None; // both are now N points over 0–100 %
        if args.align {
            let cols: Vec<String> = match (&args.align_on, &args.columns) {
                (Some(c), _) => c.clone(),
                (None, Some(c)) => c.clone(),
                (None, None) => {
                    a.columns.iter().filter(|c| b.column_index(c).is_some()).cloned().collect()
                }
            };
            let get = |t: &Table, c: &str, p: &Path| {
                t.column_by_name(c)
                    .with_context(|| format!("--align-on: column {c:?} is not in {}", p.display()))
            };
            let mut xa = Vec::new();
            let mut xb = Vec::new();
            for c in &cols {
                xa.push(get(&a, c, &args.a)?);
                xb.push(get(&b, c, &args.b)?);
            }
            let s = chain::best_shift(&xa, &xb);
            shift_percent = Some(s * 100.0 / (n - 1) as f64);
            let nc = b.columns.len();
            for c in 0..nc {
                let col = b.column(c).unwrap_or_default();
                let sh = chain::shift_cycle(&col, s);
                for (r, v) in sh.iter().enumerate() {
                    b.data[r * nc + c] = *v;
                }
            }
        }
    }
    let columns = match &args.columns {
        Some(c) => c.clone(),
        None => a.columns.iter().filter(|c| b.column_index(c).is_some()).cloned().collect(),
    };
    if columns.is_empty() {
        bail!("the files have no column in common; name them with --columns");
    }
    let mut reports = Vec::with_capacity(columns.len());
    for col in &columns {
        let (xa, xb) = aligned((&a, &args.a), (&b, &args.b), col, norm)?;
        reports.push(ColumnReport {
            column: col.clone(),
            n: xa.len(),
            rmse: rmse(&xa, &xb)?,
            max_abs_deviation: max_abs_deviation(&xa, &xb)?,
            correlation: pearson(&xa, &xb).ok(),
        });
    }
    let r2 = match &args.rmse_2d {
        Some(pair) if pair.len() == 2 => {
            let (xa, xb) = aligned((&a, &args.a), (&b, &args.b), &pair[0], norm)?;
            let (ya, yb) = aligned((&a, &args.a), (&b, &args.b), &pair[1], norm)?;
            Some(Rmse2d {
                x: pair[0].clone(),
                y: pair[1].clone(),
                rmse_2d: rmse_2d(&xa, &ya, &xb, &yb)?,
            })
        }
        Some(_) => return Err(UsageError("--rmse-2d takes exactly two columns, X,Y".into()).into()),
        None => None,
    };
    let report = Report {
        a: args.a.display().to_string(),
        b: args.b.display().to_string(),
        normalized_points: norm,
        columns: reports,
        rmse_2d: r2,
        cycles: cycles_used,
        phase_shift_percent: shift_percent,
    };
    let same_times = a.time.len() == b.time.len()
        && a.time.iter().zip(&b.time).all(|(x, y)| (x - y).abs() < 1e-6);
    Ok(Comparison { report, same_times })
}
