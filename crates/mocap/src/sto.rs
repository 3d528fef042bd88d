//! OpenSim MOT and STO files: a header, `endheader`, a tab-separated label row starting with
//! `time`, then one row of numbers per time step.
//!
//! Two header styles are read (docs/file-formats.md):
//! - OpenSim 4: a name line, then `version=1`, `nRows=N`, `nColumns=M` (including time),
//!   `inDegrees=yes|no`, other `key=value` lines and free text, then `endheader`;
//! - legacy MOT (SIMM era): `name NAME`, `datacolumns M`, `datarows N`, `range t0 t1`,
//!   `endheader`.
//!
//! Both are written in the OpenSim 4 style, which OpenSim 3 and 4 read. Angles stay as the file
//! has them; [`Table::to_radians`] converts the rotational columns the caller names.

use crate::io::{FormatError, format_f64, parse_f64, read_text};
use std::path::Path;

/// A table of time series as in an OpenSim MOT/STO file (also read from CSV).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    /// Name of the table (first header line), e.g. "Coordinates".
    pub name: String,
    /// Column labels, without `time`.
    pub columns: Vec<String>,
    /// Time of each row, s.
    pub time: Vec<f64>,
    /// Values, row-major: `data[row * columns.len() + column]`; NaN for a missing value.
    pub data: Vec<f64>,
    /// Header `key=value` pairs other than `version`, `nRows`, `nColumns`, `inDegrees`, in file
    /// order (written back in this order).
    pub header: Vec<(String, String)>,
    /// Free-text header lines (neither the name nor `key=value`), in file order; blank lines
    /// are dropped.
    pub comments: Vec<String>,
    /// True when rotational columns are in degrees (`inDegrees=yes`).
    pub in_degrees: bool,
}

impl Table {
    /// An empty table with the given name and column labels (without `time`).
    pub fn new(name: impl Into<String>, columns: Vec<String>, in_degrees: bool) -> Table {
        Table { name: name.into(), columns, in_degrees, ..Default::default() }
    }

    /// Number of rows (time steps).
    pub fn n_rows(&self) -> usize {
        self.time.len()
    }

    /// Number of data columns (without `time`).
    pub fn n_columns(&self) -> usize {
        self.columns.len()
    }

    /// Appends one row. Errors when `values.len()` is not the number of columns.
    pub fn push_row(&mut self, time: f64, values: &[f64]) -> Result<(), FormatError> {
        if values.len() != self.columns.len() {
            return Err(FormatError::Invalid {
                what: format!("table {:?}", self.name),
                message: format!(
                    "row at t = {time} has {} values for {} columns",
                    values.len(),
                    self.columns.len()
                ),
            });
        }
        self.time.push(time);
        self.data.extend_from_slice(values);
        Ok(())
    }

