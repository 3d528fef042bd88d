//! Reading an `.osim` model beside a command's other inputs: the model, the long pole of
//! `exodyn ik` and `exodyn id` (docs/performance.md), is parsed and compiled on a second thread
//! while the calling thread reads the rest, then its bytes are digested for the provenance.

use std::path::Path;

use anyhow::Context;
use exodyn_kinetics::ik_tasks::IkSetup;
use exodyn_kinetics::osim_ik::{OsimIk, marker_column};
use exodyn_model::Model;
use exodyn_model::osim::OsimModel;

/// A model read by [`read_model_beside`]: the parsed file, the compiled model, and
/// `(path, SHA-256 of its bytes)`.
pub type ReadModel = (OsimModel, Model, (String, String));

/// Reads `path` once, parses and compiles it on a second thread while `other` runs on this one,
/// and digests the model's bytes here after `other`. The model's error comes first when both fail.
pub fn read_model_beside<T>(
    path: &Path,
    other: impl FnOnce() -> anyhow::Result<T>,
) -> anyhow::Result<(ReadModel, T)> {
    let bytes = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
    let shown = path.display().to_string();
    let (model, rest, digest) = std::thread::scope(|scope| {
        let job = std::thread::Builder::new().name("osim-reader".into()).spawn_scoped(
            scope,
            || -> anyhow::Result<_> {
                let text = exodyn_mocap::io::text_from_slice(&bytes);
                let osim = exodyn_model::osim::parse(&text, &shown)?;
                let model = osim.spec.compile().with_context(|| shown.clone())?;
                Ok((osim, model))
            },
        );
        let rest = other();
        let digest = exodyn_report::provenance::sha256_hex(&bytes);
        let model = job.map_err(anyhow::Error::from).and_then(|job| {
            job.join()
                .unwrap_or_else(|_| Err(anyhow::anyhow!("reading {shown}: the reader failed")))
        });
        (model, rest, digest)
    });
    let (osim, model) = model?;
    Ok(((osim, model, (shown, digest)), rest?))
}

/// OpenSim's IK problem on `model` for a trial with marker `labels` (exact names, or after a
/// `Subject:` prefix, as the solver matches them); refused when fewer than 3 of the tracked
/// markers are in the trial (the pose is not determined).
pub fn bind_osim_ik(
    osim: &OsimModel,
    model: &Model,
    setup: Option<&IkSetup>,
    labels: &[String],
    model_path: &Path,
    trial_path: &Path,
) -> anyhow::Result<OsimIk> {
    let problem = OsimIk::new(osim, model, setup, &|n| marker_column(labels, n).is_some())
        .with_context(|| format!("binding {} to {}", model_path.display(), trial_path.display()))?;
    if problem.markers.len() < 3 {
        anyhow::bail!(
            "{}: only {} of the model's tracked markers are in the trial (hint: check the marker names of {} and of the IK setup against the trial's labels)",
            trial_path.display(),
            problem.markers.len(),
            model_path.display()
        );
    }
    Ok(problem)
}
