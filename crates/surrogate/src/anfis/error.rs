//! Errors of ANFIS structure identification, training, model files and export.

/// Why an ANFIS operation was rejected. Every variant names what was wrong (column, row,
/// rule, file) and says what to do.
#[derive(Debug, thiserror::Error)]
pub enum AnfisError {
    /// A value in the data is NaN or infinite.
    #[error("column '{column}', row {row}: value {value} is not finite; remove or fill that row")]
    NonFinite {
        /// Column name.
        column: String,
        /// Row number, 1-based, counting data rows (not the header).
        row: usize,
        /// The offending value.
        value: f64,
    },
    /// An input column has the same value in every row: no membership functions can be
    /// spread over it.
    #[error(
        "column '{column}' is constant ({value}) over all {rows} rows; drop it from the inputs"
    )]
    ConstantColumn {
        /// Column name.
        column: String,
        /// The constant value.
        value: f64,
        /// Number of rows.
        rows: usize,
    },
    /// Fewer samples than linear consequent parameters: least squares is underdetermined.
    #[error(
        "{samples} training samples but {parameters} consequent parameters ({rules} rules × \
         {per_rule}); use fewer membership functions (--mfs) or a larger cluster radius, or more data"
    )]
    TooFewSamples {
        /// Number of training samples.
        samples: usize,
        /// Number of consequent parameters.
        parameters: usize,
        /// Number of rules.
        rules: usize,
        /// Parameters per rule (inputs + 1).
        per_rule: usize,
    },
    /// The data do not have the shape the model or the call expects.
    #[error("data shape: {0}")]
    Shape(String),
    /// A setting is out of its valid range.
    #[error("invalid setting {name} = {value}: {hint}")]
    Setting {
        /// Setting name.
        name: &'static str,
        /// Value given.
        value: String,
        /// What is valid.
        hint: &'static str,
    },
    /// The model is inconsistent (e.g. a rule refers to a membership function that does not exist).
    #[error("invalid model: {0}")]
    InvalidModel(String),
    /// The least-squares problem could not be solved.
    #[error("least-squares estimation of the consequents failed: {0}")]
    LeastSquares(String),
    /// A model file could not be parsed or has an unsupported version.
    #[error("model file: {0}")]
    ModelFile(String),
}
