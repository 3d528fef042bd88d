//! ANFIS: first-order Takagi–Sugeno fuzzy models trained by Jang's hybrid rule
//! (Jang 1993; seed 000 §4, Eqs. 9–14; theory in docs/theory/anfis.md).
//!
//! One algorithm per file:
//! - [`membership`]: bell and Gaussian membership functions and their derivatives;
//! - [`grid`], [`subclust`], [`fcm`]: structure identification (grid partition, subtractive
//!   clustering as MATLAB genfis2, fuzzy c-means);
//! - [`forward`]: the five layers, allocation-free prediction;
//! - [`lse`]: least-squares consequents (QR, normal equations, recursive);
//! - [`backward`]: premise gradients; [`step`]: Jang's step-size rule;
//! - [`mod@train`]: the hybrid training loop with checking data;
//! - [`prune`]: merging similar membership functions (Jaccard) and retraining;
//! - [`mod@file`]: the versioned JSON model file; [`export`]: Rust and C source;
//! - [`describe`]: rule tables with linguistic labels.
//!
//! ```
//! use exodyn_surrogate::anfis::{Dataset, GridOptions, TrainOptions, grid_partition, train};
//! // y = 2x₁ − x₂ + 1 on a 6 × 6 grid
//! let (mut x, mut y) = (vec![], vec![]);
//! for i in 0..6 { for j in 0..6 {
//!     let (a, b) = (i as f64 / 5.0, j as f64 / 5.0);
//!     x.extend([a, b]); y.push(2.0 * a - b + 1.0);
//! } }
//! let data = Dataset::new(vec!["x1".into(), "x2".into()], "y".into(), x, y)?;
//! let mut model = grid_partition(&data, &[2], &GridOptions::default())?;
//! let report = train(&mut model, &data, None, &TrainOptions { epochs: 5, ..Default::default() })?;
//! assert!(report.best_train_rmse < 1e-9);
//! # Ok::<(), exodyn_surrogate::anfis::AnfisError>(())
//! ```

pub mod backward;
pub mod data;
pub mod describe;
pub mod error;
pub mod export;
pub mod fcm;
pub mod file;
pub mod forward;
pub mod grid;
pub mod lse;
pub mod membership;
pub mod model;
pub mod prune;
pub mod step;
pub mod subclust;
pub mod train;

pub use data::Dataset;
pub use error::AnfisError;
pub use grid::{GridOptions, grid_partition};
pub use lse::LseMethod;
pub use membership::{MembershipFunction, MfKind};
pub use model::{Anfis, InputVariable, Rule};
pub use train::{TrainOptions, TrainReport, train};