    /// Index of the column labelled `label`, if present.
    pub fn column_index(&self, label: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == label)
    }

    /// Value at `row`, `column`; `None` outside the table.
    pub fn get(&self, row: usize, column: usize) -> Option<f64> {
        if column >= self.columns.len() {
            return None;
        }
        self.data.get(row * self.columns.len() + column).copied()
    }

    /// The values of one column, in row order (copied out of the row-major storage).
    pub fn column(&self, column: usize) -> Option<Vec<f64>> {
        let n = self.columns.len();
        if column >= n {
            return None;
        }
        Some(self.data.iter().skip(column).step_by(n).copied().collect())
    }

    /// The values of the column labelled `label`.
    pub fn column_by_name(&self, label: &str) -> Option<Vec<f64>> {
        self.column_index(label).and_then(|c| self.column(c))
    }

    /// The value of header key `key`, if present.
    pub fn header_value(&self, key: &str) -> Option<&str> {
        self.header.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }

    /// Converts the named rotational columns from degrees to radians and marks the table
    /// `inDegrees=no`. Does nothing when the table is not in degrees. Errors when a name is not
    /// a column (nothing is converted then). OpenSim's files do not mark which columns are
    /// rotational; the caller (who knows the model's coordinates) must say.
    pub fn to_radians(&mut self, rotational: &[&str]) -> Result<(), FormatError> {
        if !self.in_degrees {
            return Ok(());
        }
        let mut idx = Vec::with_capacity(rotational.len());
        for name in rotational {
            match self.column_index(name) {
                Some(i) => idx.push(i),
                None => {
                    return Err(FormatError::Invalid {
                        what: format!("table {:?}", self.name),
                        message: format!("no column {name:?} to convert to radians"),
                    });
                }
            }
        }
        let n = self.columns.len();
        for row in self.data.chunks_exact_mut(n.max(1)) {
            for &i in &idx {
                if let Some(v) = row.get_mut(i) {
                    *v = v.to_radians();
                }
            }
        }
        self.in_degrees = false;
        Ok(())
    }

    /// Checks that `data` holds `time.len() × columns.len()` values.
    pub fn check(&self) -> Result<(), FormatError> {
        if self.data.len() != self.time.len() * self.columns.len() {
            return Err(FormatError::Invalid {
                what: format!("table {:?}", self.name),
                message: format!(
                    "{} values for {} rows × {} columns",
                    self.data.len(),
                    self.time.len(),
                    self.columns.len()
                ),
            });
        }
        Ok(())
    }
}

/// Writes `table` as OpenSim 4 MOT/STO text: name, `version=1`, `nRows`, `nColumns` (with time),
/// `inDegrees`, the table's header pairs and comments, then `extra_header_lines` verbatim (e.g.
/// `exodyn_report::Provenance::sto_lines`), `endheader`, the label row and the data,
/// tab-separated. Values are written in their shortest exact form (they read back bit for bit);
/// NaN as `NaN`. Errors when the table is inconsistent ([`Table::check`]) or a label or header
/// line contains a tab or newline.
pub fn write_sto(table: &Table, extra_header_lines: &[String]) -> Result<String, FormatError> {
    table.check()?;
    let bad = |s: &str| s.contains(['\n', '\r']);
    let invalid =
        |message: String| FormatError::Invalid { what: format!("table {:?}", table.name), message };
    if let Some(c) = table.columns.iter().find(|c| bad(c) || c.contains('\t') || c.is_empty()) {
        return Err(invalid(format!("column label {c:?} is empty or has a tab or newline")));
    }
    let header_texts = table
        .header
        .iter()
        .flat_map(|(k, v)| [k, v])
        .chain(&table.comments)
        .chain(extra_header_lines)
        .chain(std::iter::once(&table.name));
    for s in header_texts {
        if bad(s) {
            return Err(invalid(format!("header text {s:?} has a newline")));
        }
    }
    let n = table.columns.len();
    let mut out = String::with_capacity(64 + 16 * (n + 1) * (table.time.len() + 1));
    let name = if table.name.is_empty() { "exodyn" } else { table.name.as_str() };
    out.push_str(name);
    out.push('\n');
    out.push_str("version=1\n");
    out.push_str(&format!("nRows={}\n", table.time.len()));
    out.push_str(&format!("nColumns={}\n", n + 1));
    out.push_str(if table.in_degrees { "inDegrees=yes\n" } else { "inDegrees=no\n" });
    for (k, v) in &table.header {
        out.push_str(&format!("{k}={v}\n"));
    }
    for line in table.comments.iter().chain(extra_header_lines) {
        out.push_str(line);
        out.push('\n');
    }
    out.push_str("endheader\ntime");
    for c in &table.columns {
        out.push('\t');
        out.push_str(c);
    }
    out.push('\n');
    for (r, &t) in table.time.iter().enumerate() {
        format_f64(t, &mut out);
        for &v in table.data.get(r * n..(r + 1) * n).unwrap_or(&[]) {
            out.push('\t');
            format_f64(v, &mut out);
        }
        out.push('\n');
    }
    Ok(out)
}

