//! A states table (`exodyn dyn`'s input): a CSV with a header row naming the columns
//! (`time` [s], `q:<coordinate>`, `v:<dof>`, `a:<dof>`, `tau:<dof>`, SI units), matched by name.
//! Every cell of a used column must be a finite number; errors name the file, line and column.

use anyhow::{Context, bail};
use std::path::{Path, PathBuf};

/// A states table read from CSV: the header and the numeric rows (with their file line).
pub struct States {
    path: PathBuf,
    header: Vec<String>,
    rows: Vec<(u64, Vec<f64>)>,
}

impl States {
    /// Reads a CSV with a header row; every cell of a used column must be a finite number
    /// (checked in [`States::column`]); cells of other columns are kept as NaN if not numeric.
    pub fn read(path: &Path) -> anyhow::Result<States> {
        let mut rdr = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_path(path)
            .with_context(|| format!("{}: cannot open", path.display()))?;
        let header: Vec<String> = rdr
            .headers()
            .with_context(|| format!("{}: line 1: cannot read the header row", path.display()))?
            .iter()
            .map(str::to_string)
            .collect();
        if header.is_empty() || header.iter().all(String::is_empty) {
            bail!(
                "{}: line 1: empty header row (hint: the first line names the columns)",
                path.display()
            );
        }
        let mut rows = Vec::new();
        for rec in rdr.records() {
            let rec = rec.map_err(|e| {
                let line = e.position().map_or(0, |p| p.line());
                anyhow::anyhow!("{}: line {line}: malformed CSV row: {e}", path.display())
            })?;
            let line = rec.position().map_or(0, |p| p.line());
            rows.push((line, rec.iter().map(|c| c.parse::<f64>().unwrap_or(f64::NAN)).collect()));
        }
        if rows.is_empty() {
            bail!("{}: no data rows after the header", path.display());
        }
        Ok(States { path: path.to_path_buf(), header, rows })
    }

    /// Index of a column by name, or an error naming the file and the column.
    pub fn column(&self, name: &str) -> anyhow::Result<usize> {
        self.header.iter().position(|h| h == name).with_context(|| {
            format!("{}: line 1: missing column `{name}` (hint: columns are matched by name; see `exodyn dyn --help`)", self.path.display())
        })
    }

    /// Columns for a list of names with a prefix (e.g. `q:` + coordinate names).
    pub fn columns(&self, prefix: &str, names: &[String]) -> anyhow::Result<Vec<usize>> {
        names.iter().map(|n| self.column(&format!("{prefix}{n}"))).collect()
    }

    /// Fills `out` from the given columns of row `r`; a non-numeric or non-finite cell is an
    /// error naming file, line and column.
    pub fn fill(&self, r: usize, cols: &[usize], out: &mut [f64]) -> anyhow::Result<()> {
        let (line, row) = &self.rows[r];
        for (o, &c) in out.iter_mut().zip(cols) {
            let x = row.get(c).copied().unwrap_or(f64::NAN);
            if !x.is_finite() {
                let raw = if row.get(c).is_some() { "not a finite number" } else { "missing" };
                bail!(
                    "{}: line {line}: column `{}`: value is {raw}",
                    self.path.display(),
                    self.header[c]
                );
            }
            *o = x;
        }
        Ok(())
    }

    /// Number of data rows.
    pub fn n_rows(&self) -> usize {
        self.rows.len()
    }

    /// File line of data row `r`.
    pub fn line(&self, r: usize) -> u64 {
        self.rows[r].0
    }
}
