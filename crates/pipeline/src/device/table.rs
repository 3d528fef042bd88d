//! A table read for a device analysis (CSV with `time` first, or an OpenSim STO/MOT), with
//! the file's data lines for error messages and the unit of its angles.

use anyhow::{Context, bail};
use exodyn_mocap::Table;
use exodyn_report::Provenance;
use std::path::{Path, PathBuf};

use crate::UsageError;

/// A table read for a device analysis, with the file's data lines for error messages.
#[derive(Clone)]
pub struct Input {
    /// The file read.
    pub path: PathBuf,
    /// Its table (time [s], columns as stored).
    pub table: Table,
    /// 1-based file line of each data row (CSV); empty for STO/MOT.
    pub lines: Vec<usize>,
    /// A CSV (no unit header) rather than an STO/MOT.
    pub is_csv: bool,
}

impl Input {
    /// Reads a CSV (`time` first) or an OpenSim STO/MOT.
    pub fn read(path: &Path) -> anyhow::Result<Input> {
        let table = exodyn_mocap::read_table(path)?;
        let is_csv = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv"));
        let lines = if is_csv {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("{}: cannot read", path.display()))?;
            // the CSV reader skips blank lines; data row r is the r-th non-blank line after the header
            text.lines()
                .enumerate()
                .skip(1)
                .filter(|(_, l)| !l.split(',').all(|f| f.trim().is_empty()))
                .map(|(i, _)| i + 1)
                .collect()
        } else {
            Vec::new()
        };
        Ok(Input { path: path.to_path_buf(), table, lines, is_csv })
    }

    /// From an analysis folder's table.
    pub fn from_table(path: &Path, table: Table) -> Input {
        Input { path: path.to_path_buf(), table, lines: Vec::new(), is_csv: false }
    }

    /// Factor taking this file's angles to rad: an STO/MOT header's `inDegrees` decides (a
    /// `--degrees` that contradicts `inDegrees=no` is a usage error); a CSV is in rad unless
    /// `degrees`.
    pub fn angle_scale(&self, degrees: bool) -> anyhow::Result<f64> {
        let deg = std::f64::consts::PI / 180.0;
        if self.is_csv {
            return Ok(if degrees { deg } else { 1.0 });
        }
        if degrees && !self.table.in_degrees {
            return Err(UsageError(format!(
                "--degrees: {} says inDegrees=no in its header; the header gives an STO/MOT file's unit (hint: drop --degrees)",
                self.path.display()
            ))
            .into());
        }
        Ok(if self.table.in_degrees { deg } else { 1.0 })
    }

    /// A column as stored (NaN where unknown); an error names the file and the columns present.
    pub fn raw(&self, name: &str) -> anyhow::Result<Vec<f64>> {
        let Some(c) = self.table.column_index(name) else {
            bail!(
                "{}: line 1: missing column `{name}` (hint: columns are matched by name; present: {})",
                self.path.display(),
                self.table.columns.join(", ")
            );
        };
        Ok(self.table.column(c).unwrap_or_default())
    }

    /// Where data row `r` is, for messages: the CSV line, or the row and its time.
    pub fn at(&self, r: usize) -> String {
        match self.lines.get(r) {
            Some(l) => format!("line {l}"),
            None => format!(
                "data row {} (time {} s)",
                r + 1,
                self.table.time.get(r).copied().unwrap_or(f64::NAN)
            ),
        }
    }

    /// A column as a finite series; an error names file, line (or row and time) and column.
    pub fn column(&self, name: &str) -> anyhow::Result<Vec<f64>> {
        let Some(c) = self.table.column_index(name) else {
            bail!(
                "{}: line 1: missing column `{name}` (hint: columns are matched by name; present: {})",
                self.path.display(),
                self.table.columns.join(", ")
            );
        };
        let x = self.table.column(c).unwrap_or_default();
        if let Some(r) = x.iter().position(|v| !v.is_finite()) {
            let at = match self.lines.get(r) {
                Some(l) => format!("line {l}"),
                None => format!("data row {} (time {} s)", r + 1, self.table.time[r]),
            };
            bail!(
                "{}: {at}: column `{name}`: value is missing or not finite (hint: fill gaps first, e.g. `exodyn convert --fill-gaps`)",
                self.path.display()
            );
        }
        Ok(x)
    }

    /// The time column [s]: at least 3 rows, strictly increasing.
    pub fn time(&self) -> anyhow::Result<Vec<f64>> {
        let t = self.table.time.clone();
        if t.len() < 3 {
            bail!("{}: {} data rows; at least 3 are needed", self.path.display(), t.len());
        }
        if let Some(i) =
            t.windows(2).position(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
        {
            let at = self
                .lines
                .get(i + 1)
                .map_or(format!("data row {}", i + 2), |l| format!("line {l}"));
            bail!(
                "{}: {at}: column `time`: not strictly increasing (hint: sort rows, drop duplicates)",
                self.path.display()
            );
        }
        Ok(t)
    }

    /// Checks another table has the same times (for --angles).
    pub fn same_times(&self, other: &Input) -> anyhow::Result<()> {
        let (a, b) = (&self.table.time, &other.table.time);
        if a.len() != b.len()
            || a.iter().zip(b).any(|(x, y)| (x - y).abs() > 1e-9 * (1.0 + x.abs()))
        {
            bail!(
                "{} and {}: the rows do not have the same times (hint: both files must sample the same instants)",
                self.path.display(),
                other.path.display()
            );
        }
        Ok(())
    }
}

/// The provenance of this run with `inputs` added (their digests).
pub fn provenance(inputs: &[&Path]) -> anyhow::Result<Provenance> {
    let mut p = Provenance::for_this_run();
    for i in inputs {
        p.add_input(i).with_context(|| format!("{}: cannot read", i.display()))?;
    }
    Ok(p)
}
