//! Converting motion files (`exodyn convert IN OUT`): between C3D, TRC, MOT, STO and CSV by
//! extension, optionally selecting markers, converting units, filling gaps (cubic spline) and
//! low-pass filtering (4th-order zero-lag Butterworth) on the way. Times in s, rates in Hz,
//! marker coordinates in the file's length unit unless converted.

use anyhow::{Context, Result, bail};
use exodyn_mocap::io::{Format, Motion, read_motion, write_table, write_trial_from};
use exodyn_mocap::{LengthUnit, Table, Trial};
use exodyn_report::Provenance;
use exodyn_signal::{ZeroLag, fill_gaps};
use std::path::{Path, PathBuf};

use crate::UsageError;

/// Options of a conversion (`exodyn convert --help`).
#[derive(Debug, Clone, Default)]
pub struct ConvertOptions {
    /// Input file (.c3d, .trc, .mot, .sto, .csv).
    pub input: PathBuf,
    /// Output file; its extension chooses the format (and the TRC/C3D writer uses its name).
    pub output: PathBuf,
    /// Low-pass cut-off [Hz] for markers and analogs (or every table column).
    pub filter_hz: Option<f64>,
    /// Fill gaps of at most N frames (rows) by cubic spline.
    pub fill_gaps: Option<usize>,
    /// Keep only these markers, in this order.
    pub markers: Option<Vec<String>>,
    /// Convert marker coordinates (and plate geometry) to this unit.
    pub units: Option<LengthUnit>,
    /// Write marker coordinates (and C3D plate corners) in OpenSim's ground, not the lab frame.
    pub frame: Option<crate::lab_frame::FrameRequest>,
    /// Rename markers first: a map file of `FROM TO` lines or `builtin:NAME`
    /// ([`exodyn_mocap::marker_map::MarkerMap::load`]).
    pub marker_map: Option<String>,
    /// Markers the output must have (after the map); missing ones are an error.
    pub require: Option<Vec<String>>,
    /// With `require`: write the output anyway, listing the missing markers in the summary.
    pub allow_partial: bool,
}

/// The result of [`convert`].
pub struct Converted {
    /// The output file's bytes.
    pub bytes: Vec<u8>,
    /// Its provenance (in the header of MOT/STO; a sidecar for CSV, TRC and C3D).
    pub prov: Provenance,
    /// What was done, one line each (read, kept, filled, filtered; notes of the readers).
    pub summary: Vec<String>,
    /// The output format.
    pub format: Format,
}

/// Filters every column of a row-major matrix over each of its runs of finite values
/// (gaps split a column into runs). Returns (columns × runs filtered, runs too short to filter).
fn filter_runs(data: &mut [f64], cols: usize, filter: &mut ZeroLag) -> Result<(usize, usize)> {
    if cols == 0 {
        return Ok((0, 0));
    }
    let rows = data.len() / cols;
    let mut col = vec![0.0; rows];
    let mut out = vec![0.0; rows];
    let (mut done, mut short) = (0, 0);
    for c in 0..cols {
        for (r, v) in col.iter_mut().enumerate() {
            *v = data[r * cols + c];
        }
        let mut r = 0;
        while r < rows {
            if !col[r].is_finite() {
                r += 1;
                continue;
            }
            let start = r;
            while r < rows && col[r].is_finite() {
                r += 1;
            }
            if r - start <= filter.padlen() {
                short += 1;
                continue;
            }
            filter.filter(&col[start..r], &mut out[start..r])?;
            for (k, v) in out[start..r].iter().enumerate() {
                data[(start + k) * cols + c] = *v;
            }
            done += 1;
        }
    }
    Ok((done, short))
}

/// Fills gaps column by column; returns (gaps filled, samples filled, gaps left, samples left).
/// `at(c, r)` names column `c` at row `r` in errors (file, marker or column, frame or time).
fn fill_columns(
    data: &mut [f64],
    cols: usize,
    max_gap: usize,
    at: &dyn Fn(usize, usize) -> String,
) -> Result<[usize; 4]> {
    if cols == 0 {
        return Ok([0; 4]);
    }
    let rows = data.len() / cols;
    let mut col = vec![0.0; rows];
    let mut s = [0usize; 4];
    for c in 0..cols {
        for (r, v) in col.iter_mut().enumerate() {
            *v = data[r * cols + c];
        }
        if let Some(r) = col.iter().position(|v| v.is_infinite()) {
            bail!(
                "{}: the value is {}; gap filling fills missing (empty) samples only: fix or empty that value",
                at(c, r),
                col[r]
            );
        }
        let rep = fill_gaps(&mut col, max_gap)?;
        s[0] += rep.filled.len();
        s[1] += rep.filled.iter().map(|g| g.len).sum::<usize>();
        s[2] += rep.unfilled.len();
        s[3] += rep.missing();
        for (r, v) in col.iter().enumerate() {
            data[r * cols + c] = *v;
        }
    }
    Ok(s)
}

