//! Training and checking samples: named input columns and one output column, validated once.

use super::error::AnfisError;

/// Samples for training, checking or evaluating an ANFIS: `n_samples` rows of `n_inputs`
/// inputs (row-major) and one target each. Units are those of the columns.
#[derive(Debug, Clone, PartialEq)]
pub struct Dataset {
    input_names: Vec<String>,
    output_name: String,
    x: Vec<f64>,
    y: Vec<f64>,
}

impl Dataset {
    /// Builds a dataset from row-major inputs `x` (`y.len()` rows × `input_names.len()`
    /// columns) and targets `y`. Rejects non-finite values, naming column and row (1-based).
    pub fn new(
        input_names: Vec<String>,
        output_name: String,
        x: Vec<f64>,
        y: Vec<f64>,
    ) -> Result<Self, AnfisError> {
        let n = input_names.len();
        if n == 0 {
            return Err(AnfisError::Shape("no input columns; give at least one".into()));
        }
        if x.len() != n * y.len() {
            return Err(AnfisError::Shape(format!(
                "{} input values for {} rows × {} inputs",
                x.len(),
                y.len(),
                n
            )));
        }
        for (i, row) in x.chunks_exact(n).enumerate() {
            for (j, v) in row.iter().enumerate() {
                if !v.is_finite() {
                    return Err(AnfisError::NonFinite {
                        column: input_names.get(j).cloned().unwrap_or_default(),
                        row: i + 1,
                        value: *v,
                    });
                }
            }
        }
        if let Some((i, v)) = y.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(AnfisError::NonFinite { column: output_name, row: i + 1, value: *v });
        }
        Ok(Dataset { input_names, output_name, x, y })
    }

    /// Builds a dataset from columns: `inputs[j]` is the column of input j.
    pub fn from_columns(
        input_names: Vec<String>,
        inputs: &[Vec<f64>],
        output_name: String,
        y: Vec<f64>,
    ) -> Result<Self, AnfisError> {
        if inputs.len() != input_names.len() {
            return Err(AnfisError::Shape(format!(
                "{} names for {} input columns",
                input_names.len(),
                inputs.len()
            )));
        }
        if let Some((j, c)) = inputs.iter().enumerate().find(|(_, c)| c.len() != y.len()) {
            return Err(AnfisError::Shape(format!(
                "input column '{}' has {} rows, output has {}",
                input_names.get(j).map(String::as_str).unwrap_or(""),
                c.len(),
                y.len()
            )));
        }
        let mut x = Vec::with_capacity(inputs.len() * y.len());
        for i in 0..y.len() {
            for c in inputs {
                x.push(c.get(i).copied().unwrap_or(f64::NAN));
            }
        }
        Dataset::new(input_names, output_name, x, y)
    }

    /// Number of rows.
    pub fn n_samples(&self) -> usize {
        self.y.len()
    }
    /// Number of input columns.
    pub fn n_inputs(&self) -> usize {
        self.input_names.len()
    }
    /// Input column names.
    pub fn input_names(&self) -> &[String] {
        &self.input_names
    }
    /// Output column name.
    pub fn output_name(&self) -> &str {
        &self.output_name
    }
    /// Row-major inputs.
    pub fn x(&self) -> &[f64] {
        &self.x
    }
    /// Targets.
    pub fn y(&self) -> &[f64] {
        &self.y
    }
    /// Iterator over (input row, target).
    pub fn rows(&self) -> impl Iterator<Item = (&[f64], f64)> {
        self.x.chunks_exact(self.n_inputs()).zip(self.y.iter().copied())
    }

    /// (min, max) of input column `j`; `None` when `j` is out of range or there are no rows.
    pub fn column_range(&self, j: usize) -> Option<(f64, f64)> {
        if j >= self.n_inputs() || self.y.is_empty() {
            return None;
        }
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for row in self.x.chunks_exact(self.n_inputs()) {
            let v = row.get(j).copied().unwrap_or(f64::NAN);
            lo = lo.min(v);
            hi = hi.max(v);
        }
        Some((lo, hi))
    }

    /// Errors when an input column is constant (no spread to place membership functions on).
    pub fn check_no_constant_column(&self) -> Result<(), AnfisError> {
        for j in 0..self.n_inputs() {
            if let Some((lo, hi)) = self.column_range(j)
                && hi - lo <= f64::EPSILON * lo.abs().max(hi.abs()).max(f64::MIN_POSITIVE)
            {
                return Err(AnfisError::ConstantColumn {
                    column: self.input_names.get(j).cloned().unwrap_or_default(),
                    value: lo,
                    rows: self.n_samples(),
                });
            }
        }
        Ok(())
    }

    /// The rows whose index satisfies `keep`, as a new dataset (e.g. an interleaved split).
    pub fn select(&self, mut keep: impl FnMut(usize) -> bool) -> Dataset {
        let n = self.n_inputs();
        let mut x = Vec::new();
        let mut y = Vec::new();
        for (i, (row, t)) in self.rows().enumerate() {
            if keep(i) {
                x.extend_from_slice(row);
                y.push(t);
            }
        }
        debug_assert_eq!(x.len(), n * y.len());
        Dataset {
            input_names: self.input_names.clone(),
            output_name: self.output_name.clone(),
            x,
            y,
        }
    }
}