/// Reads a MOT or STO file (either header style).
pub fn read_sto(path: &Path) -> Result<Table, FormatError> {
    let text = read_text(path)?;
    parse_sto(&text, path)
}

/// Splits a data or label line into fields: by tabs when the line has any, else by runs of
/// white space (some tools write space-separated STO).
fn fields(line: &str) -> Vec<&str> {
    if line.contains('\t') {
        line.split('\t').map(str::trim).collect()
    } else {
        line.split_whitespace().collect()
    }
}

/// Calls `f` on each field of a data row as [`fields`] splits it, without collecting: one
/// byte scan over the row instead of a `char` search per field (`split('\t')`), the most of
/// reading a large GRF file.
fn for_each_field<'a, E>(
    line: &'a str,
    mut f: impl FnMut(&'a str) -> Result<(), E>,
) -> Result<(), E> {
    let b = line.as_bytes();
    if !b.contains(&b'\t') {
        return line.split_whitespace().try_for_each(f);
    }
    let mut start = 0;
    for (i, &c) in b.iter().enumerate() {
        if c == b'\t' {
            // a tab is ASCII, so both ends are character boundaries
            f(line.get(start..i).unwrap_or_default().trim())?;
            start = i + 1;
        }
    }
    f(line.get(start..).unwrap_or_default().trim())
}

/// Powers of ten exactly representable as `f64`.
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// A plain decimal (`-12.345`, no exponent) read by Clinger's fast path: when the digits form
/// an integer `m ≤ 2^53` and there are at most 22 fraction digits, `m / 10^k` is one correctly
/// rounded IEEE division of two exact values, so the result equals `str::parse::<f64>`'s.
/// `None` for anything else (the caller falls back to the general parser).
fn fast_decimal(f: &[u8]) -> Option<f64> {
    let (negative, digits) = match f {
        [b'-', rest @ ..] => (true, rest),
        [b'+', rest @ ..] => (false, rest),
        _ => (false, f),
    };
    let (mut mantissa, mut significant, mut fraction) = (0u64, 0u32, 0usize);
    let (mut dot, mut any) = (false, false);
    for &c in digits {
        match c {
            b'0'..=b'9' => {
                if significant >= 19 {
                    return None;
                }
                mantissa = mantissa * 10 + u64::from(c - b'0');
                significant += u32::from(mantissa != 0);
                fraction += usize::from(dot);
                any = true;
            }
            b'.' if !dot => dot = true,
            _ => return None,
        }
    }
    if !any || mantissa > 1 << 53 {
        return None;
    }
    let v = mantissa as f64 / *POW10.get(fraction)?;
    Some(if negative { -v } else { v })
}

