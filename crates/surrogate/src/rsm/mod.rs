//! Polynomial response surfaces fitted by least squares (Householder QR), with the statistics
//! an engineer checks (R², adjusted R², predicted R² from PRESS, RMSE, coefficient standard
//! errors and t values, ANOVA, leave-one-out residuals) and prediction intervals; and the JSON
//! model file that holds fitted surrogates of any kind. docs/theory/rsm-nsga2.md §2.

pub mod distributions;
pub mod error;
pub mod fit;
pub mod model_file;
pub mod terms;

pub use error::RsmError;
pub use fit::{Anova, AnovaRow, FitStatistics, ResponseSurface, fit_response_surface};
pub use model_file::{ModelFile, SurrogateModel};
pub use terms::{ModelKind, Term, build_terms, parse_terms};