/// Keeps the named markers, in the given order.
fn select_markers(trial: &mut Trial, names: &[String]) -> Result<()> {
    let m = &trial.markers;
    let mut idx = Vec::with_capacity(names.len());
    for n in names {
        match m.index_of(n) {
            Some(i) => idx.push(i),
            None => bail!(
                "marker {n:?} is not in the input (it has: {}); check --markers",
                m.labels.join(", ")
            ),
        }
    }
    let nm = m.n_markers();
    let mut xyz = Vec::with_capacity(m.n_frames * idx.len() * 3);
    let mut res = Vec::new();
    for f in 0..m.n_frames {
        for &i in &idx {
            xyz.extend_from_slice(&m.xyz[(f * nm + i) * 3..(f * nm + i) * 3 + 3]);
            if !m.residuals.is_empty() {
                res.push(m.residuals[f * nm + i]);
            }
        }
    }
    trial.markers.labels = names.to_vec();
    trial.markers.xyz = xyz;
    trial.markers.residuals = res;
    Ok(())
}

/// Sampling rate of a table from its time column. Times written with few decimals (OpenSim's
/// GRF example has 0.0017, 0.0033 … for 600 Hz) are accepted as long as every time lies within
/// half a step of the uniform grid `t₀ + i·dt`; anything else is an error.
fn table_rate(t: &Table, path: &Path) -> Result<f64> {
    if t.time.len() < 2 {
        bail!("{}: fewer than 2 rows, cannot filter", path.display());
    }
    let n = t.time.len();
    let dt = (t.time[n - 1] - t.time[0]) / (n - 1) as f64;
    let t0 = t.time[0];
    let bad = t.time.iter().enumerate().position(|(i, &ti)| {
        let off = (ti - (t0 + i as f64 * dt)).abs();
        off.is_nan() || off > 0.5 * dt
    });
    if dt.is_nan() || dt <= 0.0 || bad.is_some() {
        bail!(
            "{}: time steps are not uniform (row {} is off the grid of step {dt} s); --lowpass-hz needs uniformly sampled rows",
            path.display(),
            bad.map(|b| b + 1).unwrap_or(1)
        );
    }
    Ok(1.0 / dt)
}

/// What was read, once the C3D specifics are set aside.
enum Input {
    Trial(Box<Trial>, Option<exodyn_mocap::TrcMeta>),
    Table(Table),
}

