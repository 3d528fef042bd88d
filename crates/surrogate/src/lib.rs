//! Surrogate models fitted to tables of samples: ANFIS (first-order Takagi–Sugeno, Jang 1993),
//! polynomial response surfaces, Kriging, and designs of experiments to sample them.
//!
//! Every model kind implements [`Surrogate`], so the optimiser and the CLI treat them alike.

/// A model that predicts one output from a fixed number of inputs, fitted from samples.
///
/// Inputs and outputs are in the units of the data it was fitted on; a model records its
/// input names so callers can bind columns by name once.
pub trait Surrogate {
    /// Number of inputs the model expects, in the order of [`Surrogate::input_names`].
    fn n_inputs(&self) -> usize;
    /// Names of the inputs, in order.
    fn input_names(&self) -> &[String];
    /// Name of the predicted output.
    fn output_name(&self) -> &str;
    /// Prediction at one point `x` (length [`Surrogate::n_inputs`]). Must not allocate.
    fn predict(&self, x: &[f64]) -> f64;
}

pub mod doe;
