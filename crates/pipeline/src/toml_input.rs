//! Reading an exodyn model file (`.toml`, docs/model-format.md) for a command that takes
//! `--model FILE.toml` (`exodyn ik`, `exodyn id`, `exodyn analyze`): e.g. the subject's model
//! `exodyn analyze --model lower_body_3d` writes (`lower_body_3d_scaled.toml`) or one
//! `exodyn scale` writes. The file is read once; its bytes are digested for the provenance and
//! parsed by [`exodyn_model::format::toml::parse`] (the one TOML reader), then compiled.

use std::path::{Path, PathBuf};

use exodyn_model::{FrameKind, Model, ModelSpec};

/// An exodyn model file as read by [`read_toml_model`].
pub struct TomlModel {
    /// The file.
    pub path: PathBuf,
    /// The model as written in the file.
    pub spec: ModelSpec,
    /// The compiled model.
    pub model: Model,
    /// SHA-256 (hex) of the bytes read.
    pub sha256: String,
}

impl TomlModel {
    /// Names of the model's marker frames (`kind = "marker"`), in the file's order.
    pub fn marker_names(&self) -> Vec<String> {
        self.model
            .frames()
            .iter()
            .filter(|f| f.kind == FrameKind::Marker)
            .map(|f| f.name.clone())
            .collect()
    }

    /// `(path, SHA-256)` for [`exodyn_report::Provenance::add_input_digest`].
    pub fn digest(&self) -> (String, String) {
        (self.path.display().to_string(), self.sha256.clone())
    }

    /// How outputs name the model: `FILE (model NAME, sha256 DIGEST)`.
    pub fn describe(&self) -> String {
        format!("{} (model {}, sha256 {})", self.path.display(), self.spec.name, self.sha256)
    }
}

/// Whether `model` (a `--model` argument) names an exodyn model file (`.toml`).
pub fn is_toml(model: &str) -> bool {
    Path::new(model).extension().is_some_and(|e| e.eq_ignore_ascii_case("toml"))
}

/// Reads, digests, parses and compiles the exodyn model file `path`. Errors (exit 1) name the
/// file, and for a malformed file the line and column.
pub fn read_toml_model(path: &Path) -> anyhow::Result<TomlModel> {
    let bytes = std::fs::read(path).map_err(|e| {
        anyhow::anyhow!(
            "cannot read model file {}: {e} (hint: give the path of an exodyn model .toml, e.g. the lower_body_3d_scaled.toml that `exodyn analyze --model lower_body_3d` writes)",
            path.display()
        )
    })?;
    let sha256 = exodyn_report::provenance::sha256_hex(&bytes);
    let text = String::from_utf8(bytes).map_err(|e| {
        anyhow::anyhow!(
            "{}: not UTF-8 text (byte {}): an exodyn model file is TOML text (docs/model-format.md)",
            path.display(),
            e.utf8_error().valid_up_to()
        )
    })?;
    let file = exodyn_model::format::toml::parse(&text, path).map_err(|e| {
        anyhow::anyhow!("{e} (hint: fix the model file; its format is in docs/model-format.md)")
    })?;
    let model = file.spec.compile().map_err(|source| exodyn_model::format::LoadError::Model {
        path: path.to_path_buf(),
        source,
    })?;
    Ok(TomlModel { path: path.to_path_buf(), spec: file.spec, model, sha256 })
}