/// Converts `args.input` to the format of `args.output` (by extension) with the requested
/// marker selection, unit conversion, gap filling and filtering; the bytes are returned, not
/// written. What the options refuse is a [`UsageError`].
pub fn convert(args: &ConvertOptions) -> Result<Converted> {
    Format::from_path(&args.input).map_err(|e| UsageError(e.to_string()))?;
    let out_fmt = Format::from_path(&args.output).map_err(|e| UsageError(e.to_string()))?;
    if let Some(f) = args.filter_hz
        && !(f.is_finite() && f > 0.0)
    {
        return Err(
            UsageError(format!("--lowpass-hz {f}: must be a positive frequency in Hz")).into()
        );
    }
    let motion = read_motion(&args.input)?;
    let mut prov = Provenance::for_this_run();
    prov.add_input(&args.input).with_context(|| format!("cannot read {}", args.input.display()))?;
    let mut summary = Vec::new();
    let mut extra: Vec<String> = Vec::new();
    // A C3D keeps its parameters for a C3D output; a TRC its header extras for a TRC output.
    let (input, source) = match motion {
        Motion::C3d(f) => {
            summary.extend(f.warnings.iter().map(|w| format!("note: {w}")));
            (Input::Trial(Box::new(f.trial.clone()), None), Some(*f))
        }
        Motion::Trial(t, meta) => (Input::Trial(t, meta), None),
        Motion::Table(t) => (Input::Table(t), None),
    };
    let bytes = match input {
        Input::Trial(trial, meta) => {
            let mut trial = *trial;
            if let Some(meta) = &meta {
                summary.extend(meta.warnings.iter().map(|w| format!("note: {w}")));
            }
            summary.push(format!(
                "read {}: {} frames x {} markers at {} Hz ({}){}",
                args.input.display(),
                trial.markers.n_frames,
                trial.markers.n_markers(),
                trial.rate_hz,
                exodyn_mocap::trc::unit_symbol(trial.point_units),
                trial
                    .analogs
                    .as_ref()
                    .map(|a| format!(", {} analog channels at {} Hz", a.labels.len(), a.rate_hz))
                    .unwrap_or_default()
            ));
            if let Some(spec) = &args.marker_map {
                let map =
                    exodyn_mocap::marker_map::MarkerMap::load(spec).map_err(anyhow::Error::msg)?;
                let done = map.apply(&mut trial).map_err(anyhow::Error::msg)?;
                summary.push(format!("marker map {spec}: {} markers renamed", done.len()));
                prov = prov.setting("marker_map", spec);
            }
            if let Some(req) = &args.require {
                let req: Vec<&str> = req.iter().map(String::as_str).collect();
                let missing = exodyn_mocap::marker_map::missing_markers(&trial, &req);
                if !missing.is_empty() && !args.allow_partial {
                    bail!(
                        "{}: required markers missing: {} (the trial has: {}; hint: --marker-map FILE or builtin:opensim to rename, or --allow-partial)",
                        args.input.display(),
                        missing.join(", "),
                        trial.markers.labels.join(", ")
                    );
                }
                if !missing.is_empty() {
                    summary.push(format!(
                        "warning: required markers missing (--allow-partial): {}",
                        missing.join(", ")
                    ));
                }
            }
            if let Some(names) = &args.markers {
                select_markers(&mut trial, names)?;
                summary.push(format!("kept {} markers: {}", names.len(), names.join(", ")));
                // markers were asked for: a table output holds them, not the analogs
                if !matches!(out_fmt, Format::Trc | Format::C3d) {
                    trial.analogs = None;
                }
            }
            if let Some(req) = &args.frame {
                let fr =
                    req.resolve(&trial).with_context(|| format!("{}", args.input.display()))?;
                fr.rotate_trial(&mut trial);
                summary.push(fr.describe());
                prov = prov.convention(&fr.describe());
            }
            if args.units.is_some() && out_fmt == Format::C3d && !trial.force_plates.is_empty() {
                bail!(
                    "--units with a C3D output that has force plates would leave the plate moments \
                     (analog channels in N·{}) inconsistent with POINT:UNITS; write the markers to \
                     .trc instead, or convert without --units",
                    trial.point_units.symbol()
                );
            }
            if let Some(to) = args.units {
                let k = trial.point_units.to_metres() / to.to_metres();
                if k != 1.0 {
                    trial.markers.xyz.iter_mut().for_each(|v| *v *= k);
                    for p in &mut trial.force_plates {
                        p.corners.iter_mut().flatten().for_each(|v| *v *= k);
                        p.origin.iter_mut().for_each(|v| *v *= k);
                    }
                }
                trial.point_units = to;
            }
            prov =
                prov.unit("marker coordinates", exodyn_mocap::trc::unit_symbol(trial.point_units));
            // STO/MOT analog tables carry `units.<label>` in their own header already.
            if let Some(a) =
                trial.analogs.as_ref().filter(|_| matches!(out_fmt, Format::Csv | Format::C3d))
            {
                for (l, u) in a.labels.iter().zip(&a.units) {
                    prov = prov.unit(l, u);
                }
            }
            let writes_analogs = out_fmt != Format::Trc && trial.analogs.is_some();
            // A MOT/STO/CSV output of a trial with analogs holds only the analogs.
            let writes_markers =
                matches!(out_fmt, Format::Trc | Format::C3d) || trial.analogs.is_none();
            if let Some(n) = args.fill_gaps.filter(|_| writes_markers) {
                let cols = 3 * trial.markers.n_markers();
                let (labels, first) = (&trial.markers.labels, trial.first_frame);
                let at = |c: usize, r: usize| {
                    let m = labels.get(c / 3).map_or("?", String::as_str);
                    let axis = ["X", "Y", "Z"][c % 3];
                    format!("{}: marker {m} {axis}, frame {}", args.input.display(), first + r)
                };
                let s = fill_columns(&mut trial.markers.xyz, cols, n, &at)?;
                let m = &trial.markers;
                let never: Vec<&str> = (0..m.n_markers())
                    .filter(|&k| (0..m.n_frames).all(|f| m.get(f, k)[0].is_nan()))
                    .map(|k| m.labels[k].as_str())
                    .collect();
                summary.push(format!(
                    "gap filling (cubic spline, at most {n} frames): filled {} marker gaps ({} frames); {} gaps ({} frames) left empty{}",
                    s[0] / 3,
                    s[1] / 3,
                    s[2] / 3,
                    s[3] / 3,
                    if never.is_empty() {
                        String::new()
                    } else {
                        format!(", of which {} markers never seen: {}", never.len(), never.join(", "))
                    }
                ));
                prov = prov.setting("gap_fill_max_frames", n);
            }
            if let Some(fc) = args.filter_hz {
                if writes_markers {
                    let mut f = ZeroLag::lowpass(4, fc, trial.rate_hz)?;
                    let (done, short) = {
                        let cols = 3 * trial.markers.n_markers();
                        filter_runs(&mut trial.markers.xyz, cols, &mut f)?
                    };
                    summary.push(format!(
                        "markers: {} ({done} runs filtered{})",
                        f.description,
                        if short > 0 {
                            format!(", {short} runs between gaps too short to filter, left raw")
                        } else {
                            String::new()
                        }
                    ));
                    prov = prov.setting("marker_lowpass", &f.description);
                }
                if writes_analogs && let Some(a) = trial.analogs.as_mut() {
                    let mut fa = ZeroLag::lowpass(4, fc, a.rate_hz)?;
                    let cols = a.labels.len();
                    filter_runs(&mut a.values, cols, &mut fa)?;
                    summary.push(format!("analogs: {}", fa.description));
                    prov = prov.setting("analog_lowpass", &fa.description);
                }
            }
            extra.extend(prov.sto_lines());
            let keep_source =
                args.markers.is_none() && args.units.is_none() && args.frame.is_none();
            write_trial_from(
                &args.output,
                &trial,
                meta.as_ref(),
                source.as_ref().filter(|_| keep_source),
                &extra,
            )
            .with_context(|| {
                format!("converting {} to {}", args.input.display(), args.output.display())
            })?
        }
        Input::Table(mut table) => {
            if args.markers.is_some() || args.units.is_some() {
                return Err(UsageError(format!(
                    "--markers and --units apply to marker files (.c3d, .trc); {} is a table",
                    args.input.display()
                ))
                .into());
            }
            if args.frame.is_some() {
                return Err(UsageError(format!(
                    "--frame applies to marker files (.c3d, .trc); {} is a table",
                    args.input.display()
                ))
                .into());
            }
            if out_fmt == Format::Trc {
                bail!(
                    "a table (.mot/.sto/.csv) cannot be written as TRC; choose .mot, .sto or .csv"
                );
            }
            summary.push(format!(
                "read {}: {} rows x {} columns{}",
                args.input.display(),
                table.n_rows(),
                table.n_columns(),
                if table.in_degrees { " (inDegrees=yes)" } else { "" }
            ));
            let cols = table.n_columns();
            if let Some(n) = args.fill_gaps {
                let (names, time) = (&table.columns, &table.time);
                let at = |c: usize, r: usize| {
                    let name = names.get(c).map_or("?", String::as_str);
                    let t = time.get(r).copied().unwrap_or(f64::NAN);
                    format!("{}: column {name}, row {} (time {t} s)", args.input.display(), r + 1)
                };
                let s = fill_columns(&mut table.data, cols, n, &at)?;
                summary.push(format!(
                    "gap filling (cubic spline, at most {n} rows): filled {} gaps ({} samples); {} gaps ({} samples) left empty",
                    s[0], s[1], s[2], s[3]
                ));
                prov = prov.setting("gap_fill_max_rows", n);
            }
            if let Some(fc) = args.filter_hz {
                let rate = table_rate(&table, &args.input)?;
                let mut f = ZeroLag::lowpass(4, fc, rate)?;
                filter_runs(&mut table.data, cols, &mut f)?;
                summary.push(format!(
                    "all columns: {} (rate {rate:.4} Hz from the time column)",
                    f.description
                ));
                prov = prov.setting("lowpass", &f.description);
            }
            extra.extend(prov.sto_lines());
            write_table(&args.output, &table, &extra)?
        }
    };
    Ok(Converted { bytes, prov, summary, format: out_fmt })
}
