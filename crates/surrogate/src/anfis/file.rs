//! The ANFIS model file: versioned JSON (`"format": "exodyn-anfis", "version": 1`).
//!
//! Layout: `{ format, version, model: { inputs: [{name, range, mfs: [{kind, …}]}], output,
//! rules: [{antecedent, consequent}] }, training }`. Floats round-trip exactly.

use super::error::AnfisError;
use super::model::Anfis;
use serde::{Deserialize, Serialize};

/// Value of the `format` field.
pub const FORMAT: &str = "exodyn-anfis";
/// The version this build writes and reads.
pub const VERSION: u32 = 1;

/// What training produced the model, kept in the file for `show` and provenance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct TrainingInfo {
    /// Structure identification, e.g. "grid 3 MFs (bell)" or "subtractive clustering r=0.5".
    pub structure: String,
    /// Epochs run.
    pub epochs: usize,
    /// Training samples.
    pub n_train: usize,
    /// Checking samples (0 without checking data).
    pub n_check: usize,
    /// Training RMSE of the stored model, output unit.
    pub train_rmse: f64,
    /// Checking RMSE of the stored model (null without checking data).
    pub check_rmse: Option<f64>,
    /// Seed of randomised steps.
    pub seed: u64,
    /// Pruning log lines (empty without pruning).
    pub pruning: Vec<String>,
}

/// A model file: the model and how it was trained.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelFile {
    /// Always [`FORMAT`].
    pub format: String,
    /// File version, [`VERSION`].
    pub version: u32,
    /// The model.
    pub model: Anfis,
    /// Training information, when known.
    #[serde(default)]
    pub training: Option<TrainingInfo>,
}

impl ModelFile {
    /// Wraps a model for writing.
    pub fn new(model: Anfis, training: Option<TrainingInfo>) -> Self {
        ModelFile { format: FORMAT.into(), version: VERSION, model, training }
    }

    /// Pretty JSON text.
    pub fn to_json(&self) -> String {
        // ok: plain numbers and strings always serialise (non-finite values are excluded by
        // Anfis's invariants and TrainingInfo's RMSE is finite or null)
        serde_json::to_string_pretty(self).unwrap_or_else(|_| "{}".into())
    }

    /// Parses a model file, checking format and version; the model's invariants are checked
    /// while parsing (a rule pointing at a missing MF is an error).
    pub fn from_json(text: &str) -> Result<Self, AnfisError> {
        #[derive(Deserialize)]
        struct Head {
            format: Option<String>,
            version: Option<u32>,
        }
        let head: Head = serde_json::from_str(text)
            .map_err(|e| AnfisError::ModelFile(format!("not JSON ({e})")))?;
        if head.format.as_deref() != Some(FORMAT) {
            return Err(AnfisError::ModelFile(format!(
                "format is {:?}, expected \"{FORMAT}\"; is this an exodyn ANFIS model?",
                head.format
            )));
        }
        match head.version {
            Some(VERSION) => {}
            v => {
                return Err(AnfisError::ModelFile(format!(
                    "version {v:?} is not supported by this build (reads version {VERSION})"
                )));
            }
        }
        serde_json::from_str(text).map_err(|e| AnfisError::ModelFile(e.to_string()))
    }
}
