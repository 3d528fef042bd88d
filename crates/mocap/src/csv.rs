//! CSV time series: a header row with `time` first, then one row of numbers per sample.
//! Empty fields and `NaN` read as NaN; NaN is written as an empty field. Provenance goes into a
//! JSON sidecar written by the caller (CSV has no header block).

use crate::io::{FormatError, format_f64, parse_f64, read_text};
use crate::sto::Table;
use std::path::Path;

/// Reads a CSV file into a [`Table`] named after the file stem.
pub fn read_csv(path: &Path) -> Result<Table, FormatError> {
    let text = read_text(path)?;
    parse_csv(&text, path)
}

/// Parses CSV text; `path` names the source in errors. Fields may be quoted.
pub fn parse_csv(text: &str, path: &Path) -> Result<Table, FormatError> {
    let err =
        |line: usize, msg: String, hint: &'static str| FormatError::parse(path, line, msg, hint);
    let mut rdr =
        ::csv::ReaderBuilder::new().has_headers(false).flexible(true).from_reader(text.as_bytes());
    let mut records = rdr.records();
    let header = match records.next() {
        Some(Ok(h)) => h,
        Some(Err(e)) => {
            return Err(err(
                1,
                format!("unreadable header row: {e}"),
                "the first row must be the column labels",
            ));
        }
        None => {
            return Err(err(1, "empty file".into(), "a CSV needs a header row with `time` first"));
        }
    };
    let labels: Vec<String> = header.iter().map(|s| s.trim().to_string()).collect();
    if !labels.first().is_some_and(|t| t.eq_ignore_ascii_case("time")) {
        return Err(err(
            1,
            format!(
                "first column is {:?}, not `time`",
                labels.first().map(String::as_str).unwrap_or("")
            ),
            "the header row must start with `time`",
        ));
    }
    if let Some(i) = labels.iter().position(|l| l.is_empty()) {
        return Err(err(1, format!("label {} is empty", i + 1), "name every column"));
    }
    let name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let mut table = Table::new(name, labels[1..].to_vec(), false);
    let ncol = labels.len();
    let mut row = Vec::with_capacity(ncol);
    for rec in records {
        let rec = rec.map_err(|e| {
            let line = e.position().map(|p| p.line() as usize).unwrap_or(0);
            err(line, format!("unreadable row: {e}"), "check quoting and encoding")
        })?;
        let line = rec.position().map(|p| p.line() as usize).unwrap_or(0);
        if rec.iter().all(|f| f.trim().is_empty()) {
            continue;
        }
        if rec.len() != ncol {
            return Err(err(
                line,
                format!("{} fields, expected {ncol}", rec.len()),
                "every row needs one value per header column",
            ));
        }
        row.clear();
        for (i, f) in rec.iter().enumerate() {
            let f = f.trim();
            let v = if f.is_empty() && i > 0 { Some(f64::NAN) } else { parse_f64(f) };
            match v {
                Some(v) => row.push(v),
                None => {
                    return Err(err(
                        line,
                        format!("value {f:?} in column {} ({}) is not a number", i + 1, labels[i]),
                        "every field must be a number, NaN or empty (time must be a number)",
                    ));
                }
            }
        }
        table.push_row(row[0], &row[1..])?; // ok: row.len() == ncol >= 1
    }
    Ok(table)
}

/// Writes `table` as CSV: `time,<columns>` then one row per sample, NaN as an empty field.
/// Labels with a comma, quote or newline are quoted.
pub fn write_csv(table: &Table) -> Result<String, FormatError> {
    table.check()?;
    let quote = |s: &str| {
        if s.contains([',', '"', '\n', '\r']) {
            format!("\"{}\"", s.replace('"', "\"\""))
        } else {
            s.to_string()
        }
    };
    let n = table.columns.len();
    let mut out = String::with_capacity(16 * (n + 1) * (table.time.len() + 1));
    out.push_str("time");
    for c in &table.columns {
        out.push(',');
        out.push_str(&quote(c));
    }
    out.push('\n');
    for (r, &t) in table.time.iter().enumerate() {
        format_f64(t, &mut out);
        for &v in table.data.get(r * n..(r + 1) * n).unwrap_or(&[]) {
            out.push(',');
            if !v.is_nan() {
                format_f64(v, &mut out);
            }
        }
        out.push('\n');
    }
    Ok(out)
}
