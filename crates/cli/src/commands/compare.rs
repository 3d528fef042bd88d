//! `exodyn compare A B --columns ...`: RMSE, maximum absolute deviation and correlation per
//! column between two motion files, optionally after normalising each to one cycle of N points
//! (seed 003_64053849cb45ee17, §6.5: time-normalised to 0–100 % and resampled to 101 points,
//! Eqs. 15–16).

use crate::exit::UsageError;
use anyhow::{Context, Result, bail};
use exodyn_mocap::Table;
use exodyn_mocap::io::{Motion, markers_table, read_motion};
use exodyn_signal::{
    Interpolation, max_abs_deviation, normalize_cycle, pearson, resample, rmse, rmse_2d,
};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Arguments of `exodyn compare`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// First file (reference, e.g. measured): .c3d or .trc (markers), .mot, .sto or .csv.
    pub a: PathBuf,
    /// Second file (e.g. simulated), same formats.
    pub b: PathBuf,
    /// Columns to compare (comma-separated; marker files have <label>_x/_y/_z). Default: every
    /// column present in both files.
    #[arg(long, value_delimiter = ',', value_name = "A,B")]
    pub columns: Option<Vec<String>>,
    /// Treat each file as one cycle: time-normalise to 0–100 % and resample to N points
    /// (cubic spline) before comparing. Without it, files with the same sample times are
    /// compared sample by sample (skipping gaps), otherwise B is interpolated at A's times
    /// where they overlap.
    #[arg(long, value_name = "N", num_args = 0..=1, default_missing_value = "101")]
    pub normalize_cycles: Option<usize>,
    /// Also report the 2-D RMSE (seed 003, Eq. 16) of this pair of columns, e.g. `--rmse-2d X_M,Y_M`.
    #[arg(long, value_delimiter = ',', value_name = "X,Y")]
    pub rmse_2d: Option<Vec<String>>,
    /// Print the report as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Abscissa column of CSV files (default: `time`, else the first column, whatever its name,
    /// e.g. `crank_angle`).
    #[arg(long, value_name = "COLUMN")]
    pub x: Option<String>,
    /// Angle-convention mapping applied to file A (the measured one), NEW=EXPR with EXPR linear
    /// in one column (e.g. `knee_angle=180-knee_exp`), or the preset `seed003` (§6.5: knee
    /// 180 − knee_exp, hip hip_exp − 180). Repeatable.
    #[arg(long, value_name = "NEW=EXPR")]
    pub map: Vec<String>,
    /// Cut each file into cycles and compare the mean cycles, resampled to the
    /// --normalize-cycles points (101 unless given): `period:P` (abscissa units), `rise:COLUMN`
    /// (successive upward crossings of its mid-level) or `events:T1,T2,...`.
    #[arg(long, value_name = "HOW")]
    pub cycles: Option<String>,
    /// Cycle cutting for file B when it differs from A's (same forms as --cycles).
    #[arg(long, value_name = "HOW")]
    pub cycles_b: Option<String>,
    /// Align B's mean cycle to A's in phase by circular cross-correlation (needs --cycles).
    #[arg(long)]
    pub align: bool,
    /// Columns the phase alignment correlates (default: the compared columns).
    #[arg(long, value_delimiter = ',', value_name = "A,B")]
    pub align_on: Option<Vec<String>>,
}

/// Comparison of one column.
#[derive(Debug, Serialize)]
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

/// The whole report.
#[derive(Debug, Serialize)]
struct Report {
    a: String,
    b: String,
    normalized_points: Option<usize>,
    columns: Vec<ColumnReport>,
    rmse_2d: Option<Rmse2d>,
    /// Cycles averaged in A and B (with --cycles).
    cycles: Option<(usize, usize)>,
    /// Phase shift applied to B, % of the cycle (with --align): B(p + shift) is compared with A(p).
    phase_shift_percent: Option<f64>,
}

#[derive(Debug, Serialize)]
struct Rmse2d {
    x: String,
    y: String,
    rmse_2d: f64,
}

fn load(path: &Path, x: Option<&str>) -> Result<Table> {
    let is_csv = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv"));
    if is_csv {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let first = text.lines().next().unwrap_or("").split(',').next().unwrap_or("").trim();
        if x.is_some() || !first.eq_ignore_ascii_case("time") {
            return crate::commands::compare_chain::parse_csv_any(&text, path, x);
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

/// Runs `exodyn compare`.
pub fn run(args: Args) -> Result<()> {
    if args.normalize_cycles.is_some_and(|n| n < 2) {
        return Err(
            UsageError("--normalize-cycles needs at least 2 points (101 is usual)".into()).into()
        );
    }
    use crate::commands::compare_chain as chain;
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
    let args = Args { normalize_cycles: norm, ..args };
    let columns = match &args.columns {
        Some(c) => c.clone(),
        None => a.columns.iter().filter(|c| b.column_index(c).is_some()).cloned().collect(),
    };
    if columns.is_empty() {
        bail!("the files have no column in common; name them with --columns");
    }
    let mut reports = Vec::with_capacity(columns.len());
    for col in &columns {
        let (xa, xb) = aligned((&a, &args.a), (&b, &args.b), col, args.normalize_cycles)?;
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
            let (xa, xb) = aligned((&a, &args.a), (&b, &args.b), &pair[0], args.normalize_cycles)?;
            let (ya, yb) = aligned((&a, &args.a), (&b, &args.b), &pair[1], args.normalize_cycles)?;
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
        normalized_points: args.normalize_cycles,
        columns: reports,
        rmse_2d: r2,
        cycles: cycles_used,
        phase_shift_percent: shift_percent,
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    println!("A: {}\nB: {}", report.a, report.b);
    let same_times = a.time.len() == b.time.len()
        && a.time.iter().zip(&b.time).all(|(x, y)| (x - y).abs() < 1e-6);
    if let Some((ka, kb)) = report.cycles {
        println!("mean cycles: {ka} cycle(s) of A, {kb} of B, each resampled to 0-100 %");
    }
    if let Some(p) = report.phase_shift_percent {
        println!("B aligned to A in phase: shifted by {p:.2} % of the cycle (cross-correlation)");
    }
    match report.normalized_points {
        Some(n) => println!("each file normalised to one cycle, {n} points (0-100 %)"),
        None if same_times => println!("same sample times in both files"),
        None => println!("B interpolated at A's times (cubic spline) where they overlap"),
    }
    let w = report.columns.iter().map(|c| c.column.len()).max().unwrap_or(6).max(6);
    println!("{:<w$}  {:>5}  {:>12}  {:>12}  {:>8}", "column", "n", "RMSE", "max |dev|", "r");
    for c in &report.columns {
        let r = c.correlation.map(|r| format!("{r:.4}")).unwrap_or_else(|| "-".into());
        println!(
            "{:<w$}  {:>5}  {:>12.6}  {:>12.6}  {:>8}",
            c.column, c.n, c.rmse, c.max_abs_deviation, r
        );
    }
    if let Some(r) = &report.rmse_2d {
        println!("RMSE 2-D ({}, {}): {:.6}", r.x, r.y, r.rmse_2d);
    }
    println!("values in the files' units");
    Ok(())
}
