//! A model as the commands name it: a model file (.toml, .urdf, .osim, by extension) or a
//! built-in sample `sample:NAME` (`exodyn model show`, `exodyn dyn`, `exodyn id` and others).

use anyhow::Context;
use exodyn_model::{Model, ModelSpec};
use std::path::PathBuf;

/// A model as given on the command line: a file, or `sample:NAME`.
pub struct LoadedModel {
    /// The editable spec (for display and editing).
    pub spec: ModelSpec,
    /// The compiled model.
    pub model: Model,
    /// Notes from the reader (what was skipped or assumed).
    pub notes: Vec<String>,
    /// Coordinate couplings (TOML `[[coupling]]`, `.osim` coupler constraints, the sample's own).
    pub couplings: Vec<exodyn_model::CouplingSpec>,
}

/// Loads `arg`: `sample:NAME` for a built-in sample, otherwise a model file by extension.
pub fn load_model(arg: &str) -> anyhow::Result<LoadedModel> {
    if let Some(name) = arg.strip_prefix("sample:") {
        let spec = exodyn_model::samples::spec_by_name(name).ok_or_else(|| {
            anyhow::anyhow!(
                "unknown sample model `{name}` (hint: one of {})",
                exodyn_model::samples::NAMES.join(", ")
            )
        })?;
        let model = spec.compile().with_context(|| format!("sample model `{name}`"))?;
        let couplings = exodyn_model::samples::couplings_by_name(name);
        return Ok(LoadedModel { spec, model, notes: Vec::new(), couplings });
    }
    let file = exodyn_model::load(&PathBuf::from(arg))?;
    let model = file.spec.compile().with_context(|| format!("model file {arg}"))?;
    Ok(LoadedModel { spec: file.spec, model, notes: file.notes, couplings: file.couplings })
}