/// Parses MOT/STO text; `path` names the source in errors.
pub fn parse_sto(text: &str, path: &Path) -> Result<Table, FormatError> {
    let err =
        |line: usize, msg: String, hint: &'static str| FormatError::parse(path, line, msg, hint);
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l));
    let mut table = Table::default();
    let mut n_rows: Option<usize> = None;
    let mut n_columns: Option<usize> = None;
    let mut saw_end = false;
    let mut first = true;
    // Header: everything up to `endheader`.
    for (ln, raw) in lines.by_ref() {
        let line = raw.trim();
        if line.eq_ignore_ascii_case("endheader") {
            saw_end = true;
            break;
        }
        let parse_count = |v: &str, key: &str| {
            v.trim().parse::<usize>().map_err(|_| {
                err(ln, format!("{key} = {v:?} is not a count"), "fix or delete the header line")
            })
        };
        if let Some((k, v)) = line.split_once('=') {
            let (k, v) = (k.trim(), v.trim());
            match k {
                "version" => {}
                "nRows" => n_rows = Some(parse_count(v, k)?),
                "nColumns" => n_columns = Some(parse_count(v, k)?),
                "inDegrees" => {
                    table.in_degrees = match v.to_ascii_lowercase().as_str() {
                        "yes" | "true" | "1" => true,
                        "no" | "false" | "0" => false,
                        _ => {
                            return Err(err(
                                ln,
                                format!("inDegrees={v:?}"),
                                "inDegrees must be yes or no",
                            ));
                        }
                    }
                }
                _ => table.header.push((k.to_string(), v.to_string())),
            }
        } else {
            let mut words = line.split_whitespace();
            let key = words.next().unwrap_or("");
            let rest = line.get(key.len()..).unwrap_or("").trim();
            match key {
                "name" if first => table.name = rest.to_string(),
                "datacolumns" => n_columns = Some(parse_count(rest, key)?),
                "datarows" => n_rows = Some(parse_count(rest, key)?),
                "range" => {}
                "" => {}
                _ if first => table.name = line.to_string(),
                _ => table.comments.push(line.to_string()),
            }
        }
        first = false;
    }
    if !saw_end {
        return Err(err(
            text.lines().count(),
            "no `endheader` line".into(),
            "an OpenSim MOT/STO header ends with a line `endheader`; is this a MOT/STO file?",
        ));
    }
    // Label row: the first non-blank line after the header.
    let (label_ln, labels) = loop {
        match lines.next() {
            Some((_, l)) if l.trim().is_empty() => continue,
            Some((ln, l)) => break (ln, fields(l.trim_end())),
            None => {
                return Err(err(
                    text.lines().count(),
                    "no column labels after `endheader`".into(),
                    "the line after `endheader` must be the labels, `time` first",
                ));
            }
        }
    };
    match labels.first() {
        Some(t) if t.eq_ignore_ascii_case("time") => {}
        other => {
            return Err(err(
                label_ln,
                format!("first column is {:?}, not `time`", other.copied().unwrap_or("")),
                "the label row must start with `time`",
            ));
        }
    }
    if let Some(e) = labels.iter().position(|l| l.is_empty()) {
        return Err(err(label_ln, format!("label {} is empty", e + 1), "name every column"));
    }
    table.columns = labels.iter().skip(1).map(|s| s.to_string()).collect();
    if let Some(nc) = n_columns
        && nc != labels.len()
    {
        return Err(err(
            label_ln,
            format!("header says {nc} columns, the label row has {}", labels.len()),
            "fix nColumns/datacolumns (it counts the time column)",
        ));
    }
    let ncol = labels.len();
    // one reservation for all rows; the header's count is bounded by what the text can hold
    // (a row is at least two bytes per column)
    let rows_hint = n_rows.unwrap_or(0).min(text.len() / (2 * ncol) + 1);
    table.time.reserve(rows_hint);
    table.data.reserve(rows_hint * (ncol - 1));
    for (ln, raw) in lines {
        let line = raw.trim_end();
        if line.trim().is_empty() {
            continue;
        }
        // fields without collecting them: no allocation per row
        let mut n = 0;
        for_each_field(line, |f| {
            let Some(v) = fast_decimal(f.as_bytes()).or_else(|| parse_f64(f)) else {
                let what = labels.get(n).copied().unwrap_or("(extra column)");
                return Err(err(
                    ln,
                    format!("value {f:?} in column {} ({what}) is not a number", n + 1),
                    "every data field must be a number (NaN allowed)",
                ));
            };
            if n == 0 {
                table.time.push(v);
            } else {
                table.data.push(v);
            }
            n += 1;
            Ok(())
        })?;
        if n != ncol {
            return Err(err(
                ln,
                format!("{n} values, expected {ncol}"),
                "the file may be truncated or have a damaged line",
            ));
        }
    }
    if let Some(nr) = n_rows
        && nr != table.time.len()
    {
        return Err(err(
            text.lines().count(),
            format!("header says {nr} rows, the file has {}", table.time.len()),
            "the file may be truncated; fix nRows/datarows if the data are complete",
        ));
    }
    Ok(table)
}

#[cfg(test)]
#[path = "tests/sto_unit.rs"]
mod tests;
